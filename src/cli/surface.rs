//! `peristome surface`: the surface measures (SI 1C), the area A (SI eq. 17) and the stable
//! fraction at mu, and meshes of both halves as OBJ, PLY and legacy VTK with per-vertex fields.

use std::path::PathBuf;

use peristome::mesh::{outcome_code, Mesh};
use peristome::study::surface::{surface_numbers, SurfaceNumbers};
use peristome_runtime::Seed;
use rayon::prelude::*;
use serde::Serialize;

use peristome::study::control::run_trajectories;

use super::input::{out_dir, stopped_by_user, write_atomically, Bar};
use super::options::{ConfigArg, Format, MapArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub map: MapArgs,
    /// Also run a trajectory from every vertex and add its outcome to the meshes.
    #[arg(long)]
    pub capture: bool,
    /// Write surface.obj, surface.ply and surface.vtk into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

#[derive(Debug, Serialize)]
struct Report {
    config: String,
    name: String,
    model: String,
    model_hash: String,
    config_hash: String,
    #[serde(flatten)]
    numbers: SurfaceNumbers,
    vertices: usize,
    triangles: usize,
    files: Vec<String>,
}

pub fn run(args: &Args, quiet: bool) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let (surface, settings) = loaded.surface()?;
    let mu = args.map.mu.unwrap_or(surface.config.dynamics.friction);
    anyhow::ensure!(
        mu >= 0.0 && mu.is_finite(),
        "--mu must be a non-negative number, got {mu}"
    );
    let (n_s, n_theta) = (args.map.grid[0], args.map.grid[1]);
    anyhow::ensure!(
        (2..=2000).contains(&n_s) && (2..=2000).contains(&n_theta),
        "--grid wants two numbers between 2 and 2000, got {n_s} {n_theta}"
    );
    let kernels = loaded.kernels();
    let numbers = surface_numbers(&surface, kernels, mu);
    let mut mesh = Mesh::new(&surface, kernels, n_s, n_theta, mu);
    if args.capture {
        let seeds: Vec<Seed> = mesh.coordinates[..mesh.points.len() / 2]
            .par_iter()
            .map(|&(s, theta)| Seed { s, theta })
            .collect();
        let bar = Bar::new("trajectories", quiet);
        let runs = run_trajectories(&surface, kernels, &seeds, &settings, &bar)
            .map_err(stopped_by_user)?;
        bar.finish();
        let codes: Vec<f64> = runs.iter().map(|t| outcome_code(t.outcome())).collect();
        mesh.add_half_field("outcome", &codes);
    }
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let (colour_by, lo, hi) = if args.capture {
            ("outcome", 0.0, 1.0)
        } else {
            ("stable", 0.0, 1.0)
        };
        for (name, text) in [
            ("surface.obj", mesh.to_obj(colour_by, lo, hi)),
            ("surface.ply", mesh.to_ply()),
            ("surface.vtk", mesh.to_vtk()),
        ] {
            let path = dir.join(name);
            write_atomically(&path, text.as_bytes())?;
            files.push(path.display().to_string());
        }
    }
    let report = Report {
        config: loaded.file.clone(),
        name: surface.config.name.clone(),
        model: loaded.model.name.to_string(),
        model_hash: loaded.model_hash(),
        config_hash: loaded.config_hash(),
        numbers,
        vertices: mesh.points.len(),
        triangles: mesh.triangles.len(),
        files,
    };
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn print_report(r: &Report) {
    let m = &r.numbers.measures;
    println!(
        "{} ({}), model {} {}, config {}",
        r.config, r.name, r.model, r.model_hash, r.config_hash
    );
    println!("  length L            {:.6}", m.length);
    println!(
        "  widths W1, W2       {:.6} (s = {:.4}), {:.6} (s = {:.4})",
        m.min_width, m.s_min_width, m.max_width, m.s_max_width
    );
    println!("  tilt phi            {:.6} rad", m.tilt);
    println!("  rib height H        {:.6}", m.rib_height);
    println!(
        "  W2/L, W2/W1, H/W1   {:.4}, {:.4}, {:.4}",
        m.relative_width, m.flaring, m.rib_prominence
    );
    println!(
        "  area A              {:.9} (+- {:.1e})",
        r.numbers.area, r.numbers.area_error
    );
    println!(
        "  stable at mu = {}  {:.9} ({:.2} % of A)",
        r.numbers.mu,
        r.numbers.stable_area,
        100.0 * r.numbers.stable_fraction
    );
    println!(
        "  mesh                {} vertices, {} triangles (both halves)",
        r.vertices, r.triangles
    );
    for f in &r.files {
        println!("  wrote               {f}");
    }
}
