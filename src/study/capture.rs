//! Capture (SI 2C): release a point mass at rest at every seed and count where it goes, with
//! the area A and the capture area A_in. A run can be one shard of a larger one
//! ([`crate::study::merge`] joins them).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use peristome_runtime::{
    area_in_standard_error, capture_area, read_seeds_csv, seed_surface_in, summarise_with, Counts,
    Outcome, Seed, Surface, SurfaceKernels, Trajectory, Valleys, DEFAULT_SEED_LIMIT,
};
use serde::{Deserialize, Serialize};

use super::control::{run_trajectories, Watch};
use super::convergence::Refinement;
use super::provenance::Provenance;
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::rim::{domain_overlay, painted_from_above, seed_cells, to_top, top_outline};
use crate::plot::{map, Cell, Fill, Labels, Map, OUTCOME_COLOURS};

/// Where the seeds come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Seeding {
    /// Spread over the surface with spacing `delta` (SI 2A), a ribbed one in its valleys.
    Spread { delta: f64, valleys: Valleys },
    /// A CSV of (s, theta), with the name it goes by in messages.
    Csv { text: String, file: String },
}

impl Seeding {
    /// Spread with spacing `delta`, in the true valleys.
    pub fn spread(delta: f64) -> Seeding {
        Seeding::Spread {
            delta,
            valleys: Valleys::True,
        }
    }
}

/// What a capture run does.
#[derive(Clone, Debug, PartialEq)]
pub struct CaptureOptions {
    pub seeding: Seeding,
    /// (K, N): only seeds K, K + N, K + 2N, ... (counting from 1).
    pub shard: Option<(usize, usize)>,
}

/// The summary of a capture run (nothing in it depends on timing or threads, so reruns and
/// merged shards reproduce it byte for byte).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub config: String,
    pub name: String,
    /// The surface model that ran.
    pub model: String,
    /// The source of that model, hashed.
    pub model_hash: String,
    /// The config text, hashed.
    pub config_hash: String,
    pub version: String,
    /// The git commit of the build ("unknown" outside a git checkout).
    pub commit: String,
    /// "K/N" for one shard of a run, absent for a whole run.
    pub shard: Option<String>,
    /// Seeds in this file, and in the whole run.
    pub seeds: usize,
    pub seeds_total: usize,
    pub delta: Option<f64>,
    /// The seeds file, hashed, when the seeds were read from one.
    pub seeds_hash: Option<String>,
    /// The valley rule of a ribbed model spread with `delta` ("true" or "reference").
    #[serde(default)]
    pub valleys: Option<String>,
    pub fell_in: usize,
    pub fell_out: usize,
    pub retained: usize,
    pub failed: usize,
    pub percent_in: f64,
    pub percent_out: f64,
    pub percent_retained: f64,
    pub percent_failed: f64,
    /// The binomial standard errors of the percentages, in percentage points, from the
    /// run's own seeds (no extra integration; `docs/uncertainty.md`).
    #[serde(default)]
    pub percent_in_error: f64,
    #[serde(default)]
    pub percent_out_error: f64,
    #[serde(default)]
    pub percent_retained_error: f64,
    #[serde(default)]
    pub percent_failed_error: f64,
    /// A of the smooth surface for a model with ribs (A_in is measured on it, SI 2C).
    pub area: f64,
    pub area_error: f64,
    /// The capture area: the fall-in fraction of evenly spread seeds times A. `None` (null)
    /// for seeds from a file, which are not spread evenly over the area, so that their
    /// fraction is one of seeds only.
    pub area_in: Option<f64>,
    /// The standard error of A_in: A times that of the fall-in fraction, A's own error in
    /// quadrature. `None` (null) where A_in is.
    #[serde(default)]
    pub area_in_error: Option<f64>,
    /// True when the model has ribs, so that `area` is the smooth surface's.
    #[serde(default)]
    pub ribbed: bool,
    pub rtol: f64,
    pub atol: f64,
    pub t_max: f64,
    pub max_reflections: u32,
    pub max_steps: u32,
    pub rhs_evaluations: u64,
    /// With `--discretisation`: the run at half the spacing and the changes to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discretisation: Option<Refinement>,
    /// With `--converge`: every run of the refinement, this one last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convergence: Option<Vec<Refinement>>,
}

