//! `peristome verify`: re-checks the generated kernels of the selected model against finite
//! differences at random points of a model config, and fails when an error is too large.

use std::path::PathBuf;

use peristome::verify::verify;

use super::input::load;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name (example, cylindrical, flared, ribbed, toothed,
    /// steep, raised); default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// Random points to check.
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Seed of the random points.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Largest relative error accepted (central differences with step 1e-5 reach about 1e-9).
    #[arg(long, default_value_t = 1e-6)]
    pub tolerance: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = load(args.config.as_deref())?;
    let (surface, _) = loaded.surface()?;
    anyhow::ensure!(args.points > 0, "--points must be at least 1");
    let worst = verify(&surface, loaded.kernels(), args.points, args.seed);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&worst)?);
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
