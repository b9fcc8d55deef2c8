//! Command-line definitions and dispatch.

use clap::{Parser, Subcommand};

mod capture;
mod codegen;
mod input;
mod probe;

/// Mechanics of prey capture on the peristome of Nepenthes pitcher plants.
#[derive(Debug, Parser)]
#[command(name = "peristome", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Release a point mass at rest at every seed and report where it goes (in, out, retained,
    /// failed), with the surface area A and the capture area A_in.
    ///
    /// Examples:
    ///   peristome capture                              # the embedded example, delta = 0.05
    ///   peristome capture presets/example.toml --delta 0.02 --out results/
    ///   peristome capture my.toml --seeds seeds.csv --json
    #[command(verbatim_doc_comment)]
    Capture(capture::Args),
    /// Print the Rust that a model file turns into, with op counts (no build needed).
    ///
    /// Examples:
    ///   peristome codegen                        # the embedded peristome model
    ///   peristome codegen models/torus.model
    ///   peristome codegen my.model --bindings    # every definition, for models that are not surfaces
    #[command(verbatim_doc_comment)]
    Codegen(codegen::Args),
    /// Print P, G_ij, the normal, F/N, the accelerations and the energy at one point.
    ///
    /// Examples:
    ///   peristome probe --s 1.2 --theta 0.5                    # the embedded example config
    ///   peristome probe presets/example.toml --s 1.2 --theta 0.5 --sdot 0.1 --thetadot -0.2
    ///   peristome probe --s 0.3 --theta -1.0 --json
    #[command(verbatim_doc_comment)]
    Probe(probe::Args),
}

/// Runs one command.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Capture(args) => capture::run(&args),
        Command::Codegen(args) => codegen::run(&args),
        Command::Probe(args) => probe::run(&args),
    }
}