impl Summary {
    /// What this run's numbers depend on besides its seeds (see [`Provenance`]).
    pub fn provenance(&self) -> Provenance {
        Provenance {
            model: self.model.clone(),
            model_hash: self.model_hash.clone(),
            config_hash: self.config_hash.clone(),
            seeds_hash: self.seeds_hash.clone(),
            version: self.version.clone(),
            commit: self.commit.clone(),
            delta: self.delta,
            rtol: self.rtol,
            atol: self.atol,
            t_max: self.t_max,
            max_reflections: self.max_reflections,
            max_steps: self.max_steps,
        }
    }

    /// Sets the counts, percentages and A_in from `counts` (as the runtime's statistics do).
    pub fn set_counts(&mut self, counts: &Counts) {
        self.fell_in = counts.fell_in;
        self.fell_out = counts.fell_out;
        self.retained = counts.retained;
        self.failed = counts.failed;
        self.percent_in = counts.percent(Outcome::In);
        self.percent_out = counts.percent(Outcome::Out);
        self.percent_retained = counts.percent(Outcome::Retained);
        self.percent_failed = counts.percent(Outcome::Failed);
        self.percent_in_error = counts.percent_error(Outcome::In);
        self.percent_out_error = counts.percent_error(Outcome::Out);
        self.percent_retained_error = counts.percent_error(Outcome::Retained);
        self.percent_failed_error = counts.percent_error(Outcome::Failed);
        let fraction = counts.percent(Outcome::In) / 100.0;
        self.area_in = self.delta.map(|_| fraction * self.area);
        self.area_in_error = self.delta.map(|_| {
            if counts.total() == 0 {
                0.0
            } else {
                area_in_standard_error(counts.fell_in, counts.total(), self.area, self.area_error)
            }
        });
    }
}

/// One seed's trajectory: a row of `capture.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeedRow {
    /// The seed's place among all the run's seeds (shards keep it).
    pub index: usize,
    pub s: f64,
    pub theta: f64,
    #[serde(with = "outcome_name")]
    pub outcome: Outcome,
    /// Why the trajectory stopped, in words (commas replaced, so the CSV needs no quotes).
    pub reason: String,
    pub time: f64,
    pub s_end: f64,
    pub theta_end: f64,
    pub x_end: f64,
    pub y_end: f64,
    pub z_end: f64,
    pub reflections: u32,
}

impl SeedRow {
    fn of(index: usize, t: &Trajectory) -> SeedRow {
        let [x, y, z] = t.end_point;
        SeedRow {
            index,
            s: t.seed.s,
            theta: t.seed.theta,
            outcome: t.outcome(),
            reason: t.ending.reason().replace(',', ";"),
            time: t.time,
            s_end: t.end[0],
            theta_end: t.end[1],
            x_end: x,
            y_end: y,
            z_end: z,
            reflections: t.reflections,
        }
    }

    /// The seed this row started from.
    pub fn seed(&self) -> Seed {
        Seed {
            s: self.s,
            theta: self.theta,
        }
    }
}

