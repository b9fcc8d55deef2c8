//! `peristome energy`: the energetics of flaring (SI eq. 18, section 2D). From a flaring study
//! (run here, or read from a `sweep --param flaring` folder) it computes dE = c_g A_in^beta_g -
//! c_c A^beta_c for (beta_g, beta_c) in {0.2, 1, 2.5}^2, c_c = 1 and c_g from 1 to 2.25, plots
//! dE against W2/W1 as a 3 x 3 grid of panels (the reference's Fig. S5 layout) and says, for
//! each panel and c_g, whether dE rises, falls or has an interior maximum.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use peristome::energy::{net_energy, Shape, BETAS, GAINS};
use peristome::plot::{panel_grid, Panel};
use serde::Serialize;

use super::input::{load, out_dir, progress, write_atomically};
use super::sweep::{compute_step, Param, Row, Spec};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name; default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// Read the flaring study from this `sweep --param flaring --out` folder instead of
    /// running it.
    #[arg(long, conflicts_with = "config")]
    pub sweep: Option<PathBuf>,
    /// Largest flaring scale beta (the study runs from 0).
    #[arg(long, default_value_t = 2.0)]
    pub to: f64,
    /// Number of flaring values.
    #[arg(long, default_value_t = 11)]
    pub steps: usize,
    /// Seed spacing.
    #[arg(long, default_value_t = 0.05)]
    pub delta: f64,
    /// Write energy.csv, energy.json and the 3 x 3 figure into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The shape of dE against W2/W1 for one panel and gain: `shape` is the trend (a least-squares
/// quadratic), `strict_shape` follows every step, seed jitter included.
#[derive(Debug, Serialize)]
pub struct Verdict {
    pub beta_g: f64,
    pub beta_c: f64,
    pub c_g: f64,
    pub shape: Shape,
    pub strict_shape: Shape,
}

/// Runs the study (or reads it), writes the outputs and returns the verdicts.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Verdict>> {
    let start = std::time::Instant::now();
    let rows: Vec<Row> = match &args.sweep {
        Some(dir) => {
            let path = dir.join("sweep.json");
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            serde_json::from_str(&text)
                .with_context(|| format!("{} is not the output of a sweep", path.display()))?
        }
        None => {
            anyhow::ensure!(
                (2..=200).contains(&args.steps),
                "--steps must be between 2 and 200"
            );
            anyhow::ensure!(
                args.to > 0.0 && args.to.is_finite(),
                "--to must be positive"
            );
            let loaded = load(args.config.as_deref())?;
            let spec = Spec {
                param: Param::Flaring,
                delta: args.delta,
                mu: None,
                wavenumber: 0.0,
                sharpness: 1,
            };
            let bar = progress(args.steps as u64, "flaring study", quiet);
            let mut rows = Vec::with_capacity(args.steps);
            for i in 0..args.steps {
                let beta = args.to * i as f64 / (args.steps - 1) as f64;
                rows.push(compute_step(&loaded, &spec, beta, &mut None)?);
                bar.inc(1);
            }
            bar.finish_and_clear();
            rows
        }
    };
    anyhow::ensure!(rows.len() >= 2, "a flaring study needs at least two steps");
    let mut verdicts = Vec::new();
    let mut panels = Vec::new();
    let mut csv = String::from("beta_g,beta_c,c_g,flaring_scale,w2_w1,area,area_in,dE\n");
    for &beta_g in &BETAS {
        for &beta_c in &BETAS {
            let mut series = Vec::new();
            for &c_g in &GAINS {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .map(|r| {
                        (
                            r.flaring_w2_w1,
                            net_energy(r.area_in, r.area, c_g, beta_g, 1.0, beta_c),
                        )
                    })
                    .collect();
                for (r, (_, de)) in rows.iter().zip(&points) {
                    writeln!(
                        csv,
                        "{beta_g:?},{beta_c:?},{c_g:?},{:?},{:?},{:?},{:?},{de:?}",
                        r.value, r.flaring_w2_w1, r.area, r.area_in
                    )?;
                }
                let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
                verdicts.push(Verdict {
                    beta_g,
                    beta_c,
                    c_g,
                    shape: Shape::trend(&xs, &ys),
                    strict_shape: Shape::of(&ys),
                });
                series.push((format!("c_g = {c_g}"), points));
            }
            panels.push(Panel {
                title: format!("beta_g = {beta_g}, beta_c = {beta_c}"),
                series,
                x: "W2/W1",
                y: "dE",
            });
        }
    }
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        write_atomically(&dir.join("energy.csv"), csv.as_bytes())?;
        write_atomically(
            &dir.join("energy.json"),
            serde_json::to_string_pretty(&verdicts)?.as_bytes(),
        )?;
        panel_grid(
            &dir.join("energy"),
            "net energy dE = c_g A_in^beta_g - A^beta_c against flaring W2/W1 (c_c = 1)",
            (3, 3),
            &panels,
        )?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&verdicts)?);
    } else {
        println!(
            "dE against W2/W1 over {} flaring steps (W2/W1 from {:.3} to {:.3}), {:.2} s",
            rows.len(),
            rows[0].flaring_w2_w1,
            rows[rows.len() - 1].flaring_w2_w1,
            start.elapsed().as_secs_f64()
        );
        for chunk in verdicts.chunks(GAINS.len()) {
            let shapes: Vec<String> = chunk
                .iter()
                .map(|v| {
                    if v.shape == v.strict_shape {
                        format!("{}: {}", v.c_g, v.shape.describe())
                    } else {
                        format!(
                            "{}: {} (step by step: {})",
                            v.c_g,
                            v.shape.describe(),
                            v.strict_shape.describe()
                        )
                    }
                })
                .collect();
            println!(
                "  beta_g = {:<3} beta_c = {:<3}  {}",
                chunk[0].beta_g,
                chunk[0].beta_c,
                shapes.join("; ")
            );
        }
    }
    Ok(verdicts)
}
