//! `peristome probe`: every kernel of the selected surface model at one point of a model config.

use std::path::PathBuf;

use serde::Serialize;

use super::input::load;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name (example, cylindrical, flared, ribbed, toothed,
    /// steep, raised); default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// Position along the rim, between the first and last knots.
    #[arg(long, allow_hyphen_values = true)]
    pub s: f64,
    /// Position around the cross-section.
    #[arg(long, allow_hyphen_values = true)]
    pub theta: f64,
    /// Velocity ds/dt.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub sdot: f64,
    /// Velocity dtheta/dt.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub thetadot: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Everything probe prints.
#[derive(Debug, Serialize)]
struct Probe {
    config: String,
    model: String,
    s: f64,
    theta: f64,
    sdot: f64,
    thetadot: f64,
    theta1: f64,
    theta2: f64,
    /// P in frame components (T, N, B) and Cartesian (x, y, z).
    p_frame: [f64; 3],
    p_cartesian: [f64; 3],
    g11: f64,
    g12: f64,
    g22: f64,
    sqrt_det_g: f64,
    /// Unit normal in frame components.
    normal: [f64; 3],
    ez_dot_n: f64,
    friction_ratio: f64,
    sdd: f64,
    thetadd: f64,
    energy: f64,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = load(args.config.as_deref())?;
    let file = &loaded.file;
    let kernels = loaded.kernels();
    // Not checked for folds: a probe is how one looks at a doubtful surface.
    let surface = loaded.surface_unchecked()?;
    let knots = &surface.config.parameters.s;
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    anyhow::ensure!(
        (lo..=hi).contains(&args.s),
        "--s {} is outside the surface: the knots of {file} run from {lo} to {hi}",
        args.s
    );
    let mut jets = vec![0.0; surface.len()];
    surface.fill(args.s, &mut jets);
    let (s, t) = (args.s, args.theta);
    let p = kernels.position(&jets, s, t);
    let m = kernels.metric(&jets, s, t);
    let n = kernels.normal(&jets, s, t);
    let [sdd, thetadd] = kernels.accel(&jets, s, t, args.sdot, args.thetadot);
    let probe = Probe {
        config: file.clone(),
        model: loaded.model.name.to_string(),
        s,
        theta: t,
        sdot: args.sdot,
        thetadot: args.thetadot,
        theta1: surface.edges(s).0,
        theta2: surface.edges(s).1,
        p_frame: p.frame,
        p_cartesian: p.cartesian,
        g11: m.g11,
        g12: m.g12,
        g22: m.g22,
        sqrt_det_g: m.sqrt_det,
        normal: n.n,
        ez_dot_n: n.ez_n,
        friction_ratio: n.friction,
        sdd,
        thetadd,
        energy: kernels.energy(&jets, s, t, args.sdot, args.thetadot),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&probe)?);
    } else {
        print_table(&probe);
    }
    Ok(())
}

fn print_table(p: &Probe) {
    let v = |x: [f64; 3]| format!("({:.9}, {:.9}, {:.9})", x[0], x[1], x[2]);
    println!(
        "{} at s = {}, theta = {} (edges theta1 = {:.6}, theta2 = {:.6})",
        p.config, p.s, p.theta, p.theta1, p.theta2
    );
    println!("  velocity (s', theta')  ({}, {})", p.sdot, p.thetadot);
    println!("  P in (T, N, B)         {}", v(p.p_frame));
    println!("  P in (x, y, z)         {}", v(p.p_cartesian));
    println!(
        "  G11, G12, G22          {:.9}, {:.9}, {:.9}",
        p.g11, p.g12, p.g22
    );
    println!("  sqrt(det G)            {:.9}", p.sqrt_det_g);
    println!("  n in (T, N, B)         {}", v(p.normal));
    println!("  e_z . n                {:.9}", p.ez_dot_n);
    println!("  F/N (stable if < mu)   {:.9}", p.friction_ratio);
    println!("  (s'', theta'')         ({:.9}, {:.9})", p.sdd, p.thetadd);
    println!("  energy E               {:.9}", p.energy);
}
