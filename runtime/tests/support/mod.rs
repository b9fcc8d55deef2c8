//! Helpers shared by the runtime tests.

pub mod torus;
