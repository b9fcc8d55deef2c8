//! `peristome prey`: the finite-sized prey model (see [`peristome::study::prey`]).

use peristome::format::{fixed, shortest};
use std::f64::consts::FRAC_PI_4;
use std::path::PathBuf;

use peristome::study::prey::{prey_report, write_figures, PreyReport};

use super::input::{out_dir, print_written};
use super::options::Format;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Half the angle between the prey's two legs, radians (0 < alpha < pi/2).
    #[arg(long, default_value_t = FRAC_PI_4, allow_hyphen_values = true)]
    pub alpha: f64,
    /// Leg length in peristome radii (rho tan(alpha) <= 1); default: the optimal size rho*.
    #[arg(long, allow_hyphen_values = true)]
    pub rho: Option<f64>,
    /// Friction coefficient.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub mu: f64,
    /// Write the figures (PNG and SVG) and their data (CSV) of this prey into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut report = prey_report(args.alpha, args.rho, args.mu)?;
    if let Some(dir) = &args.out {
        report.files = write_figures(&out_dir(dir)?, report.alpha, report.rho)?;
    }
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

pub fn print_report(r: &PreyReport) {
    println!(
        "prey alpha = {:.6}, rho = {:.6}, mu = {}",
        r.alpha,
        r.rho,
        shortest(r.mu)
    );
    println!("  efficiency f(alpha, rho)   {}", fixed(r.efficiency_f, 9));
    println!(
        "  theta_c (closed form)      {} rad: {}",
        fixed(r.theta_c, 9),
        r.regime
    );
    println!(
        "  theta_c (direct solve)     {} rad",
        fixed(r.theta_c_direct, 9)
    );
    println!(
        "  small-mu mu / (1 + f)      {} rad",
        fixed(r.theta_c_small_mu, 9)
    );
    println!(
        "  reference eq. 23 as printed {} rad (see the notes in src/prey.rs)",
        fixed(r.theta_c_as_printed_eq23, 9)
    );
    println!("  mu_c (tumbles above)       {}", fixed(r.mu_c, 6));
    println!("  mu_w (wedged above)        {}", fixed(r.mu_w, 6));
    println!("  rho*(alpha)                {}", fixed(r.rho_star, 9));
    println!(
        "  gain G(alpha)              {} ({:.2} %)",
        fixed(r.gain, 9),
        100.0 * r.gain
    );
    print_written(&r.files, 26);
}
