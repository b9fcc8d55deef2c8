//! `peristome capture`: the dynamic outcome of every seed (SI 2C) with counts, percentages,
//! the area A and the capture area A_in; optionally a per-seed CSV and a JSON summary. With
//! `--shard K/N` it runs every N-th seed from the K-th, for `peristome merge`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use peristome::kernels::Peristome;
use peristome::plot::{category_map, Category, Labels, OUTCOME_COLOURS};
use peristome_runtime::{
    read_seeds_csv, seed_surface, summarise, Counts, Outcome, Seed, SurfaceKernels,
    DEFAULT_SEED_LIMIT,
};
use serde::{Deserialize, Serialize};

use super::input::{load, out_dir, progress, run_trajectories_interruptibly, write_atomically};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name (example, cylindrical, flared, ribbed, toothed,
    /// steep, raised); default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// Seed spacing on the surface (SI 2A).
    #[arg(long, default_value_t = 0.05, conflicts_with = "seeds")]
    pub delta: f64,
    /// Read the seeds from a CSV of (s, theta) instead of spreading them.
    #[arg(long)]
    pub seeds: Option<PathBuf>,
    /// Write capture.csv (one row per seed), capture.json (the summary) and maps of the
    /// outcomes (PNG and SVG) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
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

/// The summary of a capture run (nothing in it depends on timing or threads, so reruns and
/// merged shards reproduce it byte for byte).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub config: String,
    pub name: String,
    pub model_hash: String,
    pub version: String,
    /// "K/N" for one shard of a run, absent for a whole run.
    pub shard: Option<String>,
    /// Seeds in this file, and in the whole run.
    pub seeds: usize,
    pub seeds_total: usize,
    pub delta: Option<f64>,
    pub fell_in: usize,
    pub fell_out: usize,
    pub retained: usize,
    pub failed: usize,
    pub percent_in: f64,
    pub percent_out: f64,
    pub percent_retained: f64,
    pub percent_failed: f64,
    /// A of the smooth surface for a model with ribs (A_in is measured on it, SI 2C).
    pub area: f64,
    pub area_error: f64,
    pub area_in: f64,
    /// True when the model has ribs, so that `area` is the smooth surface's.
    #[serde(default)]
    pub ribbed: bool,
    pub rtol: f64,
    pub atol: f64,
    pub t_max: f64,
    pub rhs_evaluations: u64,
}

impl Summary {
    /// Sets the counts, percentages and A_in from `counts` (as the runtime's statistics do).
    pub fn set_counts(&mut self, counts: &Counts) {
        self.fell_in = counts.fell_in;
        self.fell_out = counts.fell_out;
        self.retained = counts.retained;
        self.failed = counts.failed;
        self.percent_in = counts.percent(Outcome::In);
        self.percent_out = counts.percent(Outcome::Out);
        self.percent_retained = counts.percent(Outcome::Retained);
        self.percent_failed = counts.percent(Outcome::Failed);
        let fraction = counts.percent(Outcome::In) / 100.0;
        self.area_in = fraction * self.area;
    }
}

pub fn run(args: &Args, quiet: bool) -> anyhow::Result<()> {
    let loaded = load(args.config.as_deref())?;
    let kernels = Peristome;
    let (surface, settings) = loaded.surface()?;
    let all: Vec<Seed> = match &args.seeds {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            read_seeds_csv(&surface, &text, &path.display().to_string())?
        }
        None => seed_surface(&surface, &kernels, args.delta, DEFAULT_SEED_LIMIT)?,
    };
    // (index in the whole run, seed)
    let mine: Vec<(usize, Seed)> = all
        .iter()
        .copied()
        .enumerate()
        .filter(|(i, _)| args.shard.is_none_or(|(k, n)| i % n == k - 1))
        .collect();
    let seeds: Vec<Seed> = mine.iter().map(|m| m.1).collect();
    // Locked, and known to be writable, before the trajectories.
    if let Some(dir) = &args.out {
        out_dir(dir)?;
    }
    if args.check {
        println!(
            "{}: {} of {} seeds; nothing run",
            loaded.file,
            seeds.len(),
            all.len()
        );
        return Ok(());
    }
    let start = Instant::now();
    let bar = progress(seeds.len() as u64, "trajectories", quiet);
    let trajectories = run_trajectories_interruptibly(&surface, &kernels, &seeds, &settings, &bar)?;
    let seconds = start.elapsed().as_secs_f64();
    let capture = summarise(&surface, &kernels, trajectories);
    let mut summary = Summary {
        config: loaded.file.clone(),
        name: surface.config.name.clone(),
        model_hash: loaded.model_hash(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        shard: args.shard.map(|(k, n)| format!("{k}/{n}")),
        seeds: seeds.len(),
        seeds_total: all.len(),
        delta: args.seeds.is_none().then_some(args.delta),
        fell_in: 0,
        fell_out: 0,
        retained: 0,
        failed: 0,
        percent_in: 0.0,
        percent_out: 0.0,
        percent_retained: 0.0,
        percent_failed: 0.0,
        area: capture.area.value,
        area_error: capture.area.error,
        area_in: 0.0,
        ribbed: surface
            .config
            .ribs
            .as_ref()
            .is_some_and(|r| r.height != 0.0),
        rtol: settings.rtol,
        atol: settings.atol,
        t_max: settings.t_max,
        rhs_evaluations: capture.trajectories.iter().map(|t| t.rhs_evaluations).sum(),
    };
    summary.set_counts(&capture.counts);
    // One set: the CSV, the summary and the maps replace the earlier ones together.
    let set = peristome::output::OneSet::begin();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let rows: Vec<String> = mine
            .iter()
            .zip(&capture.trajectories)
            .map(|((index, _), t)| csv_row(*index, t))
            .collect();
        write_files(&dir, &rows, &summary)?;
        let outcomes: Vec<(Seed, Outcome)> = capture
            .trajectories
            .iter()
            .map(|t| (t.seed, t.outcome()))
            .collect();
        draw_maps(&dir, &surface, &outcomes, &summary)?;
    }
    set.commit(super::input::interrupted)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print_summary(&summary);
        println!(
            "  {:.1} ms on {} threads",
            seconds * 1e3,
            rayon::current_num_threads()
        );
    }
    Ok(())
}

