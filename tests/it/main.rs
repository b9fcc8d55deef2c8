//! The integration tests of the root crate: the generated kernels, the studies and the command line
//! (one binary, so the crate is linked once; `cargo test --test it NAME` runs a part).

mod accel_lanes;
mod answers;
mod base_curve;
mod cli;
mod convergence;
mod dynamics;
mod energy;
mod figures;
mod fit;
mod fuzz_corpus;
mod golden;
mod jets_lanes;
mod kernels;
mod lanes;
mod limits;
mod mesh;
mod metric_lanes;
mod models;
mod output;
mod outputs;
mod presets;
mod prey;
mod provenance;
mod readme;
mod resume;
mod rhs;
mod seeding;
mod shards;
mod slurm;
mod support;
mod tune;
mod tune_browser;
