//! `peristome prey`: the finite-sized prey model (SI section 3) for one prey and friction, with
//! the direct equilibrium solve beside the closed forms, and the figures of the reference's
//! Fig. S7 layout: theta_c against mu, the efficiency f(alpha, rho) with the optimal path, and
//! the gain G(alpha).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::path::PathBuf;

use peristome::plot::{line_plot, value_map_with_path, Labels};
use peristome::prey::{gain, rho_star, theta_c_direct, Prey};
use serde::Serialize;

use super::input::out_dir;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Half the angle between the prey's two legs, radians (0 < alpha < pi/2).
    #[arg(long, default_value_t = FRAC_PI_4)]
    pub alpha: f64,
    /// Leg length in peristome radii (rho tan(alpha) <= 1); default: the optimal size rho*.
    #[arg(long)]
    pub rho: Option<f64>,
    /// Friction coefficient.
    #[arg(long, default_value_t = 0.1)]
    pub mu: f64,
    /// Write the figures (PNG and SVG) and their data (CSV) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Report {
    alpha: f64,
    rho: f64,
    mu: f64,
    efficiency_f: f64,
    theta_c: f64,
    theta_c_direct: f64,
    regime: &'static str,
    theta_c_small_mu: f64,
    theta_c_as_printed_eq23: f64,
    mu_c: f64,
    mu_wedge: f64,
    rho_star: f64,
    gain: f64,
    files: Vec<String>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.mu.is_finite() && args.mu >= 0.0,
        "--mu must be a non-negative number, got {}",
        args.mu
    );
    let rho = args.rho.unwrap_or_else(|| rho_star(args.alpha));
    let prey = Prey::new(args.alpha, rho)?;
    let regime = if args.mu >= prey.mu_wedge() {
        "wedged (holds at every inclination)"
    } else if args.mu > prey.mu_c() {
        "tumbles at theta = alpha"
    } else {
        "slips"
    };
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        files.extend(figures(&dir)?);
    }
    let report = Report {
        alpha: args.alpha,
        rho,
        mu: args.mu,
        efficiency_f: prey.efficiency(),
        theta_c: prey.theta_c(args.mu),
        theta_c_direct: theta_c_direct(&prey, args.mu),
        regime,
        theta_c_small_mu: prey.theta_c_small_mu(args.mu),
        theta_c_as_printed_eq23: prey.theta_c_as_printed(args.mu),
        mu_c: prey.mu_c(),
        mu_wedge: prey.mu_wedge(),
        rho_star: rho_star(args.alpha),
        gain: gain(args.alpha),
        files,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let r = &report;
        println!(
            "prey alpha = {:.6}, rho = {:.6}, mu = {}",
            r.alpha, r.rho, r.mu
        );
        println!("  efficiency f(rho, alpha)   {:.9}", r.efficiency_f);
        println!(
            "  theta_c (closed form)      {:.9} rad: {}",
            r.theta_c, r.regime
        );
        println!("  theta_c (direct solve)     {:.9} rad", r.theta_c_direct);
        println!("  small-mu mu / (1 + f)      {:.9} rad", r.theta_c_small_mu);
        println!(
            "  reference eq. 23 as printed {:.9} rad (see the notes in src/prey.rs)",
            r.theta_c_as_printed_eq23
        );
        println!("  mu_c (tumbles above)       {:.6}", r.mu_c);
        println!("  mu_w (wedged above)        {:.6}", r.mu_wedge);
        println!("  rho*(alpha)                {:.9}", r.rho_star);
        println!(
            "  gain G(alpha)              {:.9} ({:.2} %)",
            r.gain,
            100.0 * r.gain
        );
        for f in &r.files {
            println!("  wrote                      {f}");
        }
    }
    Ok(())
}

/// The three panels of the reference's Fig. S7, each with its data as CSV.
fn figures(dir: &std::path::Path) -> anyhow::Result<Vec<String>> {
    use std::fmt::Write as _;
    let mut files = Vec::new();
    let mut keep = |paths: [PathBuf; 2]| files.extend(paths.map(|p| p.display().to_string()));
    // (a) theta_c against mu at alpha = pi/4, rho = rho*.
    let prey = Prey::new(FRAC_PI_4, rho_star(FRAC_PI_4))?;
    let curve: Vec<(f64, f64)> = (0..=400)
        .map(|i| {
            let mu = 3.0 * i as f64 / 400.0;
            (mu, prey.theta_c(mu))
        })
        .collect();
    let point_mass: Vec<(f64, f64)> = curve
        .iter()
        .map(|(mu, _)| (*mu, mu.atan().min(FRAC_PI_2)))
        .collect();
    let mut csv = String::from("mu,theta_c,theta_c_point_mass\n");
    for ((mu, t), (_, p)) in curve.iter().zip(&point_mass) {
        writeln!(csv, "{mu:?},{t:?},{p:?}")?;
    }
    super::input::write_atomically(&dir.join("prey-theta-c.csv"), csv.as_bytes())?;
    let title = format!(
        "theta_c against mu (alpha = pi/4, rho = rho* = {:.4}); mu_c = {:.3}",
        prey.rho,
        prey.mu_c()
    );
    keep(line_plot(
        &dir.join("prey-theta-c"),
        &Labels {
            title: &title,
            x: "friction coefficient mu",
            y: "critical inclination theta_c (rad)",
        },
        &[
            ("prey at rho*", curve),
            ("point mass: tan(theta_c) = mu", point_mass),
        ],
    )?);
    // (b) f(alpha, rho) over the domain rho tan(alpha) <= 1, with the path rho*(alpha).
    let mut grid = Vec::new();
    let mut csv = String::from("alpha,rho,f\n");
    for i in 1..80 {
        let alpha = FRAC_PI_2 * i as f64 / 80.0;
        for j in 1..=60 {
            let rho = (1.0 / alpha.tan()).min(2.0) * j as f64 / 60.0;
            let f = Prey::new(alpha, rho)?.efficiency();
            writeln!(csv, "{alpha:?},{rho:?},{f:?}")?;
            grid.push((alpha, rho, f));
        }
    }
    super::input::write_atomically(&dir.join("prey-efficiency.csv"), csv.as_bytes())?;
    let path: Vec<(f64, f64)> = (1..80)
        .map(|i| FRAC_PI_2 * i as f64 / 80.0)
        .map(|alpha| (alpha, rho_star(alpha)))
        .filter(|(_, r)| *r <= 2.0)
        .collect();
    let top = grid.iter().map(|g| g.2).fold(0.0, f64::max);
    keep(value_map_with_path(
        &dir.join("prey-efficiency"),
        &Labels {
            title: "efficiency f(alpha, rho); larger f, less stable prey",
            x: "alpha (rad)",
            y: "rho (peristome radii)",
        },
        "f",
        &grid,
        (0.0, top),
        ("optimal size rho*(alpha)", &path),
    )?);
    // (c) G(alpha).
    let g: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let alpha = FRAC_PI_2 * i as f64 / 200.0;
            (alpha, gain(alpha))
        })
        .collect();
    let mut csv = String::from("alpha,gain\n");
    for (a, v) in &g {
        writeln!(csv, "{a:?},{v:?}")?;
    }
    super::input::write_atomically(&dir.join("prey-gain.csv"), csv.as_bytes())?;
    keep(line_plot(
        &dir.join("prey-gain"),
        &Labels {
            title: "relative gain G(alpha) = (1 - sin alpha) / (1 + sin alpha), mu << 1",
            x: "alpha (rad)",
            y: "G",
        },
        &[("G(alpha)", g)],
    )?);
    Ok(files)
}