/// The header of capture.csv.
pub const CSV_HEADER: &str =
    "index,s,theta,outcome,reason,time,s_end,theta_end,x_end,y_end,z_end,reflections";

fn csv_row(index: usize, t: &peristome_runtime::Trajectory) -> String {
    let [x, y, z] = t.end_point;
    format!(
        "{index},{:?},{:?},{},{},{:?},{:?},{:?},{:?},{:?},{:?},{}",
        t.seed.s,
        t.seed.theta,
        t.outcome().name(),
        t.ending.reason().replace(',', ";"),
        t.time,
        t.end[0],
        t.end[1],
        x,
        y,
        z,
        t.reflections
    )
}

/// Writes capture.csv (rows in seed order) and capture.json.
pub fn write_files(dir: &Path, rows: &[String], summary: &Summary) -> anyhow::Result<()> {
    let mut csv = String::with_capacity(100 * (rows.len() + 1));
    writeln!(csv, "{CSV_HEADER}")?;
    for row in rows {
        writeln!(csv, "{row}")?;
    }
    write_atomically(&dir.join("capture.csv"), csv.as_bytes())?;
    let json = serde_json::to_string_pretty(summary)? + "\n";
    write_atomically(&dir.join("capture.json"), json.as_bytes())
}

/// Maps of where each seed goes: on (s, theta), and seen from above with both halves.
pub fn draw_maps(
    dir: &Path,
    surface: &peristome_runtime::Surface,
    outcomes: &[(Seed, Outcome)],
    summary: &Summary,
) -> anyhow::Result<()> {
    let kernels = Peristome;
    let mut jets = vec![0.0; surface.len()];
    let mut on_surface: [Vec<(f64, f64)>; 4] = Default::default();
    let mut top: [Vec<(f64, f64)>; 4] = Default::default();
    for (seed, outcome) in outcomes {
        let k = Outcome::ALL.iter().position(|o| o == outcome).unwrap_or(3);
        on_surface[k].push((seed.s, seed.theta));
        surface.fill(seed.s, &mut jets);
        let [x, y, _] = kernels.position(&jets, seed.s, seed.theta).cartesian;
        top[k].push((x, y));
        top[k].push((-x, y));
    }
    let categories = |points: [Vec<(f64, f64)>; 4]| -> Vec<Category<'static>> {
        points
            .into_iter()
            .zip(Outcome::ALL)
            .zip(OUTCOME_COLOURS)
            .map(|((points, o), colour)| Category {
                name: o.name(),
                colour,
                points,
            })
            .collect()
    };
    let title = format!(
        "where seeds of {} go (percent in {:.1})",
        summary.name, summary.percent_in
    );
    category_map(
        &dir.join("capture-s-theta"),
        &Labels {
            title: &title,
            x: "s",
            y: "theta (rad)",
        },
        &categories(on_surface),
    )?;
    category_map(
        &dir.join("capture-top"),
        &Labels {
            title: &title,
            x: "x",
            y: "y",
        },
        &categories(top),
    )?;
    Ok(())
}

pub fn print_summary(s: &Summary) {
    println!("{} ({}): {} seeds", s.config, s.name, s.seeds);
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
    println!("  area A_in  {:.9}", s.area_in);
    if let Some(shard) = &s.shard {
        println!("  shard      {shard} of {} seeds", s.seeds_total);
    }
    println!(
        "  {} RHS evaluations (rtol {:e}, t_max {})",
        s.rhs_evaluations, s.rtol, s.t_max
    );
}
