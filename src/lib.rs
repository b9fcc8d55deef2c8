//! peristome: mechanics of prey capture on the peristome of Nepenthes pitcher plants.
//!
//! The root crate joins the build-time generator (`peristome-codegen`, run by `build.rs`) and the
//! runtime (`peristome-runtime`): it includes the kernels generated from `models/*.model`.

pub mod energy;
pub mod format;
pub mod generated;
pub mod kernels;
pub mod loaded;
pub mod mesh;
pub mod models;
pub mod output;
pub mod plot;
pub mod presets;
pub mod prey;
pub mod study;
pub mod tune;
pub mod verify;
