//! `peristome ribs`: the ribs and teeth study (SI 1A, 2C). The rib height eps steps from 0 for
//! sinusoidal ridges (m = 1), ridges (m = 4) and teeth (m = 40), seeding in the valleys; each
//! step gives the fall-in fraction, the surface area A(eps) and dE = c_g A_in - A(eps).

use std::fmt::Write as _;
use std::path::PathBuf;

use peristome::energy::{net_energy, GAINS};
use peristome::plot::{panel_grid, Panel};
use serde::Serialize;

use super::input::{load, out_dir, progress, write_atomically};
use super::sweep::{compute_step, Param, Row, Spec};

/// The rib sharpness of each family.
pub const FAMILIES: [(&str, u32); 3] = [
    ("sinusoidal, m = 1", 1),
    ("ridges, m = 4", 4),
    ("teeth, m = 40", 40),
];

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name; its own [ribs] are replaced by the study's.
    pub config: Option<PathBuf>,
    /// Largest rib height.
    #[arg(long, default_value_t = 0.02)]
    pub to: f64,
    /// Number of heights, 0 included.
    #[arg(long, default_value_t = 6)]
    pub steps: usize,
    /// Rib wavenumber (per unit arc length of the base curve).
    #[arg(long, default_value_t = 40.0)]
    pub wavenumber: f64,
    /// Seed spacing.
    #[arg(long, default_value_t = 0.05)]
    pub delta: f64,
    /// Write ribs.csv, ribs.json and the figure into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One rib height of one family.
#[derive(Debug, Serialize)]
pub struct Step {
    pub family: &'static str,
    pub sharpness: u32,
    pub row: Row,
}

/// Runs the study, writes the outputs and returns the steps.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Step>> {
    anyhow::ensure!(
        (2..=100).contains(&args.steps),
        "--steps must be between 2 and 100"
    );
    anyhow::ensure!(
        args.to > 0.0 && args.to.is_finite(),
        "--to must be a positive height"
    );
    let mut loaded = load(args.config.as_deref())?;
    // Locked, and known to be writable, before any computing.
    if let Some(dir) = &args.out {
        out_dir(dir)?;
    }
    // The study sets the ribs itself.
    loaded.config.ribs = None;
    let bar = progress((FAMILIES.len() * args.steps) as u64, "ribs study", quiet);
    let mut steps = Vec::new();
    for (family, sharpness) in FAMILIES {
        let spec = Spec {
            param: Param::Ribs,
            delta: args.delta,
            mu: None,
            wavenumber: args.wavenumber,
            sharpness,
        };
        for i in 0..args.steps {
            let eps = args.to * i as f64 / (args.steps - 1) as f64;
            steps.push(Step {
                family,
                sharpness,
                row: compute_step(&loaded, &spec, eps, &mut None)?,
            });
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let mut csv =
            String::from("sharpness,eps,percent_in,percent_out,area_smooth,area_in,surface_area");
        for g in GAINS {
            write!(csv, ",dE_cg_{g}")?;
        }
        csv.push('\n');
        for s in &steps {
            let r = &s.row;
            write!(
                csv,
                "{},{:?},{:?},{:?},{:?},{:?},{:?}",
                s.sharpness,
                r.value,
                r.percent_in,
                r.percent_out,
                r.area,
                r.area_in,
                r.surface_area
            )?;
            for g in GAINS {
                write!(
                    csv,
                    ",{:?}",
                    net_energy(r.area_in, r.surface_area, g, 1.0, 1.0, 1.0)
                )?;
            }
            csv.push('\n');
        }
        write_atomically(&dir.join("ribs.csv"), csv.as_bytes())?;
        write_atomically(
            &dir.join("ribs.json"),
            serde_json::to_string_pretty(&steps)?.as_bytes(),
        )?;
        let per_family = |f: &dyn Fn(&Row) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
            FAMILIES
                .iter()
                .map(|(name, m)| {
                    let points = steps
                        .iter()
                        .filter(|s| s.sharpness == *m)
                        .map(|s| (s.row.value, f(&s.row)))
                        .collect();
                    (name.to_string(), points)
                })
                .collect()
        };
        let panels = [
            Panel {
                title: "fall-in fraction".into(),
                series: per_family(&|r| r.percent_in),
                x: "rib height eps",
                y: "falls in (% of seeds)",
            },
            Panel {
                title: "surface area A(eps)".into(),
                series: per_family(&|r| r.surface_area),
                x: "rib height eps",
                y: "A",
            },
            Panel {
                title: "dE = 1.5 A_in - A(eps)".into(),
                series: per_family(&|r| net_energy(r.area_in, r.surface_area, 1.5, 1.0, 1.0, 1.0)),
                x: "rib height eps",
                y: "dE",
            },
        ];
        panel_grid(
            &dir.join("ribs"),
            "ribs and teeth: valley seeding, wavenumber as given",
            (1, 3),
            &panels,
        )?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&steps)?);
    } else {
        println!(
            "{}: rib height 0 to {} in {} steps, wavenumber {}",
            loaded.file, args.to, args.steps, args.wavenumber
        );
        println!(
            "  {:<20} {:>8} {:>8} {:>8} {:>10} {:>10}",
            "family", "eps", "in %", "out %", "A(eps)", "dE(1.5)"
        );
        for s in &steps {
            let r = &s.row;
            println!(
                "  {:<20} {:>8.4} {:>8.2} {:>8.2} {:>10.6} {:>10.6}",
                s.family,
                r.value,
                r.percent_in,
                r.percent_out,
                r.surface_area,
                net_energy(r.area_in, r.surface_area, 1.5, 1.0, 1.0, 1.0)
            );
        }
    }
    Ok(steps)
}
