//! `peristome energy`: the energetics of flaring (see [`peristome::study::energy`]), from a
//! flaring study run here or read from a `sweep --param flaring` folder; a 3 x 3 grid of
//! panels (the reference's Fig. S5 layout) and, for each panel and c_g, whether dE rises,
//! falls or has an interior maximum.

use std::path::PathBuf;

use peristome::energy::GAINS;
use peristome::study::energy::{energetics, flaring_study, write_files, Source, Verdict};
use peristome::study::provenance::Provenance;
use peristome::study::sweep::{read_flaring_sweep, Row};

use super::input::{out_dir, print_written, stopped_by_user, Bar};
use super::options::{ConfigArg, Format, SeedArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// Read the flaring study from this `sweep --param flaring --out` folder instead of
    /// running it.
    #[arg(long, conflicts_with_all = ["config", "to", "steps", "delta", "valleys"])]
    pub sweep: Option<PathBuf>,
    /// Largest flaring scale beta (the study runs from 0).
    #[arg(long, allow_hyphen_values = true, default_value_t = 2.0)]
    pub to: f64,
    /// Number of flaring values from 0 to --to, both included: 2 to 1000 (the rule of every
    /// study's --steps).
    #[arg(long, allow_hyphen_values = true, default_value_t = 11)]
    pub steps: usize,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Write energy.csv, energy.json and the 3 x 3 figure into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

/// Runs the study (or reads it), writes the outputs and returns the verdicts.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Verdict>> {
    let start = std::time::Instant::now();
    // Locked, and known to be writable, before any computing.
    let out = args.out.as_deref().map(out_dir).transpose()?;
    let (rows, source): (Vec<Row>, Source) = match &args.sweep {
        Some(dir) => {
            let file = read_flaring_sweep(dir)?;
            let source = Source {
                config: file.config,
                provenance: file.identity.provenance,
                sweep: Some(dir.display().to_string()),
            };
            (file.rows, source)
        }
        None => {
            let loaded = args.config.load()?;
            args.seeding.check_applies(&loaded)?;
            let bar = Bar::new("flaring study", quiet);
            let seeding = (args.seeding.delta, args.seeding.valleys());
            let rows = flaring_study(&loaded, args.to, args.steps, seeding, &bar)
                .map_err(stopped_by_user)?;
            bar.finish();
            let source = Source {
                config: loaded.file.clone(),
                provenance: Provenance::of(&loaded, Some(args.seeding.delta), None),
                sweep: None,
            };
            (rows, source)
        }
    };
    let curves = energetics(&rows)?;
    let written = match &out {
        Some(dir) => write_files(dir, &source, &rows, &curves)?,
        None => Vec::new(),
    };
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&curves)?);
    }
    let verdicts: Vec<Verdict> = curves.into_iter().map(|c| c.verdict).collect();
    if !args.format.json {
        print_verdicts(&rows, &verdicts, start.elapsed().as_secs_f64());
        print_written(&written, 5);
    }
    Ok(verdicts)
}

/// The verdicts of the energetics of a flaring study of `rows`, which took `seconds`.
pub fn print_verdicts(rows: &[Row], verdicts: &[Verdict], seconds: f64) {
    {
        println!(
            "dE against W2/W1 over {} flaring steps (W2/W1 from {:.3} to {:.3}), {:.2} s",
            rows.len(),
            rows[0].flaring,
            rows[rows.len() - 1].flaring,
            seconds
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
}
