//! `peristome trajectory`: one trajectory from rest (or a given velocity), sampled evenly on the
//! integrator's dense output, as CSV and plots on (s, theta) and seen from above.

use peristome::format::shortest;
use std::path::PathBuf;

use peristome::study::trajectory::{draw, record};
use serde::Serialize;

use super::input::{out_dir, print_written, write_atomically};
use super::options::{ConfigArg, Format, PointArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub point: PointArgs,
    /// Time between samples.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.01)]
    pub dt: f64,
    /// Write trajectory.csv and the plots into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

#[derive(Debug, Serialize)]
struct Report {
    config: String,
    model: String,
    outcome: &'static str,
    reason: String,
    time: f64,
    end: [f64; 4],
    end_point: [f64; 3],
    reflections: u32,
    energy_start: f64,
    energy_end: f64,
    accepted_steps: u32,
    rejected_steps: u32,
    rhs_evaluations: u64,
    samples: usize,
    files: Vec<String>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let recorded = record(
        &loaded,
        [
            args.point.s,
            args.point.theta,
            args.point.sdot,
            args.point.thetadot,
        ],
        args.dt,
    )?;
    let t = &recorded.trajectory;
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let mut table = csv::Writer::from_writer(Vec::new());
        table.write_record([
            "t", "s", "theta", "sdot", "thetadot", "x", "y", "z", "energy",
        ])?;
        for sample in &recorded.samples {
            let [s, theta, sd, td] = sample.state;
            let [x, y, z] = sample.point;
            table.serialize((sample.t, s, theta, sd, td, x, y, z, sample.energy))?;
        }
        let file = dir.join("trajectory.csv");
        write_atomically(&file, &table.into_inner()?)?;
        files.push(file.display().to_string());
        let title = format!(
            "trajectory from (s, theta) = ({}, {}): {}",
            args.point.s,
            args.point.theta,
            t.outcome().name()
        );
        files.extend(
            draw(&dir, &loaded, &recorded, &title)?
                .iter()
                .map(|p| p.display().to_string()),
        );
    }
    let report = Report {
        config: loaded.file.clone(),
        model: loaded.model.name.to_string(),
        outcome: t.outcome().name(),
        reason: t.ending.reason(),
        time: t.time,
        end: t.end,
        end_point: t.end_point,
        reflections: t.reflections,
        energy_start: t.energy_start,
        energy_end: t.energy_end,
        accepted_steps: t.accepted_steps,
        rejected_steps: t.rejected_steps,
        rhs_evaluations: t.rhs_evaluations,
        samples: recorded.samples.len(),
        files,
    };
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{} from (s, theta) = ({}, {})",
            loaded.label(),
            shortest(args.point.s),
            shortest(args.point.theta)
        );
        println!(
            "  outcome        {} ({}) at t = {:.6}",
            report.outcome, report.reason, report.time
        );
        println!(
            "  end (s, theta) ({:.6}, {:.6}), point ({:.6}, {:.6}, {:.6})",
            report.end[0],
            report.end[1],
            report.end_point[0],
            report.end_point[1],
            report.end_point[2]
        );
        println!("  reflections    {}", report.reflections);
        println!(
            "  energy         {:.12} -> {:.12}",
            report.energy_start, report.energy_end
        );
        println!(
            "  steps          {} accepted, {} rejected, {} RHS evaluations",
            report.accepted_steps, report.rejected_steps, report.rhs_evaluations
        );
        print_written(&report.files, 14);
    }
    Ok(())
}