/// Outcomes by their names (`in`, `out`, `retained`, `failed`) in tables.
mod outcome_name {
    use peristome_runtime::Outcome;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(outcome: &Outcome, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(outcome.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Outcome, D::Error> {
        let name = String::deserialize(d)?;
        Outcome::ALL
            .into_iter()
            .find(|o| o.name() == name)
            .ok_or_else(|| {
                serde::de::Error::custom(format!(
                    "unknown outcome `{name}` (expected in, out, retained or failed)"
                ))
            })
    }
}

/// A finished capture run: its summary and one row per seed, in seed order.
#[derive(Clone, Debug)]
pub struct CaptureRun {
    pub summary: Summary,
    pub rows: Vec<SeedRow>,
    /// Wall time of the trajectories.
    pub seconds: f64,
    /// The surface the seeds ran on (for the maps, without preparing it again).
    pub surface: Surface,
}

/// Every seed of the run, the spacing they were spread with, and the valley rule of a ribbed
/// model.
fn all_seeds(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeding: &Seeding,
) -> anyhow::Result<(Vec<Seed>, Option<f64>, Option<String>)> {
    Ok(match seeding {
        Seeding::Csv { text, file } => (read_seeds_csv(surface, text, file)?, None, None),
        Seeding::Spread { delta, valleys } => (
            seed_surface_in(surface, kernels, *delta, DEFAULT_SEED_LIMIT, *valleys)?,
            Some(*delta),
            surface
                .config
                .ribs
                .is_some()
                .then(|| valleys.name().to_string()),
        ),
    })
}

/// The seeds of shard (K, N) with their indices in the whole run (all of them without a shard).
fn shard_of(all: &[Seed], shard: Option<(usize, usize)>) -> Vec<(usize, Seed)> {
    all.iter()
        .copied()
        .enumerate()
        .filter(|(i, _)| shard.is_none_or(|(k, n)| i % n == k - 1))
        .collect()
}

/// How many seeds a run with `options` would integrate, and how many the whole run has,
/// without integrating any (the config and seeds are checked on the way).
pub fn seed_counts(loaded: &Loaded, options: &CaptureOptions) -> anyhow::Result<(usize, usize)> {
    let (surface, _) = loaded.surface()?;
    let (all, _, _) = all_seeds(&surface, loaded.kernels(), &options.seeding)?;
    Ok((shard_of(&all, options.shard).len(), all.len()))
}

/// Runs a capture of `loaded` as `options` say.
pub fn capture(
    loaded: &Loaded,
    options: &CaptureOptions,
    watch: &dyn Watch,
) -> anyhow::Result<CaptureRun> {
    let kernels = loaded.kernels();
    let (surface, settings) = loaded.surface()?;
    let (all, delta, valleys) = all_seeds(&surface, kernels, &options.seeding)?;
    if let Seeding::Csv { file, .. } = &options.seeding {
        anyhow::ensure!(
            !all.is_empty(),
            "{file}: no seeds (a header and one s,theta row each)"
        );
    }
    // (index in the whole run, seed)
    let mine = shard_of(&all, options.shard);
    let seeds: Vec<Seed> = mine.iter().map(|m| m.1).collect();
    let start = Instant::now();
    // The area beside the trajectories: on two threads it costs no wall time.
    let (trajectories, area) = rayon::join(
        || run_trajectories(&surface, kernels, &seeds, &settings, watch),
        || capture_area(&surface, kernels),
    );
    let seconds = start.elapsed().as_secs_f64();
    let capture = summarise_with(trajectories?, area);
    let seeds_text = match &options.seeding {
        Seeding::Csv { text, .. } => Some(text.as_str()),
        Seeding::Spread { .. } => None,
    };
    let provenance = Provenance::of(loaded, delta, seeds_text);
    let mut summary = Summary {
        config: loaded.file.clone(),
        name: surface.config.name.clone(),
        model: provenance.model,
        model_hash: provenance.model_hash,
        config_hash: provenance.config_hash,
        version: provenance.version,
        commit: provenance.commit,
        shard: options.shard.map(|(k, n)| format!("{k}/{n}")),
        seeds: seeds.len(),
        seeds_total: all.len(),
        delta,
        seeds_hash: provenance.seeds_hash,
        valleys,
        fell_in: 0,
        fell_out: 0,
        retained: 0,
        failed: 0,
        percent_in: 0.0,
        percent_out: 0.0,
        percent_retained: 0.0,
        percent_failed: 0.0,
        percent_in_error: 0.0,
        percent_out_error: 0.0,
        percent_retained_error: 0.0,
        percent_failed_error: 0.0,
        area: capture.area.value,
        area_error: capture.area.error,
        area_in: None,
        area_in_error: None,
        ribbed: surface
            .config
            .ribs
            .as_ref()
            .is_some_and(|r| r.height != 0.0),
        rtol: settings.rtol,
        atol: settings.atol,
        t_max: settings.t_max,
        max_reflections: settings.max_reflections,
        max_steps: settings.max_steps,
        rhs_evaluations: capture.trajectories.iter().map(|t| t.rhs_evaluations).sum(),
        discretisation: None,
        convergence: None,
    };
    summary.set_counts(&capture.counts);
    let rows = mine
        .iter()
        .zip(&capture.trajectories)
        .map(|((index, _), t)| SeedRow::of(*index, t))
        .collect();
    Ok(CaptureRun {
        summary,
        rows,
        seconds,
        surface,
    })
}

/// Below this many seeds a capture's fractions mean little (the binomial standard error of a
/// fraction near one half is 5 percentage points at 100 seeds): the CLI warns and shows it.
pub const FEW_SEEDS: usize = 100;

/// The warning for a run of few seeds, with the standard errors of its percentages; `None`
/// from [`FEW_SEEDS`] seeds up.
pub fn few_seeds_warning(summary: &Summary) -> Option<String> {
    let n = summary.seeds;
    (n < FEW_SEEDS).then(|| {
        let here = 100.0 * peristome_runtime::fraction_standard_error(summary.fell_in, n);
        // At 0 % or 100 % the binomial error is 0, which would read as certainty: the worst
        // case, p = 1/2, is shown beside it.
        let worst = 50.0 / (n.max(1) as f64).sqrt();
        format!(
            "only {n} seed{} (fewer than {FEW_SEEDS}): the percentages mean little; the binomial \
             standard error of percent_in is {here:.1} percentage points here and up to \
             {worst:.1} at {n} seed{}; {}",
            if n == 1 { "" } else { "s" },
            if n == 1 { "" } else { "s" },
            if summary.delta.is_some() {
                "use a smaller --delta"
            } else {
                "give more seeds"
            }
        )
    })
}

/// The columns of capture.csv.
pub const CSV_HEADER: &str =
    "index,s,theta,outcome,reason,time,s_end,theta_end,x_end,y_end,z_end,reflections";

/// Writes capture.csv (rows in seed order) and capture.json into `dir`; returns their paths.
pub fn write_files(
    dir: &Path,
    summary: &Summary,
    rows: &[SeedRow],
) -> anyhow::Result<[PathBuf; 2]> {
    let mut table = csv::Writer::from_writer(Vec::with_capacity(100 * (rows.len() + 1)));
    if rows.is_empty() {
        table.write_record(CSV_HEADER.split(','))?;
    }
    for row in rows {
        table.serialize(row)?;
    }
    let csv = table.into_inner().context("the capture table")?;
    let paths = [dir.join("capture.csv"), dir.join("capture.json")];
    write_atomically(&paths[0], &csv)?;
    let json = serde_json::to_string_pretty(summary)? + "\n";
    write_atomically(&paths[1], json.as_bytes())?;
    Ok(paths)
}

/// Reads the capture.csv and capture.json that [`write_files`] wrote into `dir`.
pub fn read_files(dir: &Path) -> anyhow::Result<(Summary, Vec<SeedRow>)> {
    let json_path = dir.join("capture.json");
    let summary: Summary = serde_json::from_str(
        &std::fs::read_to_string(&json_path)
            .with_context(|| format!("cannot read {}", json_path.display()))?,
    )
    .with_context(|| format!("{} is not a capture summary", json_path.display()))?;
    let csv_path = dir.join("capture.csv");
    let shown = csv_path.display();
    let mut table =
        csv::Reader::from_path(&csv_path).with_context(|| format!("cannot read {shown}"))?;
    let header: Vec<String> = table
        .headers()
        .with_context(|| format!("{shown}: line 1"))?
        .iter()
        .map(str::to_string)
        .collect();
    anyhow::ensure!(
        header.join(",") == CSV_HEADER,
        "{shown}: line 1 is not the capture header `{CSV_HEADER}`"
    );
    let mut rows = Vec::new();
    for (i, row) in table.deserialize::<SeedRow>().enumerate() {
        rows.push(row.map_err(|e| anyhow::anyhow!("{shown}:{}: {e}", i + 2))?);
    }
    anyhow::ensure!(
        rows.len() == summary.seeds,
        "{shown}: {} rows but the summary counts {} seeds",
        rows.len(),
        summary.seeds
    );
    Ok((summary, rows))
}

/// Maps of where each seed goes: on (s, theta), and seen from above with both halves (equal
/// scales, the rim's edges drawn). Each seed colours its cell of the seed lattice; seeds that
/// form no lattice (read from a file) are drawn as dots. The legend counts seeds, as the
/// printed table does, not the cells of both halves.
pub fn draw_maps(
    dir: &Path,
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    rows: &[SeedRow],
    summary: &Summary,
) -> anyhow::Result<Vec<PathBuf>> {
    let category = |row: &SeedRow| {
        Outcome::ALL
            .iter()
            .position(|o| *o == row.outcome)
            .unwrap_or(3)
    };
    let mut counts = [0usize; 4];
    for row in rows {
        counts[category(row)] += 1;
    }
    let fill = Fill::Categories(
        Outcome::ALL
            .iter()
            .zip(OUTCOME_COLOURS)
            .zip(counts)
            .map(|((o, colour), n)| (o.name().to_string(), colour, n))
            .collect(),
    );
    let seeds: Vec<(f64, f64)> = rows.iter().map(|r| (r.s, r.theta)).collect();
    let groups: Vec<usize> = rows.iter().map(category).collect();
    // The seeds' cells (neighbours with one outcome share a polygon: any number of them on
    // (s, theta), three seen from above), or a small square around each seed when the seeds
    // form no lattice.
    let cells = |max_run: usize| {
        seed_cells(surface, &seeds, &groups, max_run).unwrap_or_else(|| {
            let (h_s, h_t) = (0.004 * (surface.sn() - surface.s1()), 0.01);
            seeds
                .iter()
                .enumerate()
                .map(|(k, &(s, t))| {
                    let square = vec![
                        (s - h_s, t - h_t),
                        (s + h_s, t - h_t),
                        (s + h_s, t + h_t),
                        (s - h_s, t + h_t),
                    ];
                    (square, k)
                })
                .collect()
        })
    };
    let on_surface: Vec<Cell> = cells(usize::MAX)
        .into_iter()
        .map(|(polygon, first)| Cell {
            polygon,
            value: groups[first] as f64,
        })
        .collect();
    let mut jets = vec![0.0; surface.len()];
    let mut top = Vec::new();
    for (polygon, first) in cells(3) {
        let value = groups[first] as f64;
        let (halves, z) = to_top(surface, kernels, &mut jets, &polygon);
        for half in halves {
            top.push((
                Cell {
                    polygon: half,
                    value,
                },
                z,
            ));
        }
    }
    let title = format!(
        "where seeds of {} go ({:.1} % in, {} seeds)",
        summary.name, summary.percent_in, summary.seeds
    );
    let [a, b] = map(
        &dir.join("capture-s-theta"),
        &Map {
            labels: Labels {
                title: &title,
                x: "s",
                y: "theta (rad)",
            },
            equal_aspect: false,
            focus: None,
            cells: on_surface,
            fill: fill.clone(),
            overlays: vec![domain_overlay(surface)],
        },
    )?;
    let [c, d] = map(
        &dir.join("capture-top"),
        &Map {
            labels: Labels {
                title: &title,
                x: "x",
                y: "y",
            },
            equal_aspect: true,
            focus: None,
            cells: painted_from_above(top),
            fill,
            overlays: top_outline(surface, kernels),
        },
    )?;
    Ok(vec![a, b, c, d])
}
