//! The integration tests of the runtime crate
//! (one binary, so the crate is linked once; `cargo test --test it NAME` runs a part).

mod area;
mod config;
mod crossing;
mod dop853;
mod dynamics;
mod edit;
mod numerics;
mod quintic;
mod seeding;
mod spline;
mod support;
mod validation;
