//! `peristome ribs`: the ribs and teeth study (see [`peristome::study::ribs`]).

use peristome::format::shortest;
use std::path::PathBuf;

use peristome::study::ribs::{
    check_work, net_energy_of, ribs_study, ribs_work, write_files, RibsPlan, Step, DEFAULT_MAX_WORK,
};

use super::input::{out_dir, print_written, stopped_by_user, Bar, Loaded};
use super::options::{ConfigArg, Format, SeedArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// (Its own [ribs] are replaced by the study's.)
    #[command(flatten)]
    pub config: ConfigArg,
    /// Largest rib height.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.02)]
    pub to: f64,
    /// Number of heights from 0 to --to, both included: 2 to 1000 (the rule of every study's
    /// --steps).
    #[arg(long, allow_hyphen_values = true, default_value_t = 6)]
    pub steps: usize,
    /// Rib wavenumber (per unit arc length of the base curve).
    #[arg(long, allow_hyphen_values = true, default_value_t = 40.0)]
    pub wavenumber: f64,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Write ribs.csv, ribs.json and the figure into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
    /// The most right-hand-side evaluations the study may take (estimated before it runs);
    /// 1e10 is about an hour of one core.
    #[arg(long, default_value_t = DEFAULT_MAX_WORK)]
    pub max_work: f64,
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
    let steps = study(&loaded, &plan, args.max_work, quiet)?;
    let written = match &dir {
        Some(dir) => write_files(dir, &loaded, &plan, &steps)?,
        None => Vec::new(),
    };
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&steps)?);
    } else {
        print_steps(&loaded.label(), &plan, &steps);
        print_written(&written, 5);
    }
    Ok(steps)
}

/// The ribs study with a progress bar, stopped by Ctrl-C, after its work is estimated (and
/// refused above `max_work` evaluations).
pub fn study(
    loaded: &Loaded,
    plan: &RibsPlan,
    max_work: f64,
    quiet: bool,
) -> anyhow::Result<Vec<Step>> {
    let work = ribs_work(loaded, plan, max_work)?;
    check_work(&work, plan, max_work)?;
    if !quiet {
        eprintln!(
            "ribs study: {} trajectories, about {:.1e} right-hand-side evaluations",
            work.trajectories, work.rhs_evaluations
        );
    }
    let bar = Bar::new("ribs study", quiet);
    let steps = ribs_study(loaded, plan, &bar).map_err(stopped_by_user)?;
    bar.finish();
    Ok(steps)
}

/// The table of a ribs study of the config `file`.
pub fn print_steps(file: &str, plan: &RibsPlan, steps: &[Step]) {
    {
        println!(
            "{file}: rib height 0 to {} in {} steps, wavenumber {}, seeds in the valleys \
             (--valleys {})",
            shortest(plan.to),
            plan.steps,
            shortest(plan.wavenumber),
            plan.valleys.name()
        );
        // The percentages of every outcome, so that each row sums to 100.
        println!(
            "  {:<20} {:>8} {:>8} {:>5} {:>8} {:>5} {:>6} {:>6} {:>10} {:>10}",
            "family", "eps", "in %", "+-", "out %", "+-", "ret %", "fail %", "A(eps)", "dE(1.5)"
        );
        for s in steps {
            let r = &s.row;
            println!(
                "  {:<20} {:>8.4} {:>8.2} {:>5.2} {:>8.2} {:>5.2} {:>6.2} {:>6.2} {:>10.6} {:>10.6}",
                s.family,
                r.value,
                r.percent_in,
                r.percent_in_error,
                r.percent_out,
                r.percent_out_error,
                r.percent_retained,
                r.percent_failed,
                r.surface_area,
                net_energy_of(r, 1.5)
            );
        }
    }
}
