//! peristome-runtime: integrates generated surface kernels (model configs, splines, dynamics,
//! capture statistics). It knows nothing of the code generator, only of the kernel trait that
//! generated code implements.
//!
//! This crate is the runtime issue's work; it is empty until then.
