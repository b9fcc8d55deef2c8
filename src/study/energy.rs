//! The energetics of flaring (SI eq. 18, section 2D): along a flaring study, dE = c_g
//! A_in^beta_g - c_c A^beta_c for (beta_g, beta_c) in {0.2, 1, 2.5}^2, c_c = 1 and c_g from 1
//! to 2.25, with the shape of each curve against W2/W1 (rises, falls, interior extremum).

use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::Serialize;

use super::control::Watch;
use super::provenance::Provenance;
use super::sweep::{sweep, values, Param, Row, Spec};
use crate::energy::{net_energy, Shape, BETAS, GAINS};
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{panel_grid, Panel, Series};

/// The shape of dE against W2/W1 for one panel and gain: `shape` is the trend (a least-squares
/// quadratic), `strict_shape` follows every step, seed jitter included.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    pub beta_g: f64,
    pub beta_c: f64,
    pub c_g: f64,
    pub shape: Shape,
    pub strict_shape: Shape,
}

/// dE against W2/W1 for one (beta_g, beta_c, c_g), with its verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub verdict: Verdict,
    /// (W2/W1, dE) at each step.
    pub points: Vec<(f64, f64)>,
}

/// A curve as `energy --json` and energy.json give it: the verdict, then the flaring W2/W1
/// of each step and dE there.
#[derive(Serialize)]
struct CurveRecord<'a> {
    #[serde(flatten)]
    verdict: &'a Verdict,
    flaring: Vec<f64>,
    #[serde(rename = "dE")]
    de: Vec<f64>,
}

impl Serialize for Curve {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        CurveRecord {
            verdict: &self.verdict,
            flaring: self.points.iter().map(|p| p.0).collect(),
            de: self.points.iter().map(|p| p.1).collect(),
        }
        .serialize(serializer)
    }
}

/// The flaring study the energetics read: beta from 0 to `to` in `steps` values.
pub fn flaring_study(
    loaded: &Loaded,
    to: f64,
    steps: usize,
    seeding: (f64, peristome_runtime::Valleys),
    watch: &dyn Watch,
) -> anyhow::Result<Vec<Row>> {
    super::sweep::check_steps("--steps", steps)?;
    anyhow::ensure!(
        to > 0.0 && to.is_finite(),
        "the largest flaring scale must be positive"
    );
    let spec = Spec {
        param: Param::Flaring,
        delta: seeding.0,
        valleys: seeding.1,
        mu: None,
        wavenumber: 0.0,
        sharpness: 1,
    };
    sweep(loaded, &spec, &values(0.0, to, steps), None, false, watch)
}

/// dE along `rows` for every (beta_g, beta_c, c_g): the curves and their verdicts, in the
/// order of [`BETAS`] x [`BETAS`] x [`GAINS`].
pub fn energetics(rows: &[Row]) -> anyhow::Result<Vec<Curve>> {
    anyhow::ensure!(rows.len() >= 2, "a flaring study needs at least two steps");
    if let Some(other) = rows.iter().find(|r| r.param != Param::Flaring) {
        anyhow::bail!(
            "the energetics of flaring need a flaring study, but these steps are a sweep of \
             the {}",
            other.param.describe()
        );
    }
    let mut out = Vec::new();
    for &beta_g in &BETAS {
        for &beta_c in &BETAS {
            for &c_g in &GAINS {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .map(|r| {
                        (
                            r.flaring,
                            net_energy(r.area_in, r.area, c_g, beta_g, 1.0, beta_c),
                        )
                    })
                    .collect();
                let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
                let verdict = Verdict {
                    beta_g,
                    beta_c,
                    c_g,
                    shape: Shape::trend(&xs, &ys),
                    strict_shape: Shape::of(&ys),
                };
                out.push(Curve { verdict, points });
            }
        }
    }
    Ok(out)
}

/// Where the flaring study of the energetics came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Source {
    /// The config, and the provenance of the study's numbers.
    pub config: String,
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The `sweep --out` folder the study was read from, absent when it ran here.
    pub sweep: Option<String>,
}

/// What energy.json holds: the source, the flaring values and the curves (each verdict with
/// its W2/W1 and dE at every step, as `energy --json` prints them).
#[derive(Serialize)]
struct EnergyFile<'a> {
    #[serde(flatten)]
    source: &'a Source,
    flaring_values: Vec<f64>,
    curves: &'a [Curve],
}

/// Writes energy.csv (long form), energy.json (the source and the curves) and the 3 x 3
/// figure into `dir`; returns the paths written.
pub fn write_files(
    dir: &Path,
    source: &Source,
    rows: &[Row],
    curves: &[Curve],
) -> anyhow::Result<Vec<PathBuf>> {
    let mut table = csv::Writer::from_writer(Vec::new());
    table.write_record([
        "beta_g",
        "beta_c",
        "c_g",
        "flaring_scale",
        "flaring",
        "area",
        "area_in",
        "dE",
    ])?;
    for Curve { verdict: v, points } in curves {
        for (r, (_, de)) in rows.iter().zip(points) {
            table.serialize((
                v.beta_g, v.beta_c, v.c_g, r.value, r.flaring, r.area, r.area_in, de,
            ))?;
        }
    }
    let csv = table.into_inner().context("the energy table")?;
    let mut written = vec![dir.join("energy.csv"), dir.join("energy.json")];
    write_atomically(&written[0], &csv)?;
    let file = EnergyFile {
        source,
        flaring_values: rows.iter().map(|r| r.value).collect(),
        curves,
    };
    write_atomically(
        &written[1],
        (serde_json::to_string_pretty(&file)? + "\n").as_bytes(),
    )?;
    let panels: Vec<Panel> = curves
        .chunks(GAINS.len())
        .map(|chunk| Panel {
            title: format!(
                "beta_g = {}, beta_c = {}",
                chunk[0].verdict.beta_g, chunk[0].verdict.beta_c
            ),
            series: chunk
                .iter()
                .map(|c| Series::new(format!("c_g = {}", c.verdict.c_g), c.points.clone()))
                .collect(),
            x: "W2/W1",
            y: "dE",
        })
        .collect();
    written.extend(panel_grid(
        &dir.join("energy"),
        "net energy dE = c_g A_in^beta_g - A^beta_c against flaring W2/W1 (c_c = 1)",
        (3, 3),
        &panels,
    )?);
    Ok(written)
}
