//! The integration tests of the root crate: the generated kernels, the studies and the command line
//! (one binary, so the crate is linked once; `cargo test --test it NAME` runs a part).

mod base_curve;
mod cli;
mod dynamics;
mod energy;
mod fit;
mod fuzz_corpus;
mod golden;
mod kernels;
mod limits;
mod models;
mod output;
mod presets;
mod prey;
mod provenance;
mod resume;
mod seeding;
mod shards;
mod slurm;
mod support;
