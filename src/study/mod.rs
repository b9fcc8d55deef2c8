//! The study library: every computation a command offers, as a function with a typed result,
//! for any front end (the CLI, a notebook, an optimiser running captures in a loop). Nothing
//! here parses arguments or prints; the writers put a study's files in a folder, each whole or
//! not at all.

pub mod capture;
pub mod control;
pub mod convergence;
pub mod energy;
pub mod fit;
pub mod merge;
pub mod prey;
pub mod probe;
pub mod provenance;
pub mod ribs;
pub mod stability;
pub mod surface;
pub mod sweep;
pub mod trajectory;

/// Samples of W(s) behind the measures that `peristome surface` reports (refined by
/// golden-section search).
pub const MEASURE_SAMPLES: usize = 257;
