//! The finite-sized prey (SI section 3) for one prey and friction, with the direct equilibrium
//! solve beside the closed forms, and the data and figures of the reference's Fig. S7 layout:
//! theta_c against mu, the efficiency f(alpha, rho) with the optimal path, and the gain
//! G(alpha).

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::Serialize;

use crate::output::write_atomically;
use crate::plot::{line_plot, map, Cell, Fill, Labels, Map, Overlay, Series};
use crate::prey::{gain, rho_star, theta_c_direct, Prey};
use plotters::style::RGBColor;

/// Everything known of one prey at one friction coefficient.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PreyReport {
    pub alpha: f64,
    pub rho: f64,
    pub mu: f64,
    pub efficiency_f: f64,
    pub theta_c: f64,
    pub theta_c_direct: f64,
    pub regime: &'static str,
    pub theta_c_small_mu: f64,
    pub theta_c_as_printed_eq23: f64,
    pub mu_c: f64,
    /// The wedging threshold (printed `mu_w`).
    pub mu_w: f64,
    pub rho_star: f64,
    pub gain: f64,
    /// The figures written with the report, if any.
    pub files: Vec<String>,
}

/// The prey of half-angle `alpha` and leg length `rho` (default: the optimal size rho*) at
/// friction `mu`.
pub fn prey_report(alpha: f64, rho: Option<f64>, mu: f64) -> anyhow::Result<PreyReport> {
    anyhow::ensure!(
        mu.is_finite() && mu >= 0.0,
        "the friction coefficient must be a non-negative number, got {mu}"
    );
    let rho = rho.unwrap_or_else(|| rho_star(alpha));
    let prey = Prey::new(alpha, rho)?;
    let regime = if mu >= prey.mu_wedge() {
        "wedged (holds at every inclination)"
    } else if mu > prey.mu_c() {
        "tumbles at theta = alpha"
    } else {
        "slips"
    };
    Ok(PreyReport {
        alpha,
        rho,
        mu,
        efficiency_f: prey.efficiency(),
        theta_c: prey.theta_c(mu),
        theta_c_direct: theta_c_direct(&prey, mu),
        regime,
        theta_c_small_mu: prey.theta_c_small_mu(mu),
        theta_c_as_printed_eq23: prey.theta_c_as_printed(mu),
        mu_c: prey.mu_c(),
        mu_w: prey.mu_wedge(),
        rho_star: rho_star(alpha),
        gain: gain(alpha),
        files: Vec::new(),
    })
}

/// A number for a title: four significant digits.
fn short(x: f64) -> String {
    crate::format::number(x, 4)
}

/// A table of numbers as CSV text, with the header `columns`.
fn table<const N: usize>(columns: [&str; N], rows: &[[f64; N]]) -> anyhow::Result<Vec<u8>> {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(columns)?;
    for row in rows {
        out.serialize(row.as_slice())?;
    }
    out.into_inner().context("a prey table")
}

