//! peristome-runtime: evaluates generated surface kernels on model configs (splines, base
//! curves, arc length, jets). It knows nothing of the code generator, only of the kernel trait
//! that generated code implements.
//!
//! Trajectories of a point mass with boundary events and reflections, seeding, capture
//! statistics, areas and surface measures.

/// A surface: its model's kernel interface, the config that feeds it (parsed, validated and
/// checked against the model), and the splines, base curve and arc length that fill the
/// kernels' inputs at any s.
mod surface {
    pub mod config;
    pub mod curve;
    pub mod edit;
    pub mod inputs;
    pub mod jets;
    pub mod kernel;
    pub mod quintic;
    pub mod spline;
    pub mod spline_table;
    pub mod validate;
}

/// The integrator: DOP853 with its step control and dense output.
mod ode {
    pub mod dop853;
    pub mod dop853_lanes;
    pub mod dop853_tableau;
}

/// Motion on the surface: trajectories, the boundaries as gap functions, crossings located on
/// the dense output, reflections at the symmetry plane.
mod motion {
    pub mod boundary;
    pub mod crossing;
    pub mod lanes;
    pub mod reflection;
    pub mod trajectory;
}

/// Statistics over the surface: seeding, capture counts, areas, measures.
mod statistics {
    pub mod area;
    pub mod capture;
    pub mod measures;
    pub mod seeding;
    pub mod uncertainty;
}

/// Numerical tools, one home each: Gauss-Legendre quadrature, cubic Hermite interpolation,
/// scalar searches (Illinois, bisection, golden section) and a reproducible generator.
mod numerics {
    pub mod hermite;
    pub mod quadrature;
    pub mod random;
    pub mod roots;
}

pub use motion::boundary::{Boundary, State};
pub use motion::crossing::{first_crossing, StepEnds};
pub use motion::reflection::reflect;
pub use motion::trajectory::{
    check_inputs, run_from, run_recorded, run_trajectory, Ending, Outcome, Settings, TooManyInputs,
    Trajectory,
};
pub use numerics::hermite::cubic_hermite;
pub use numerics::quadrature::{Rule, GAUSS_LEGENDRE_4, GAUSS_LEGENDRE_8};
pub use numerics::random::Lcg;
pub use numerics::roots::{bisect_increasing, golden_section, illinois};
pub use ode::dop853::{Dop853, Step, NON_FINITE_RETRIES};
pub use statistics::area::{
    area, area_converged, area_converged_scalar, area_scalar, stable_area, Estimate,
};
pub use statistics::capture::{
    capture, capture_area, guarded, run_trajectories, run_trajectories_with, summarise,
    summarise_with, Capture, Counts, AREA_MAX_PANELS, AREA_PANELS, CHUNK,
};
pub use statistics::measures::{measures, width, Measures};
pub use statistics::seeding::{
    read_seeds_csv, seed_surface, seed_surface_in, Seed, SeedingError, Valleys, DEFAULT_SEED_LIMIT,
};
pub use statistics::uncertainty::{area_in_standard_error, fraction_standard_error};
pub use surface::config::{
    BaseCurveConfig, ConfigError, CurveKind, Dynamics, Flaring, ModelConfig, NamedSplines,
    Orientation, Parameters, ParsedConfig, Ribs, DEFAULT_MODEL, EDGES,
};
pub use surface::curve::{ArcLength, BaseCurve};
pub use surface::edit::rewrite_config;
pub use surface::inputs::{
    check_against_model, constant_names, constant_value, describe, parameter_tables, BASE_CURVE,
    FLARING, RIB_CONSTANTS,
};
pub use surface::jets::{Surface, SurfaceSetupError, UnknownInput};
pub use surface::kernel::{
    Constant, Input, Interface, Lanes, Metric, MetricLanes, Normal, Position, SurfaceKernels,
    Tangents, TangentsLanes, LANES, MAX_INPUTS,
};
pub use surface::quintic::{Parity, QuinticSpline};
pub use surface::spline::{EndCondition, Spline, SplineError};
pub use surface::validate::{check_metric, key_position, validate, DegenerateSurface};
