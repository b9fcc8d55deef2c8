//! Command-line definitions and dispatch.

use clap::{Parser, Subcommand};

mod codegen;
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
        Command::Codegen(args) => codegen::run(&args),
        Command::Probe(args) => probe::run(&args),
    }
}
