//! `peristome capture`: the dynamic outcome of every seed (SI 2C) with counts, percentages,
//! the area A and the capture area A_in; optionally a per-seed CSV and a JSON summary.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use peristome::kernels::Peristome;
use peristome::plot::{category_map, Category, Labels, OUTCOME_COLOURS};
use peristome_runtime::{
    read_seeds_csv, run_trajectories_with, seed_surface, summarise, Capture, Outcome, Seed,
    SurfaceKernels, DEFAULT_SEED_LIMIT,
};
use serde::Serialize;

use super::input::{load, out_dir, progress, write_atomically};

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
}

/// The summary of a capture run.
#[derive(Debug, Serialize)]
struct Summary {
    config: String,
    name: String,
    model_hash: String,
    version: &'static str,
    seeds: usize,
    delta: Option<f64>,
    fell_in: usize,
    fell_out: usize,
    retained: usize,
    failed: usize,
    percent_in: f64,
    percent_out: f64,
    percent_retained: f64,
    percent_failed: f64,
    area: f64,
    area_error: f64,
    area_in: f64,
    rtol: f64,
    atol: f64,
    t_max: f64,
    threads: usize,
    seconds: f64,
    rhs_evaluations: u64,
}

pub fn run(args: &Args, quiet: bool) -> anyhow::Result<()> {
    let loaded = load(args.config.as_deref())?;
    let file = loaded.file.clone();
    let kernels = Peristome;
    let (surface, settings) = loaded.surface()?;
    let seeds: Vec<Seed> = match &args.seeds {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            read_seeds_csv(&surface, &text, &path.display().to_string())?
        }
        None => seed_surface(&surface, &kernels, args.delta, DEFAULT_SEED_LIMIT)?,
    };
    let start = Instant::now();
    let bar = progress(seeds.len() as u64, "trajectories", quiet);
    let trajectories =
        run_trajectories_with(&surface, &kernels, &seeds, &settings, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let capture = summarise(&surface, &kernels, trajectories);
    let summary = Summary {
        config: file,
        name: surface.config.name.clone(),
        model_hash: loaded.model_hash(),
        version: env!("CARGO_PKG_VERSION"),
        seeds: seeds.len(),
        delta: args.seeds.is_none().then_some(args.delta),
        fell_in: capture.counts.fell_in,
        fell_out: capture.counts.fell_out,
        retained: capture.counts.retained,
        failed: capture.counts.failed,
        percent_in: capture.counts.percent(Outcome::In),
        percent_out: capture.counts.percent(Outcome::Out),
        percent_retained: capture.counts.percent(Outcome::Retained),
        percent_failed: capture.counts.percent(Outcome::Failed),
        area: capture.area.value,
        area_error: capture.area.error,
        area_in: capture.area_in.value,
        rtol: settings.rtol,
        atol: settings.atol,
        t_max: settings.t_max,
        threads: rayon::current_num_threads(),
        seconds,
        rhs_evaluations: capture.trajectories.iter().map(|t| t.rhs_evaluations).sum(),
    };
    if let Some(dir) = &args.out {
        write_outputs(&out_dir(dir)?, &surface, &capture, &summary)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print_summary(&summary);
    }
    Ok(())
}

fn write_outputs(
    dir: &Path,
    surface: &peristome_runtime::Surface,
    capture: &Capture,
    summary: &Summary,
) -> anyhow::Result<()> {
    let mut csv =
        String::from("s,theta,outcome,reason,time,s_end,theta_end,x_end,y_end,z_end,reflections\n");
    for t in &capture.trajectories {
        let [x, y, z] = t.end_point;
        writeln!(
            csv,
            "{:?},{:?},{},{},{:?},{:?},{:?},{:?},{:?},{:?},{}",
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
        )?;
    }
    write_atomically(&dir.join("capture.csv"), csv.as_bytes())?;
    let json = serde_json::to_string_pretty(summary)?;
    write_atomically(&dir.join("capture.json"), json.as_bytes())?;
    // Maps of where each seed goes: on (s, theta), and seen from above with both halves.
    let kernels = Peristome;
    let mut jets = vec![0.0; surface.len()];
    let mut on_surface: [Vec<(f64, f64)>; 4] = Default::default();
    let mut top: [Vec<(f64, f64)>; 4] = Default::default();
    for t in &capture.trajectories {
        let k = Outcome::ALL
            .iter()
            .position(|o| *o == t.outcome())
            .unwrap_or(3);
        on_surface[k].push((t.seed.s, t.seed.theta));
        surface.fill(t.seed.s, &mut jets);
        let [x, y, _] = kernels.position(&jets, t.seed.s, t.seed.theta).cartesian;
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

fn print_summary(s: &Summary) {
    println!("{} ({}): {} seeds", s.config, s.name, s.seeds);
    println!("  fell in    {:>7}  {:6.2} %", s.fell_in, s.percent_in);
    println!("  fell out   {:>7}  {:6.2} %", s.fell_out, s.percent_out);
    println!(
        "  retained   {:>7}  {:6.2} %",
        s.retained, s.percent_retained
    );
    println!("  failed     {:>7}  {:6.2} %", s.failed, s.percent_failed);
    println!("  area A     {:.9} (+- {:.1e})", s.area, s.area_error);
    println!("  area A_in  {:.9}", s.area_in);
    println!(
        "  {:.1} ms on {} threads, {} RHS evaluations (rtol {:e}, t_max {})",
        s.seconds * 1e3,
        s.threads,
        s.rhs_evaluations,
        s.rtol,
        s.t_max
    );
}
