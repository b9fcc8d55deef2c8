//! peristome-runtime: evaluates generated surface kernels on model configs (splines, base
//! curves, arc length, jets). It knows nothing of the code generator, only of the kernel trait
//! that generated code implements.
//!
//! Trajectories of a point mass with boundary events and reflections, seeding, capture
//! statistics, areas and surface measures.

mod area;
mod boundary;
mod capture;
mod config;
mod crossing;
mod curve;
mod dop853;
mod dop853_tableau;
mod edit;
mod inputs;
mod jets;
mod kernel;
mod measures;
mod quintic;
mod random;
mod reflection;
mod seeding;
mod spline;
mod trajectory;
mod validate;

pub use area::{area, area_converged, stable_area, Estimate};
pub use boundary::{Boundary, State};
pub use capture::{
    capture, guarded, run_trajectories, run_trajectories_with, summarise, Capture, Counts,
    AREA_MAX_PANELS, AREA_PANELS,
};
pub use config::{
    BaseCurveConfig, ConfigError, CurveKind, Dynamics, Flaring, ModelConfig, NamedSplines,
    Orientation, Parameters, Ribs, DEFAULT_MODEL, EDGES,
};
pub use crossing::{first_crossing, StepEnds};
pub use curve::{ArcLength, BaseCurve};
pub use dop853::{Dop853, Step, NON_FINITE_RETRIES};
pub use edit::rewrite_config;
pub use inputs::{
    check_against_model, constant_names, constant_value, describe, parameter_tables, BASE_CURVE,
    FLARING, RIB_CONSTANTS,
};
pub use jets::{Surface, SurfaceSetupError, UnknownInput};
pub use kernel::{Constant, Input, Interface, Metric, Normal, Position, SurfaceKernels, Tangents};
pub use measures::{measures, width, Measures};
pub use quintic::{Parity, QuinticSpline};
pub use random::Lcg;
pub use reflection::reflect;
pub use seeding::{
    read_seeds_csv, seed_surface, seed_surface_in, Seed, SeedingError, Valleys, DEFAULT_SEED_LIMIT,
};
pub use spline::{EndCondition, Spline, SplineError};
pub use trajectory::{
    check_inputs, run_from, run_recorded, run_trajectory, Ending, Outcome, Settings, TooManyInputs,
    Trajectory, MAX_INPUTS,
};
pub use validate::{check_metric, key_position, validate, DegenerateSurface};
