//! Helpers shared by the runtime tests.

// Each test binary uses part of the support code.
#![allow(dead_code)]

pub mod reads;
pub mod torus;
