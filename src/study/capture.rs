//! Capture (SI 2C): release a point mass at rest at every seed and count where it goes, with
//! the area A and the capture area A_in. A run can be one shard of a larger one
//! ([`crate::study::merge`] joins them).

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use peristome_runtime::{
    read_seeds_csv, seed_surface_in, summarise, Counts, Outcome, Seed, Surface, SurfaceKernels,
    Trajectory, Valleys, DEFAULT_SEED_LIMIT,
};
use serde::{Deserialize, Serialize};

use super::control::{run_trajectories, Watch};
use super::provenance::Provenance;
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{category_map, Category, Labels, OUTCOME_COLOURS};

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
    /// A of the smooth surface for a model with ribs (A_in is measured on it, SI 2C).
    pub area: f64,
    pub area_error: f64,
    pub area_in: f64,
    /// True when the model has ribs, so that `area` is the smooth surface's.
    #[serde(default)]
    pub ribbed: bool,
    pub rtol: f64,
    pub atol: f64,
    pub t_max: f64,
    pub max_reflections: u32,
    pub max_steps: u32,
    pub rhs_evaluations: u64,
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
        let fraction = counts.percent(Outcome::In) / 100.0;
        self.area_in = fraction * self.area;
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
    // (index in the whole run, seed)
    let mine = shard_of(&all, options.shard);
    let seeds: Vec<Seed> = mine.iter().map(|m| m.1).collect();
    let start = Instant::now();
    let trajectories = run_trajectories(&surface, kernels, &seeds, &settings, watch)?;
    let seconds = start.elapsed().as_secs_f64();
    let capture = summarise(&surface, kernels, trajectories);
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
        area: capture.area.value,
        area_error: capture.area.error,
        area_in: 0.0,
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

/// The columns of capture.csv.
pub const CSV_HEADER: &str =
    "index,s,theta,outcome,reason,time,s_end,theta_end,x_end,y_end,z_end,reflections";

/// Writes capture.csv (rows in seed order) and capture.json into `dir`.
pub fn write_files(dir: &Path, summary: &Summary, rows: &[SeedRow]) -> anyhow::Result<()> {
    let mut table = csv::Writer::from_writer(Vec::with_capacity(100 * (rows.len() + 1)));
    if rows.is_empty() {
        table.write_record(CSV_HEADER.split(','))?;
    }
    for row in rows {
        table.serialize(row)?;
    }
    let csv = table.into_inner().context("the capture table")?;
    write_atomically(&dir.join("capture.csv"), &csv)?;
    let json = serde_json::to_string_pretty(summary)? + "\n";
    write_atomically(&dir.join("capture.json"), json.as_bytes())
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

/// Maps of where each seed goes: on (s, theta), and seen from above with both halves.
pub fn draw_maps(
    dir: &Path,
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    rows: &[SeedRow],
    summary: &Summary,
) -> anyhow::Result<()> {
    let mut jets = vec![0.0; surface.len()];
    let mut on_surface: [Vec<(f64, f64)>; 4] = Default::default();
    let mut top: [Vec<(f64, f64)>; 4] = Default::default();
    for row in rows {
        let k = Outcome::ALL
            .iter()
            .position(|o| *o == row.outcome)
            .unwrap_or(3);
        on_surface[k].push((row.s, row.theta));
        surface.fill(row.s, &mut jets);
        let [x, y, _] = kernels.position(&jets, row.s, row.theta).cartesian;
        top[k].push((x, y));
        top[k].push((-x, y));
    }
    let categories = |points: [Vec<(f64, f64)>; 4]| -> Vec<Category<'static>> {
        points
            .into_iter()
            .zip(Outcome::ALL)
            .zip(OUTCOME_COLOURS)
            .map(|((points, o), colour)| Category {
                name: o.name(),
                colour,
                points,
            })
            .collect()
    };
    let title = format!(
        "where seeds of {} go (percent in {:.1})",
        summary.name, summary.percent_in
    );
    category_map(
        &dir.join("capture-s-theta"),
        &Labels {
            title: &title,
            x: "s",
            y: "theta (rad)",
        },
        &categories(on_surface),
    )?;
    category_map(
        &dir.join("capture-top"),
        &Labels {
            title: &title,
            x: "x",
            y: "y",
        },
        &categories(top),
    )?;
    Ok(())
}
