//! `peristome verify`: re-checks the generated kernels of the selected model against finite
//! differences at random points of a model config, and fails when an error is too large.

use std::path::PathBuf;

use peristome::verify::verify;

use super::input::{out_dir, print_written, write_atomically};
use super::options::{ConfigArg, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// Random points to check.
    #[arg(long, allow_hyphen_values = true, default_value_t = 200)]
    pub points: usize,
    /// Seed of the random points.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1)]
    pub seed: u64,
    /// Largest relative error accepted (central differences with step 1e-5 reach about 1e-9).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1e-6)]
    pub tolerance: f64,
    #[command(flatten)]
    pub format: Format,
    /// Write verify.json (the keys of --json) into this folder, whether or not the check passes.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let dir = args.out.as_deref().map(out_dir).transpose()?;
    let (surface, _) = loaded.surface()?;
    anyhow::ensure!(args.points > 0, "--points must be at least 1");
    anyhow::ensure!(
        args.tolerance > 0.0 && args.tolerance.is_finite(),
        "--tolerance must be a positive number, got {} (no error passes a NaN or negative \
         tolerance)",
        args.tolerance
    );
    let worst = verify(&surface, loaded.kernels(), args.points, args.seed);
    let json = serde_json::to_string_pretty(&worst)?;
    let written: Vec<PathBuf> = dir.iter().map(|dir| dir.join("verify.json")).collect();
    for path in &written {
        write_atomically(path, (json.clone() + "\n").as_bytes())?;
    }
    if args.format.json {
        println!("{json}");
    } else {
        println!(
            "{}: worst relative errors at {} random points",
            loaded.label(),
            args.points
        );
        for w in &worst {
            let flag = if w.relative_error <= args.tolerance {
                "ok"
            } else {
                "TOO LARGE"
            };
            println!(
                "  {:<9} {:.2e} at (s, theta) = ({:.6}, {:.6})  {flag}",
                w.kernel, w.relative_error, w.s, w.theta
            );
        }
        print_written(&written, 5);
    }
    let bad: Vec<&str> = worst
        .iter()
        .filter(|w| w.relative_error.is_nan() || w.relative_error > args.tolerance)
        .map(|w| w.kernel)
        .collect();
    anyhow::ensure!(
        bad.is_empty(),
        "{} disagree with finite differences by more than {:e}",
        bad.join(", "),
        args.tolerance
    );
    Ok(())
}
