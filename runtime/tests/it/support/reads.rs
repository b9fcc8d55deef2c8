//! A kernel that only has an interface: for tests of how a config feeds a model's inputs,
//! which never evaluate the kernels.

use peristome_runtime::{Interface, Metric, Normal, Position, SurfaceKernels, Tangents};

/// Reads what its interface says; evaluating it is a bug in the test.
pub struct Reads(pub &'static Interface);

impl SurfaceKernels for Reads {
    fn interface(&self) -> &'static Interface {
        self.0
    }
    fn position(&self, _: &[f64], _: f64, _: f64) -> Position {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn tangents(&self, _: &[f64], _: f64, _: f64) -> Tangents {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn axes(&self, _: &[f64], _: f64, _: f64) -> [[f64; 3]; 3] {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn metric(&self, _: &[f64], _: f64, _: f64) -> Metric {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn normal(&self, _: &[f64], _: f64, _: f64) -> Normal {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn accel(&self, _: &[f64], _: f64, _: f64, _: f64, _: f64) -> [f64; 2] {
        unreachable!("an interface-only kernel is never evaluated")
    }
    fn energy(&self, _: &[f64], _: f64, _: f64, _: f64, _: f64) -> f64 {
        unreachable!("an interface-only kernel is never evaluated")
    }
}
