//! The elementary functions that peristome's generated kernels call instead of libm's:
//! batched sines and cosines, a table-driven exponential, integer powers and eight f64 lanes.
//! A crate of its own, with no dependencies, so that the runtime (whose ellipse base curve
//! takes the kernels' sine and cosine) and the code generator (which emits calls to these, or
//! copies of them) share one copy without the runtime depending on the generator.

pub mod exp;
pub mod f64x8;
pub mod powi;
pub mod sincos;
