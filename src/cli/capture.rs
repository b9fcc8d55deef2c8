//! `peristome capture`: the dynamic outcome of every seed (SI 2C) with counts, percentages,
//! the area A and the capture area A_in; optionally a per-seed CSV and a JSON summary. With
//! `--shard K/N` it runs every N-th seed from the K-th, for `peristome merge`.

use std::path::PathBuf;

use anyhow::Context;
use peristome::study::capture::{
    capture, draw_maps, few_seeds_warning, seed_counts, write_files, CaptureOptions, CaptureRun,
    Seeding, Summary,
};
use peristome::study::convergence::{
    converge, discretisation, ladder, ConvergePlan, Refinement, DEFAULT_CONVERGE_SEEDS,
};

use super::input::{out_dir, print_written, stopped_by_user, Bar};
use super::options::{ConfigArg, Format, SeedArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Read the seeds from a CSV of (s, theta) instead of spreading them (the percentages are
    /// then of these seeds, and A_in, a share of the area, is not applicable: null in JSON).
    #[arg(long, conflicts_with_all = ["delta", "valleys"])]
    pub seeds: Option<PathBuf>,
    /// Write capture.csv (one row per seed), capture.json (the summary) and maps of the
    /// outcomes (PNG and SVG) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
    /// Run only shard K of N (seeds K, K + N, K + 2N, ... counting from 1); join the shards'
    /// folders with `peristome merge`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Check the config, seeds and arguments (and that --out can be written), print the number
    /// of seeds, and stop before integrating (scripts/slurm-capture.sh does this before
    /// submitting).
    #[arg(long)]
    pub check: bool,
    /// Also run at half the spacing (about four times the seeds) and report how the fall-in
    /// percentage and A_in change: the discretisation error of the seed lattice.
    #[arg(long, conflicts_with_all = ["seeds", "shard"])]
    pub discretisation: bool,
    /// Halve --delta until A_in changes by less than TOL between runs, printing each run;
    /// the finest run is the result (and what --out gets). Refused up front when fewer than
    /// two spacings fit under --max-seeds.
    #[arg(long, value_name = "TOL", allow_hyphen_values = true,
          conflicts_with_all = ["seeds", "shard", "discretisation"])]
    pub converge: Option<f64>,
    /// The most seeds one run of --converge may have (at least 1).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_CONVERGE_SEEDS, requires = "converge",
          value_parser = parse_max_seeds)]
    pub max_seeds: usize,
}

