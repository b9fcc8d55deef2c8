//! `peristome probe`: every kernel of the selected surface model at one point of a model config.

use std::path::PathBuf;

use peristome::format::shortest;
use peristome::study::probe::{probe, Probe};

use super::input::{out_dir, print_written, write_atomically};
use super::options::{ConfigArg, Format, PointArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub point: PointArgs,
    #[command(flatten)]
    pub format: Format,
    /// Write probe.json (the keys of --json) into this folder.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let dir = args.out.as_deref().map(out_dir).transpose()?;
    // Not checked for folds: a probe is how one looks at a doubtful surface.
    let surface = loaded.surface_unchecked()?;
    let probe = probe(
        &loaded,
        &surface,
        args.point.s,
        args.point.theta,
        args.point.sdot,
        args.point.thetadot,
    )?;
    let json = serde_json::to_string_pretty(&probe)?;
    let written: Vec<PathBuf> = dir.iter().map(|dir| dir.join("probe.json")).collect();
    for path in &written {
        write_atomically(path, (json.clone() + "\n").as_bytes())?;
    }
    if args.format.json {
        println!("{json}");
    } else {
        print_table(&probe);
        print_written(&written, 5);
    }
    Ok(())
}

fn print_table(p: &Probe) {
    let v = |x: [f64; 3]| format!("({:.9}, {:.9}, {:.9})", x[0], x[1], x[2]);
    println!(
        "{} at s = {}, theta = {} (edges theta1 = {:.6}, theta2 = {:.6})",
        p.config,
        shortest(p.s),
        shortest(p.theta),
        p.theta1,
        p.theta2
    );
    println!(
        "  velocity (s', theta')  ({}, {})",
        shortest(p.sdot),
        shortest(p.thetadot)
    );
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
