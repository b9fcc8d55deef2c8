//! The kernels generated at build time from `models/*.model`, one module per model file.

include!(concat!(env!("OUT_DIR"), "/models.rs"));
