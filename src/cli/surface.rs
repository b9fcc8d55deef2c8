//! `peristome surface`: the surface measures (SI 1C), the area A (SI eq. 17) and the stable
//! fraction at mu, and meshes of both halves as OBJ, PLY, legacy VTK and binary glTF with
//! normals and per-vertex fields.

use peristome::format::{fixed, shortest};
use std::path::PathBuf;

use peristome::mesh::{outcome_code, Mesh};
use peristome::plot::render::{render_surface, Colouring};
use peristome::study::surface::{surface_numbers, SurfaceNumbers};
use peristome_runtime::Seed;
use rayon::prelude::*;
use serde::Serialize;

use peristome::study::control::run_trajectories;

use super::input::{out_dir, print_written, stopped_by_user, write_atomically, Bar};
use super::options::{ConfigArg, Format, MapArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub map: MapArgs,
    /// Also run a trajectory from every vertex and add its outcome to the meshes (which --out
    /// writes; without it there would be nothing to show them).
    #[arg(long, requires = "out")]
    pub capture: bool,
    /// Write surface.obj, surface.ply, surface.vtk, surface.glb and the picture surface.png
    /// (four shaded views of both halves) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// What colours surface.png: the height z, F/N (the bar up to 2 mu), the stable set at mu,
    /// or the outcome from each vertex (needs --capture). Default: outcome with --capture,
    /// else height.
    #[arg(long, value_enum)]
    pub colour_by: Option<ColourBy>,
    #[command(flatten)]
    pub format: Format,
}

/// What colours the picture of the surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ColourBy {
    Height,
    Friction,
    Stable,
    Outcome,
}

impl ColourBy {
    fn colouring(self) -> Colouring {
        match self {
            ColourBy::Height => Colouring::Height,
            ColourBy::Friction => Colouring::FrictionRatio,
            ColourBy::Stable => Colouring::Stable,
            ColourBy::Outcome => Colouring::Outcome,
        }
    }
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
    /// Rows in s and columns in theta per half (more rows than asked where ribs need them).
    grid: [usize; 2],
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
    let picture_colour = args.colour_by.unwrap_or(if args.capture {
        ColourBy::Outcome
    } else {
        ColourBy::Height
    });
    anyhow::ensure!(
        picture_colour != ColourBy::Outcome || args.capture,
        "--colour-by outcome needs the outcomes: add --capture"
    );
    let kernels = loaded.kernels();
    let numbers = surface_numbers(&surface, kernels, mu);
    let mut mesh = Mesh::resolving_ribs(&surface, kernels, n_s, n_theta, mu)?;
    if args.capture {
        let seeds: Vec<Seed> = mesh.coordinates[..mesh.right_half]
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
        // Categorical fields: one colour per code (the bounds are unused).
        let colour_by = if args.capture { "outcome" } else { "stable" };
        for (name, bytes) in [
            ("surface.obj", mesh.to_obj(colour_by, 0.0, 1.0).into_bytes()),
            ("surface.ply", mesh.to_ply().into_bytes()),
            ("surface.vtk", mesh.to_vtk().into_bytes()),
            ("surface.glb", mesh.to_glb(colour_by, 0.0, 1.0)),
        ] {
            let path = dir.join(name);
            write_atomically(&path, &bytes)?;
            files.push(path.display().to_string());
        }
        let title = format!(
            "{}: both halves, coloured by {}",
            surface.config.name,
            match picture_colour {
                ColourBy::Height => "height z".to_string(),
                ColourBy::Friction => format!("F/N (stable below mu = {mu})"),
                ColourBy::Stable => format!("the stable set at mu = {mu}"),
                ColourBy::Outcome => "the outcome of a trajectory from each vertex".to_string(),
            }
        );
        let picture = render_surface(
            &dir.join("surface"),
            &mesh,
            picture_colour.colouring(),
            mu,
            &title,
        )?;
        files.push(picture.display().to_string());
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
        grid: [mesh.n_s, mesh.n_theta],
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
    println!("  length L            {}", fixed(m.length, 6));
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
        "  area A              {} (+- {:.1e})",
        fixed(r.numbers.area, 9),
        r.numbers.area_error
    );
    println!(
        "  stable at mu = {}  {} ({:.2} % of A)",
        shortest(r.numbers.mu),
        fixed(r.numbers.stable_area, 9),
        100.0 * r.numbers.stable_fraction
    );
    println!(
        "  mesh                {} vertices, {} triangles (both halves, welded), {} x {} per half",
        r.vertices, r.triangles, r.grid[0], r.grid[1]
    );
    print_written(&r.files, 19);
}
