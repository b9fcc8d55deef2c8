//! `peristome models`: the surface models compiled into this build, with what a config gives
//! each of them.

use peristome::models::MODELS;
use peristome_runtime::{constant_names, parameter_tables, Input, Interface, BASE_CURVE};
use serde::Serialize;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// What a config gives one model.
#[derive(Debug, Serialize)]
struct Entry {
    name: &'static str,
    file: &'static str,
    /// `[parameters]` tables: the model's functions of s beside the base curve, and the edges.
    parameters: Vec<&'static str>,
    /// `[constants]` entries: the model's scalars without a fixed home.
    constants: Vec<&'static str>,
    /// Scalars declared whole numbers.
    integers: Vec<&'static str>,
    /// Whether the model reads `[ribs]` (it declares eps, omega and m).
    ribs: bool,
    /// Whether the kernels read the base curve (x, y) or its arc length.
    base_curve: bool,
    /// Number of inputs the kernels read at each point.
    inputs: usize,
}

fn entry(name: &'static str, file: &'static str, interface: &Interface) -> Entry {
    Entry {
        name,
        file,
        parameters: parameter_tables(interface),
        constants: constant_names(interface),
        integers: interface
            .constants
            .iter()
            .filter(|c| c.integer)
            .map(|c| c.name)
            .collect(),
        ribs: interface.has_ribs(),
        base_curve: interface.inputs.iter().any(|i| match i {
            Input::Jet { function, .. } => BASE_CURVE.contains(function),
            Input::ArcLength => true,
            _ => false,
        }),
        inputs: interface.inputs.len(),
    }
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let entries: Vec<Entry> = MODELS
        .iter()
        .map(|m| entry(m.name, m.path, m.kernels.interface()))
        .collect();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&entries)?);
        return Ok(());
    }
    let list = |names: &[&str]| {
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    for e in &entries {
        println!("{} ({})", e.name, e.file);
        println!("  [parameters]  {}", list(&e.parameters));
        println!("  [constants]   {}", list(&e.constants));
        if !e.integers.is_empty() {
            println!("  whole numbers {}", list(&e.integers));
        }
        println!(
            "  [ribs]        {}",
            if e.ribs {
                "height, wavenumber, sharpness (eps, omega, m)"
            } else {
                "none (the model has no ribs)"
            }
        );
        println!(
            "  base curve    {}",
            if e.base_curve {
                "read by the kernels"
            } else {
                "only for the ends and the symmetry plane"
            }
        );
    }
    Ok(())
}
