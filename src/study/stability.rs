//! The dry-friction map (SI 2B): a point is stable at rest where
//! F/N = sqrt(1 - (e_z.n)^2) / |e_z.n| < mu; the stable fraction is area-weighted (what
//! `peristome stability` reports, and the Python package's `Surface.stability`).

use peristome_runtime::{area_converged, stable_area, AREA_MAX_PANELS, AREA_PANELS};
use serde::Serialize;

use std::path::Path;

use crate::format::shortest;
use crate::loaded::Loaded;
use crate::mesh::Mesh;
use crate::plot::rim::{domain_overlay, mesh_cells, painted_from_above, top_outline};
use crate::plot::{self, Fill, Labels, Map};

/// The numbers of a stability map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StabilityReport {
    pub config: String,
    pub model: String,
    pub model_hash: String,
    pub config_hash: String,
    pub mu: f64,
    pub area: f64,
    pub stable_area: f64,
    pub stable_area_error: f64,
    pub stable_fraction: f64,
    pub grid_points: usize,
    pub grid_stable: usize,
}

/// One point of the map's grid (the right half of the mesh).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    pub s: f64,
    pub theta: f64,
    pub point: [f64; 3],
    pub friction_ratio: f64,
}

/// A stability map: its numbers, its grid, and the mesh of both halves it was read from.
#[derive(Clone, Debug)]
pub struct Stability {
    pub report: StabilityReport,
    pub grid: Vec<GridPoint>,
    pub mesh: Mesh,
}

/// Checks a friction coefficient and a grid of n_s x n_theta points.
pub fn check_mu_and_grid(mu: f64, n_s: usize, n_theta: usize) -> anyhow::Result<()> {
    anyhow::ensure!(
        mu >= 0.0 && mu.is_finite(),
        "--mu must be a non-negative number, got {mu}"
    );
    anyhow::ensure!(
        (2..=2000).contains(&n_s) && (2..=2000).contains(&n_theta),
        "--grid wants two numbers between 2 and 2000, got {n_s} {n_theta}"
    );
    Ok(())
}

/// The stability map of `loaded` at `mu` (default: the config's `friction`) on a grid of
/// n_s x n_theta points.
pub fn stability(
    loaded: &Loaded,
    mu: Option<f64>,
    n_s: usize,
    n_theta: usize,
) -> anyhow::Result<Stability> {
    let (surface, _) = loaded.surface()?;
    let mu = mu.unwrap_or(surface.config.dynamics.friction);
    check_mu_and_grid(mu, n_s, n_theta)?;
    let kernels = loaded.kernels();
    let a = area_converged(&surface, kernels, 1e-9, AREA_MAX_PANELS);
    let stable = stable_area(&surface, kernels, mu, AREA_PANELS);
    // The mesh's grid of the right half: (s, theta, x y z, F/N).
    let mesh = Mesh::new(&surface, kernels, n_s, n_theta, mu);
    let half = mesh.right_half;
    let friction = mesh.field("friction_ratio").expect("every mesh has F/N");
    let grid: Vec<GridPoint> = (0..half)
        .map(|k| GridPoint {
            s: mesh.coordinates[k].0,
            theta: mesh.coordinates[k].1,
            point: mesh.points[k],
            friction_ratio: friction[k],
        })
        .collect();
    let grid_stable = grid.iter().filter(|g| g.friction_ratio < mu).count();
    let report = StabilityReport {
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
    };
    Ok(Stability { report, grid, mesh })
}

/// The map's figures in `dir`: F/N on (s, theta) and seen from above (both halves, equal
/// scales, the rim's edges), filled by the mesh's triangles, the colour bar clipped at 2 mu
/// (at least 0.1) with an arrow where F/N goes beyond; returns the files written.
pub fn draw_maps(
    dir: &Path,
    loaded: &Loaded,
    map: &Stability,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    let (surface, _) = loaded.surface()?;
    let kernels = loaded.kernels();
    let (mesh, mu) = (&map.mesh, map.report.mu);
    let friction = mesh.field("friction_ratio").expect("every mesh has F/N");
    let fill = Fill::Field {
        name: "F/N".into(),
        bounds: (0.0, 2.0 * mu.max(0.05)),
        upper: (mu >= 0.05).then(|| format!("2 mu = {}", 2.0 * mu)),
    };
    let title = format!("F/N on the surface; stable below mu = {}", shortest(mu));
    // The computed half on (s, theta) (the mirror image has the same coordinates).
    let right = |t: &[usize; 3]| t.iter().map(|&k| mesh.points[k][0]).sum::<f64>() >= 0.0;
    let mut files = Vec::new();
    files.extend(plot::map(
        &dir.join("stability-s-theta"),
        &Map {
            labels: Labels {
                title: &title,
                x: "s",
                y: "theta (rad)",
            },
            equal_aspect: false,
            focus: None,
            cells: mesh_cells(mesh, friction, |k| mesh.coordinates[k], right),
            fill: fill.clone(),
            overlays: vec![domain_overlay(&surface)],
        },
    )?);
    files.extend(plot::map(
        &dir.join("stability-top"),
        &Map {
            labels: Labels {
                title: &title,
                x: "x",
                y: "y",
            },
            equal_aspect: true,
            focus: None,
            cells: painted_from_above(
                mesh_cells(
                    mesh,
                    friction,
                    |k| (mesh.points[k][0], mesh.points[k][1]),
                    |_| true,
                )
                .into_iter()
                .zip(
                    mesh.triangles
                        .iter()
                        .map(|t| t.iter().map(|&k| mesh.points[k][2]).sum::<f64>()),
                )
                .collect(),
            ),
            fill,
            overlays: top_outline(&surface, kernels),
        },
    )?);
    Ok(files)
}
