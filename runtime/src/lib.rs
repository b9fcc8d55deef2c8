//! peristome-runtime: evaluates generated surface kernels on model configs (splines, base
//! curves, arc length, jets). It knows nothing of the code generator, only of the kernel trait
//! that generated code implements.
//!
//! Integration, seeding and statistics come with the runtime issue.

mod area;
mod config;
mod curve;
mod jets;
mod kernel;
mod measures;
mod seeding;
mod spline;

pub use area::{area, stable_area, Estimate};
pub use config::{
    BaseCurveConfig, ConfigError, CurveKind, Dynamics, Flaring, ModelConfig, Orientation,
    Parameters, Ribs, PARAMETER_NAMES,
};
pub use curve::{ArcLength, BaseCurve};
pub use jets::{Surface, SurfaceSetupError, UnknownInput};
pub use kernel::{Metric, Normal, Position, SurfaceKernels};
pub use measures::{measures, width, Measures};
pub use seeding::{read_seeds_csv, seed_surface, Seed, SeedingError, DEFAULT_SEED_LIMIT};
pub use spline::{EndCondition, Spline, SplineError};
