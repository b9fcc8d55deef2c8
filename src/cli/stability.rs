//! `peristome stability`: the dry-friction map (SI 2B). A point is stable at rest where
//! F/N = sqrt(1 - (e_z.n)^2) / |e_z.n| < mu; the stable fraction is area-weighted.

use std::fmt::Write as _;
use std::path::PathBuf;

use peristome::mesh::Mesh;
use peristome::plot::{value_map, Labels};
use peristome_runtime::{area_converged, stable_area, AREA_MAX_PANELS, AREA_PANELS};
use serde::Serialize;

use super::input::{load, out_dir, write_atomically};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name (example, cylindrical, flared, ribbed, toothed,
    /// steep, raised); default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// Dry-friction coefficient; default: the config's `friction`.
    #[arg(long)]
    pub mu: Option<f64>,
    /// Grid points along s and around theta for the map.
    #[arg(long, num_args = 2, value_names = ["N_S", "N_THETA"], default_values_t = [121, 41])]
    pub grid: Vec<usize>,
    /// Write stability.csv and the maps (PNG and SVG) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Report {
    config: String,
    model: String,
    model_hash: String,
    config_hash: String,
    mu: f64,
    area: f64,
    stable_area: f64,
    stable_area_error: f64,
    stable_fraction: f64,
    grid_points: usize,
    grid_stable: usize,
    files: Vec<String>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = load(args.config.as_deref())?;
    let (surface, _) = loaded.surface()?;
    let mu = args.mu.unwrap_or(surface.config.dynamics.friction);
    anyhow::ensure!(
        mu >= 0.0 && mu.is_finite(),
        "--mu must be a non-negative number, got {mu}"
    );
    let (n_s, n_theta) = (args.grid[0], args.grid[1]);
    anyhow::ensure!(
        (2..=2000).contains(&n_s) && (2..=2000).contains(&n_theta),
        "--grid wants two numbers between 2 and 2000, got {n_s} {n_theta}"
    );
    let kernels = loaded.kernels();
    let a = area_converged(&surface, kernels, 1e-9, AREA_MAX_PANELS);
    let stable = stable_area(&surface, kernels, mu, AREA_PANELS);
    // The mesh's grid of the right half: (s, theta, x y z, F/N).
    let mesh = Mesh::new(&surface, kernels, n_s, n_theta, mu);
    let half = mesh.points.len() / 2;
    let friction = mesh.field("friction_ratio").expect("every mesh has F/N");
    let grid: Vec<(f64, f64, [f64; 3], f64)> = (0..half)
        .map(|k| {
            (
                mesh.coordinates[k].0,
                mesh.coordinates[k].1,
                mesh.points[k],
                friction[k],
            )
        })
        .collect();
    let grid_stable = grid.iter().filter(|g| g.3 < mu).count();
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let mut csv = String::from("s,theta,x,y,z,friction_ratio,stable\n");
        for (s, theta, [x, y, z], f) in &grid {
            writeln!(
                csv,
                "{s:?},{theta:?},{x:?},{y:?},{z:?},{f:?},{}",
                u8::from(*f < mu)
            )?;
        }
        let path = dir.join("stability.csv");
        write_atomically(&path, csv.as_bytes())?;
        files.push(path.display().to_string());
        let bounds = (0.0, 2.0 * mu.max(0.05));
        let title = format!("F/N on the surface; stable below mu = {mu}");
        let on_grid: Vec<(f64, f64, f64)> = grid.iter().map(|g| (g.0, g.1, g.3)).collect();
        let labels = Labels {
            title: &title,
            x: "s",
            y: "theta (rad)",
        };
        files.extend(
            value_map(
                &dir.join("stability-s-theta"),
                &labels,
                "F/N",
                &on_grid,
                bounds,
            )?
            .map(|p| p.display().to_string()),
        );
        // Seen from above, both halves.
        let top: Vec<(f64, f64, f64)> = mesh
            .points
            .iter()
            .zip(friction)
            .map(|([x, y, _], f)| (*x, *y, *f))
            .collect();
        let labels = Labels {
            title: &title,
            x: "x",
            y: "y",
        };
        files.extend(
            value_map(&dir.join("stability-top"), &labels, "F/N", &top, bounds)?
                .map(|p| p.display().to_string()),
        );
    }
    let report = Report {
        config: loaded.file.clone(),
        model: loaded.model.name.to_string(),
        model_hash: loaded.model_hash(),
        config_hash: loaded.config_hash(),
        mu,
        area: a.value,
        stable_area: stable.value,
        stable_area_error: stable.error,
        stable_fraction: stable.value / a.value,
        grid_points: grid.len(),
        grid_stable,
        files,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{}, model {} {}, config {}",
            report.config, report.model, report.model_hash, report.config_hash
        );
        println!("  area A                 {:.9}", report.area);
        println!(
            "  stable at mu = {:<7} {:.9} (+- {:.1e}), {:.2} % of A",
            report.mu,
            report.stable_area,
            report.stable_area_error,
            100.0 * report.stable_fraction
        );
        println!(
            "  grid                   {} of {} points stable",
            report.grid_stable, report.grid_points
        );
        for f in &report.files {
            println!("  wrote                  {f}");
        }
    }
    Ok(())
}
