//! `peristome capture`: the dynamic outcome of every seed (SI 2C) with counts, percentages,
//! the area A and the capture area A_in; optionally a per-seed CSV and a JSON summary. With
//! `--shard K/N` it runs every N-th seed from the K-th, for `peristome merge`.

use std::path::PathBuf;

use anyhow::Context;
use peristome::study::capture::{
    capture, draw_maps, few_seeds_warning, seed_counts, write_files, CaptureOptions, Seeding,
    Summary,
};

use super::input::{out_dir, stopped_by_user, Bar};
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
    if args.check {
        let (mine, all) = seed_counts(&loaded, &options)?;
        println!("{}: {mine} of {all} seeds; nothing run", loaded.file);
        return Ok(());
    }
    let bar = Bar::new("trajectories", quiet);
    let run = capture(&loaded, &options, &bar).map_err(stopped_by_user)?;
    bar.finish();
    if let Some(warning) = few_seeds_warning(&run.summary) {
        eprintln!("warning: {warning}");
    }
    if let Some(dir) = &dir {
        // One set: the CSV, the summary and the maps replace the earlier ones together.
        let set = peristome::output::OneSet::begin();
        write_files(dir, &run.summary, &run.rows)?;
        draw_maps(dir, &run.surface, loaded.kernels(), &run.rows, &run.summary)?;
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
    }
    Ok(())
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
    println!("  fell in    {:>7}  {:6.2} %", s.fell_in, s.percent_in);
    println!("  fell out   {:>7}  {:6.2} %", s.fell_out, s.percent_out);
    println!(
        "  retained   {:>7}  {:6.2} %",
        s.retained, s.percent_retained
    );
    println!("  failed     {:>7}  {:6.2} %", s.failed, s.percent_failed);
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
    match s.area_in {
        Some(area_in) => println!("  area A_in  {area_in:.9}"),
        None => println!(
            "  area A_in  n/a: seeds from a file are not spread evenly over the area, so the \
             percentages are of seeds only"
        ),
    }
    if let Some(valleys) = &s.valleys {
        println!("  seeds in   the {valleys} valleys of the ribs");
    }
    if let Some(shard) = &s.shard {
        println!("  shard      {shard} of {} seeds", s.seeds_total);
    }
    println!(
        "  {} RHS evaluations (rtol {:e}, t_max {})",
        s.rhs_evaluations, s.rtol, s.t_max
    );
}
