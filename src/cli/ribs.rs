//! `peristome ribs`: the ribs and teeth study (see [`peristome::study::ribs`]).

use std::path::PathBuf;

use peristome::study::ribs::{net_energy_of, ribs_study, write_files, RibsPlan, Step};

use super::input::{out_dir, stopped_by_user, Bar, Loaded};
use super::options::{ConfigArg, Format, SeedArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// (Its own [ribs] are replaced by the study's.)
    #[command(flatten)]
    pub config: ConfigArg,
    /// Largest rib height.
    #[arg(long, default_value_t = 0.02)]
    pub to: f64,
    /// Number of heights, 0 included.
    #[arg(long, default_value_t = 6)]
    pub steps: usize,
    /// Rib wavenumber (per unit arc length of the base curve).
    #[arg(long, default_value_t = 40.0)]
    pub wavenumber: f64,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Write ribs.csv, ribs.json and the figure into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

/// Runs the study, writes the outputs and returns the steps.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Step>> {
    let loaded = args.config.load()?;
    // Locked, and known to be writable, before any computing.
    let dir = args.out.as_deref().map(out_dir).transpose()?;
    let plan = RibsPlan {
        to: args.to,
        steps: args.steps,
        wavenumber: args.wavenumber,
        delta: args.seeding.delta,
        valleys: args.seeding.valleys(),
    };
    let steps = study(&loaded, &plan, quiet)?;
    if let Some(dir) = &dir {
        write_files(dir, &loaded, &plan, &steps)?;
    }
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&steps)?);
    } else {
        print_steps(&loaded.label(), &plan, &steps);
    }
    Ok(steps)
}

/// The ribs study with a progress bar, stopped by Ctrl-C.
pub fn study(loaded: &Loaded, plan: &RibsPlan, quiet: bool) -> anyhow::Result<Vec<Step>> {
    let bar = Bar::new("ribs study", quiet);
    let steps = ribs_study(loaded, plan, &bar).map_err(stopped_by_user)?;
    bar.finish();
    Ok(steps)
}

/// The table of a ribs study of the config `file`.
pub fn print_steps(file: &str, plan: &RibsPlan, steps: &[Step]) {
    {
        println!(
            "{file}: rib height 0 to {} in {} steps, wavenumber {}, seeds in the {} valleys",
            plan.to,
            plan.steps,
            plan.wavenumber,
            plan.valleys.name()
        );
        println!(
            "  {:<20} {:>8} {:>8} {:>8} {:>10} {:>10}",
            "family", "eps", "in %", "out %", "A(eps)", "dE(1.5)"
        );
        for s in steps {
            let r = &s.row;
            println!(
                "  {:<20} {:>8.4} {:>8.2} {:>8.2} {:>10.6} {:>10.6}",
                s.family,
                r.value,
                r.percent_in,
                r.percent_out,
                r.surface_area,
                net_energy_of(r, 1.5)
            );
        }
    }
}