/// The three panels of the reference's Fig. S7 in `dir` for the prey of half-angle `alpha`
/// and leg length `rho` (the reference's figure: pi/4 and rho*), each with its data as CSV and
/// a title naming that prey; returns the paths written (each panel's CSV, PNG and SVG).
pub fn write_figures(dir: &Path, alpha: f64, rho: f64) -> anyhow::Result<Vec<String>> {
    let mut files = Vec::new();
    let mut keep = |paths: &[PathBuf]| files.extend(paths.iter().map(|p| p.display().to_string()));
    // (a) theta_c against mu for this prey.
    let prey = Prey::new(alpha, rho)?;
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
    let rows: Vec<[f64; 3]> = curve
        .iter()
        .zip(&point_mass)
        .map(|((mu, t), (_, p))| [*mu, *t, *p])
        .collect();
    write_atomically(
        &dir.join("prey-theta-c.csv"),
        &table(["mu", "theta_c", "theta_c_point_mass"], &rows)?,
    )?;
    keep(&[dir.join("prey-theta-c.csv")]);
    let title = format!(
        "theta_c against mu (alpha = {}, rho = {}); mu_c = {:.3}",
        short(alpha),
        short(rho),
        prey.mu_c()
    );
    keep(&line_plot(
        &dir.join("prey-theta-c"),
        &Labels {
            title: &title,
            x: "friction coefficient mu",
            y: "critical inclination theta_c (rad)",
        },
        &[
            Series::new("prey", curve),
            Series::new("point mass: tan(theta_c) = mu", point_mass),
        ],
    )?);
    // (b) f(alpha, rho) over the domain rho tan(alpha) <= 1, with the path rho*(alpha).
    let mut grid = Vec::new();
    for i in 1..80 {
        let alpha = FRAC_PI_2 * i as f64 / 80.0;
        for j in 1..=60 {
            let rho = (1.0 / alpha.tan()).min(2.0) * j as f64 / 60.0;
            let f = Prey::new(alpha, rho)?.efficiency();
            grid.push((alpha, rho, f));
        }
    }
    let rows: Vec<[f64; 3]> = grid.iter().map(|&(a, r, f)| [a, r, f]).collect();
    write_atomically(
        &dir.join("prey-efficiency.csv"),
        &table(["alpha", "rho", "f"], &rows)?,
    )?;
    keep(&[dir.join("prey-efficiency.csv")]);
    let path: Vec<(f64, f64)> = (1..80)
        .map(|i| FRAC_PI_2 * i as f64 / 80.0)
        .map(|alpha| (alpha, rho_star(alpha)))
        .filter(|(_, r)| *r <= 2.0)
        .collect();
    let top = grid.iter().map(|g| g.2).fold(0.0, f64::max);
    let title = format!(
        "efficiency f(alpha, rho); larger f, less stable prey; f({}, {}) = {:.4}",
        short(alpha),
        short(rho),
        prey.efficiency()
    );
    // The grid's quads (79 leg angles by 60 sizes), each with the mean of its corners.
    let (columns, per_column) = (79, 60);
    let mut cells = Vec::new();
    for i in 0..columns - 1 {
        for j in 0..per_column - 1 {
            let corners = [
                i * per_column + j,
                (i + 1) * per_column + j,
                (i + 1) * per_column + j + 1,
                i * per_column + j + 1,
            ];
            cells.push(Cell {
                polygon: corners.iter().map(|&k| (grid[k].0, grid[k].1)).collect(),
                value: corners.iter().map(|&k| grid[k].2).sum::<f64>() / 4.0,
            });
        }
    }
    keep(&map(
        &dir.join("prey-efficiency"),
        &Map {
            labels: Labels {
                title: &title,
                x: "alpha (rad)",
                y: "rho (peristome radii)",
            },
            equal_aspect: false,
            focus: None,
            cells,
            fill: Fill::Field {
                name: "f".into(),
                bounds: (0.0, top),
                upper: None,
            },
            overlays: vec![Overlay::Path {
                name: "optimal size rho*(alpha)".into(),
                points: path,
                colour: RGBColor(213, 94, 0),
            }],
        },
    )?);
    // (c) G(alpha).
    let g: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let alpha = FRAC_PI_2 * i as f64 / 200.0;
            (alpha, gain(alpha))
        })
        .collect();
    let rows: Vec<[f64; 2]> = g.iter().map(|&(a, v)| [a, v]).collect();
    write_atomically(
        &dir.join("prey-gain.csv"),
        &table(["alpha", "gain"], &rows)?,
    )?;
    keep(&[dir.join("prey-gain.csv")]);
    let title = format!(
        "relative gain G = (1 - sin alpha)/(1 + sin alpha), mu << 1; G({}) = {:.4}",
        short(alpha),
        gain(alpha)
    );
    keep(&line_plot(
        &dir.join("prey-gain"),
        &Labels {
            title: &title,
            x: "alpha (rad)",
            y: "G",
        },
        &[Series::new("G(alpha)", g)],
    )?);
    Ok(files)
}