/// A whole number of seeds, at least 1.
fn parse_max_seeds(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("at least 1 seed is needed".to_string()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{text}` is not a whole number of seeds")),
    }
}

/// `K/N` with 1 <= K <= N.
fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| format!("`{text}` is not K/N (for instance 2/8)"))?;
    let (k, n): (usize, usize) = (
        k.trim()
            .parse()
            .map_err(|_| format!("`{k}` is not a whole number"))?,
        n.trim()
            .parse()
            .map_err(|_| format!("`{n}` is not a whole number"))?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(format!("shard {k}/{n}: K must be between 1 and N"));
    }
    Ok((k, n))
}

pub fn run(args: &Args, quiet: bool) -> anyhow::Result<()> {
    // The folders --out made are removed again (where still empty) after --check, which
    // writes nothing, and after a refusal or an error. An interrupted run keeps its folder,
    // empty: it was stopped while working in it.
    let result = run_and_write(args, quiet);
    if args.check || (result.is_err() && !super::input::interrupted()) {
        peristome::output::release_and_remove_empty();
    }
    result
}

fn run_and_write(args: &Args, quiet: bool) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    args.seeding.check_applies(&loaded)?;
    let seeding = match &args.seeds {
        Some(path) => Seeding::Csv {
            text: std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?,
            file: path.display().to_string(),
        },
        None => Seeding::Spread {
            delta: args.seeding.delta,
            valleys: args.seeding.valleys(),
        },
    };
    let options = CaptureOptions {
        seeding,
        shard: args.shard,
    };
    // Locked, and known to be writable, before the trajectories.
    let dir = args.out.as_deref().map(out_dir).transpose()?;
    let plan = args.converge.map(|tolerance| ConvergePlan {
        tolerance,
        max_seeds: args.max_seeds,
    });
    // What --converge would run, refused before any trajectory if it cannot finish.
    let rungs = plan
        .as_ref()
        .map(|p| ladder(&loaded, &options, p))
        .transpose()?;
    if args.check {
        let (mine, all) = seed_counts(&loaded, &options)?;
        println!("{}: {mine} of {all} seeds; nothing run", loaded.file);
        if let Some(rungs) = &rungs {
            let listed: Vec<String> = rungs
                .iter()
                .map(|(d, n)| format!("{d} ({n} seeds)"))
                .collect();
            println!("  --converge would run delta {}", listed.join(", "));
        }
        if let Some(dir) = &dir {
            println!("  --out {} can be written", dir.display());
        }
        return Ok(());
    }
    let bar = Bar::new("trajectories", quiet);
    let mut not_converged = None;
    let mut run: CaptureRun = match &plan {
        Some(plan) => {
            if !args.format.json {
                println!(
                    "{}: halving delta until A_in changes by less than {:e}",
                    loaded.file, plan.tolerance
                );
            }
            let json = args.format.json;
            let mut print = |step: &Refinement| {
                let line = refinement_line(step);
                if json {
                    eprintln!("{line}");
                } else {
                    bar.print(&line);
                }
            };
            let done =
                converge(&loaded, &options, plan, &bar, &mut print).map_err(stopped_by_user)?;
            if !done.converged {
                let last = done.steps.last().expect("at least two runs");
                not_converged = Some(format!(
                    "A_in did not settle: its last change {:.3e} (delta {} to {}) is not below \
                     {:e}, and delta / 2 would place more than the {} seeds --max-seeds \
                     allows; the finest run is reported{}",
                    last.area_in_change.unwrap_or(f64::NAN).abs(),
                    2.0 * last.delta,
                    last.delta,
                    plan.tolerance,
                    plan.max_seeds,
                    if dir.is_some() { " and written" } else { "" }
                ));
            }
            let mut run = done.run;
            run.summary.convergence = Some(done.steps);
            run
        }
        None => capture(&loaded, &options, &bar).map_err(stopped_by_user)?,
    };
    if args.discretisation {
        let finer =
            discretisation(&loaded, &options, &run.summary, &bar).map_err(stopped_by_user)?;
        run.summary.discretisation = Some(finer);
    }
    bar.finish();
    if let Some(warning) = few_seeds_warning(&run.summary) {
        eprintln!("warning: {warning}");
    }
    let mut written = Vec::new();
    if let Some(dir) = &dir {
        // One set: the CSV, the summary and the maps replace the earlier ones together.
        let set = peristome::output::OneSet::begin();
        written.extend(write_files(dir, &run.summary, &run.rows)?);
        written.extend(draw_maps(
            dir,
            &run.surface,
            loaded.kernels(),
            &run.rows,
            &run.summary,
        )?);
        set.commit(super::input::interrupted)?;
    }
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&run.summary)?);
    } else {
        print_summary(&run.summary);
        let threads = rayon::current_num_threads();
        println!(
            "  {:.1} ms on {threads} thread{}",
            run.seconds * 1e3,
            if threads == 1 { "" } else { "s" }
        );
        print_written(&written, 10);
    }
    match not_converged {
        Some(message) => Err(anyhow::anyhow!(message)),
        None => Ok(()),
    }
}

/// One run of a refinement, as `--converge` and `--discretisation` print it.
fn refinement_line(r: &Refinement) -> String {
    let mut line = format!(
        "  delta {:<10} {:>8} seeds  in {:6.2} % (+- {:.2})  A_in {:.9} (+- {:.1e})",
        r.delta, r.seeds, r.percent_in, r.percent_in_error, r.area_in, r.area_in_error
    );
    if let (Some(p), Some(a)) = (r.percent_in_change, r.area_in_change) {
        line.push_str(&format!("  change {p:+.2} % points, {a:+.3e}"));
    }
    line
}

pub fn print_summary(s: &Summary) {
    println!(
        "{} ({}), model {}: {} seed{}",
        s.config,
        s.name,
        s.model,
        s.seeds,
        if s.seeds == 1 { "" } else { "s" }
    );
    for (label, count, percent, error) in [
        ("fell in ", s.fell_in, s.percent_in, s.percent_in_error),
        ("fell out", s.fell_out, s.percent_out, s.percent_out_error),
        (
            "retained",
            s.retained,
            s.percent_retained,
            s.percent_retained_error,
        ),
        (
            "failed  ",
            s.failed,
            s.percent_failed,
            s.percent_failed_error,
        ),
    ] {
        println!("  {label}   {count:>7}  {percent:6.2} % (+- {error:.2})");
    }
    println!(
        "  area A     {:.9} (+- {:.1e}){}",
        s.area,
        s.area_error,
        if s.ribbed {
            " of the smooth surface, on which A_in is measured (SI 2C); \
             `peristome surface` gives the ribbed area"
        } else {
            ""
        }
    );
    match (s.area_in, s.area_in_error) {
        (Some(area_in), Some(error)) => println!(
            "  area A_in  {area_in:.9} (+- {error:.1e}, one standard error of the fall-in fraction)"
        ),
        _ => println!(
            "  area A_in  n/a: seeds from a file are not spread evenly over the area, so the \
             percentages are of seeds only"
        ),
    }
    if let Some(valleys) = &s.valleys {
        println!("  seeds in   the valleys of the ribs (--valleys {valleys})");
    }
    if let Some(d) = &s.discretisation {
        println!("  at delta / 2 (the discretisation error of the seed lattice):");
        println!("{}", refinement_line(d));
    }
    if let Some(shard) = &s.shard {
        println!("  shard      {shard} of {} seeds", s.seeds_total);
    }
    println!(
        "  {} RHS evaluations (rtol {:e}, t_max {})",
        s.rhs_evaluations, s.rtol, s.t_max
    );
}
