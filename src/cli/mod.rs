//! Command-line definitions and dispatch.

use clap::{Parser, Subcommand};

mod codegen;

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
}

/// Runs one command.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Codegen(args) => codegen::run(&args),
    }
}
