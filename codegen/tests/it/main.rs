//! The integration tests of the code generator
//! (one binary, so the crate is linked once; `cargo test --test it NAME` runs a part).

mod against_libm;
mod common;
mod emitted;
mod exp;
mod f64x8;
mod frame_algebra;
mod hoist;
mod parse_errors;
mod powi;
mod properties;
mod random_expr;
mod rules;
mod sincos;
