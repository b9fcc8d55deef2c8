//! `peristome models`: the surface models compiled into this build, with what a config gives
//! each of them.

use super::options::Format;
use peristome::models::{ModelInfo, MODELS};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub format: Format,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let entries: Vec<ModelInfo> = MODELS.iter().map(ModelInfo::of).collect();
    if args.format.json {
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
