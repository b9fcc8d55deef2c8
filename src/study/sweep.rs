//! Sweeps: the study loop behind the reference's figures. One parameter (the flaring scale
//! beta, the rib height eps, or the friction coefficient mu) takes a list of values; each step
//! gives the measures, A, A_in, the capture fractions and the stable fraction. With a
//! checkpoint file every finished step is kept on disk, so a killed sweep resumes to the same
//! result.

use std::path::Path;

use anyhow::Context;
use peristome_runtime::{
    area, area_converged, measures, seed_surface_in, stable_area, summarise, Capture, Outcome,
    Ribs, Surface, Valleys, AREA_MAX_PANELS, AREA_PANELS, DEFAULT_SEED_LIMIT, FLARING,
};
use serde::{Deserialize, Serialize};

use super::control::{run_trajectories, Stopped, Watch};
use super::provenance::{first_difference, shown, Provenance};
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{line_plot, Labels};

/// The parameter a sweep steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Param {
    /// The flaring scale beta (f -> beta f).
    Flaring,
    /// The rib height eps (seeds in the valleys).
    Ribs,
    /// The dry-friction coefficient mu (stability only; the dynamics are frictionless).
    Mu,
}

impl Param {
    /// The parameter in words, for tables and plots.
    pub fn describe(self) -> &'static str {
        match self {
            Param::Flaring => "flaring scale beta",
            Param::Ribs => "rib height eps",
            Param::Mu => "friction coefficient mu",
        }
    }
}

/// What every step of a sweep shares.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    pub param: Param,
    /// Seed spacing, and the valley rule on ribbed surfaces.
    pub delta: f64,
    pub valleys: Valleys,
    /// Friction coefficient of the stable fraction; `None`: the config's.
    pub mu: Option<f64>,
    /// The ribs' wavenumber and sharpness when the config has no `[ribs]` (rib sweeps).
    pub wavenumber: f64,
    pub sharpness: u32,
}

/// One step of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub value: f64,
    pub flaring_w2_w1: f64,
    pub relative_width_w2_l: f64,
    /// A of the smooth surface (the area A_in is measured on), and A_in.
    pub area: f64,
    pub area_in: f64,
    /// The area of the surface itself, ribs included.
    pub surface_area: f64,
    pub seeds: usize,
    pub percent_in: f64,
    pub percent_out: f64,
    pub percent_retained: f64,
    pub percent_failed: f64,
    pub mu: f64,
    pub stable_fraction: f64,
}

/// `steps` values from `from` to `to`, both included (`from` alone for one step).
pub fn values(from: f64, to: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|i| {
            if steps == 1 {
                from
            } else {
                from + (to - from) * i as f64 / (steps - 1) as f64
            }
        })
        .collect()
}

/// What a step keeps for the next: the surface it prepared (whose splines and arc-length
/// table the next step reuses when they have not changed) and, for a mu sweep, the capture
/// (friction does not enter the dynamics).
#[derive(Default)]
pub struct Carry {
    surface: Option<Surface>,
    capture: Option<Capture>,
}

/// One step of a sweep: the config with `value` set, its measures, capture and stability.
pub fn step(
    loaded: &Loaded,
    spec: &Spec,
    value: f64,
    carry: &mut Carry,
    watch: &dyn Watch,
) -> anyhow::Result<Row> {
    let kernels = loaded.kernels();
    let mut config = loaded.config.clone();
    let mut mu = spec.mu.unwrap_or(config.dynamics.friction);
    match spec.param {
        Param::Flaring => {
            anyhow::ensure!(
                kernels.interface().declares_function(FLARING),
                "the model `{}` has no flaring function `f` to scale",
                loaded.model.name
            );
            config.flaring.scale = value;
        }
        Param::Ribs => {
            anyhow::ensure!(
                kernels.interface().has_ribs(),
                "the model `{}` has no ribs to sweep",
                loaded.model.name
            );
            anyhow::ensure!(
                value >= 0.0,
                "rib heights must be non-negative, got {value}"
            );
            let (wavenumber, sharpness) = config
                .ribs
                .as_ref()
                .map_or((spec.wavenumber, spec.sharpness), |r| {
                    (r.wavenumber, r.sharpness)
                });
            config.ribs = Some(Ribs {
                height: value,
                wavenumber,
                sharpness,
            });
        }
        Param::Mu => {
            anyhow::ensure!(value >= 0.0, "mu must be non-negative, got {value}");
            mu = value;
        }
    }
    let (surface, settings) = loaded
        .surface_like(config, carry.surface.as_ref())
        .map_err(|e| anyhow::anyhow!("{} at {value}: {e:#}", loaded.file))?;
    let m = measures(&surface, kernels, 129);
    let capture = match (carry.capture.take(), spec.param) {
        (Some(c), Param::Mu) => c,
        _ => {
            let seeds = seed_surface_in(
                &surface,
                kernels,
                spec.delta,
                DEFAULT_SEED_LIMIT,
                spec.valleys,
            )?;
            // The caller's stop request ends a step too, not only the loop between steps.
            let runs = run_trajectories(&surface, kernels, &seeds, &settings, &StopOnly(watch))?;
            summarise(&surface, kernels, runs)
        }
    };
    // The stable share of the surface itself (ribbed if it has ribs), at equal panels.
    let stable = stable_area(&surface, kernels, mu, AREA_PANELS);
    let whole = area(&surface, kernels, AREA_PANELS);
    let surface_area = area_converged(&surface, kernels, 1e-7, AREA_MAX_PANELS);
    let counts = capture.counts;
    let row = Row {
        value,
        flaring_w2_w1: m.flaring,
        relative_width_w2_l: m.relative_width,
        area: capture.area.value,
        area_in: capture.area_in.value,
        surface_area: surface_area.value,
        seeds: counts.total(),
        percent_in: counts.percent(Outcome::In),
        percent_out: counts.percent(Outcome::Out),
        percent_retained: counts.percent(Outcome::Retained),
        percent_failed: counts.percent(Outcome::Failed),
        mu,
        stable_fraction: stable.value / whole.value,
    };
    if spec.param == Param::Mu {
        carry.capture = Some(capture);
    }
    carry.surface = Some(surface);
    Ok(row)
}

/// Passes on only the stop requests of a watch (a sweep counts steps, not trajectories).
struct StopOnly<'a>(&'a dyn Watch);

impl Watch for StopOnly<'_> {
    fn stop(&self) -> bool {
        self.0.stop()
    }
}

/// A sweep stopped by its caller after `done` of `total` steps; a checkpoint keeps them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("stopped after {done} of {total} steps")]
pub struct StoppedAfter {
    pub done: usize,
    pub total: usize,
}

/// The file in a sweep's folder where finished steps are appended (and synced).
pub const CHECKPOINT: &str = "sweep.checkpoint.jsonl";

/// What identifies a sweep: its provenance and its own parameters. A checkpoint resumes only
/// the run it came from, and sweep.json records it beside the steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The parameter stepped (`Flaring`, `Ribs` or `Mu`) and its values.
    pub param: String,
    pub values: Vec<f64>,
    pub valleys: String,
    pub mu: Option<f64>,
    pub wavenumber: f64,
    pub sharpness: u32,
}

impl Identity {
    /// The identity of a sweep of `loaded` over `values` as `spec` says, by this build.
    pub fn of(loaded: &Loaded, spec: &Spec, values: &[f64]) -> Identity {
        Identity {
            provenance: Provenance::of(loaded, Some(spec.delta), None),
            param: format!("{:?}", spec.param),
            values: values.to_vec(),
            valleys: spec.valleys.name().to_string(),
            mu: spec.mu,
            wavenumber: spec.wavenumber,
            sharpness: spec.sharpness,
        }
    }

    /// Every field by its key (see [`Provenance::fields`]).
    pub fn fields(&self) -> Vec<(&'static str, String)> {
        let mut fields = self.provenance.fields();
        fields.extend([
            ("param", self.param.clone()),
            ("values", format!("{:?}", self.values)),
            ("valleys", self.valleys.clone()),
            ("mu", shown(&self.mu)),
            ("wavenumber", format!("{:?}", self.wavenumber)),
            ("sharpness", self.sharpness.to_string()),
        ]);
        fields
    }

    /// Whether this is a sweep of the flaring scale.
    pub fn is_flaring(&self) -> bool {
        self.param == format!("{:?}", Param::Flaring)
    }
}

/// What sweep.json holds: the config's name, the sweep's identity and its steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepFile {
    pub config: String,
    #[serde(flatten)]
    pub identity: Identity,
    pub rows: Vec<Row>,
}

/// How a `--resume` into a folder begins.
#[derive(Clone, Debug, PartialEq)]
pub enum Resume {
    /// A checkpoint is there: continue it.
    Checkpoint,
    /// Nothing of this sweep is there: start it.
    Fresh,
    /// The folder holds this sweep finished (its sweep.json): nothing to do.
    Finished(Vec<Row>),
}

/// How `--resume` of the sweep `identity` into `dir` begins; an error when the folder holds a
/// finished sweep of other arguments.
pub fn resume_in(dir: &Path, identity: &Identity) -> anyhow::Result<Resume> {
    if dir.join(CHECKPOINT).exists() {
        return Ok(Resume::Checkpoint);
    }
    if !dir.join(SWEEP_JSON).exists() {
        return Ok(Resume::Fresh);
    }
    let file = read_sweep(dir)?;
    if let Some(d) = first_difference(&identity.fields(), &file.identity.fields()) {
        anyhow::bail!(
            "{} holds a finished sweep of other arguments: `{}` is {} there but {} here; \
             nothing to resume (run without --resume to replace it, or choose another --out)",
            dir.join(SWEEP_JSON).display(),
            d.field,
            d.other,
            d.this
        );
    }
    Ok(Resume::Finished(file.rows))
}

/// Runs every step of `values`, in order. With `checkpoint` (a file path) each finished step is
/// appended to it; with `resume` the steps it holds are taken as done.
pub fn sweep(
    loaded: &Loaded,
    spec: &Spec,
    values: &[f64],
    checkpoint: Option<&Path>,
    resume: bool,
    watch: &dyn Watch,
) -> anyhow::Result<Vec<Row>> {
    if let Some(mu) = spec.mu {
        anyhow::ensure!(
            mu.is_finite() && mu >= 0.0,
            "the friction coefficient mu must be a non-negative number, got {mu}"
        );
    }
    let identity = Identity::of(loaded, spec, values);
    let mut checkpoint = match checkpoint {
        Some(path) => Some(Checkpoint::open(path, &identity, resume)?),
        None => None,
    };
    let mut rows: Vec<Row> = checkpoint
        .as_ref()
        .map_or_else(Vec::new, |c| c.rows.clone());
    watch.more(values.len() as u64);
    for _ in 0..rows.len() {
        watch.tick();
    }
    let mut carry = Carry::default();
    for &value in &values[rows.len()..] {
        // A step cut short by a stop request fails; the steps before it are kept.
        match step(loaded, spec, value, &mut carry, watch) {
            Ok(row) => {
                if let Some(c) = checkpoint.as_mut() {
                    c.append(&row)?;
                }
                rows.push(row);
                watch.tick();
            }
            Err(e) if !e.is::<Stopped>() => return Err(e),
            Err(_) => {}
        }
        if watch.stop() {
            return Err(StoppedAfter {
                done: rows.len(),
                total: values.len(),
            }
            .into());
        }
    }
    Ok(rows)
}

/// The header of sweep.csv.
const CSV_HEADER: [&str; 13] = [
    "value",
    "w2_w1",
    "w2_l",
    "area",
    "area_in",
    "surface_area",
    "seeds",
    "percent_in",
    "percent_out",
    "percent_retained",
    "percent_failed",
    "mu",
    "stable_fraction",
];

/// The file of a finished sweep: its identity and steps.
pub const SWEEP_JSON: &str = "sweep.json";

/// Writes sweep.csv, sweep.json and the plot of the sweep over `param` into `dir`, and
/// removes the checkpoint there, which they replace (sweep.json identifies the run, so a
/// `--resume` finds it finished).
pub fn write_files(dir: &Path, param: Param, file: &SweepFile) -> anyhow::Result<()> {
    let rows = &file.rows;
    let mut table = csv::Writer::from_writer(Vec::new());
    table.write_record(CSV_HEADER)?;
    for r in rows {
        table.serialize((
            r.value,
            r.flaring_w2_w1,
            r.relative_width_w2_l,
            r.area,
            r.area_in,
            r.surface_area,
            r.seeds,
            r.percent_in,
            r.percent_out,
            r.percent_retained,
            r.percent_failed,
            r.mu,
            r.stable_fraction,
        ))?;
    }
    let csv = table.into_inner().context("the sweep table")?;
    write_atomically(&dir.join("sweep.csv"), &csv)?;
    write_atomically(
        &dir.join(SWEEP_JSON),
        (serde_json::to_string_pretty(file)? + "\n").as_bytes(),
    )?;
    let name = param.describe();
    let series = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.value, f(r))).collect::<Vec<_>>();
    let title = format!("capture and stability against the {name}");
    let labels = Labels {
        title: &title,
        x: name,
        y: "percent of seeds / of area",
    };
    line_plot(
        &dir.join("sweep"),
        &labels,
        &[
            ("fall in (% of seeds)", series(|r| r.percent_in)),
            ("fall out (% of seeds)", series(|r| r.percent_out)),
            (
                "stable at rest (% of area)",
                series(|r| 100.0 * r.stable_fraction),
            ),
        ],
    )?;
    // Everything is in sweep.csv and sweep.json now.
    let _ = std::fs::remove_file(dir.join(CHECKPOINT));
    Ok(())
}

/// The sweep written to `dir` by [`write_files`].
pub fn read_sweep(dir: &Path) -> anyhow::Result<SweepFile> {
    let path = dir.join(SWEEP_JSON);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    if serde_json::from_str::<Vec<serde_json::Value>>(&text).is_ok() {
        anyhow::bail!(
            "{} is a bare list of steps, as builds before provenance wrote it: it does not say \
             what was swept, or how; run the sweep again with this build",
            path.display()
        );
    }
    serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not the output of a sweep (written by `peristome sweep --out`)",
            path.display()
        )
    })
}

/// The steps of the flaring sweep in `dir` (a `sweep --param flaring --out` folder) with its
/// identity; an error naming the folder and what it holds otherwise.
pub fn read_flaring_sweep(dir: &Path) -> anyhow::Result<SweepFile> {
    let shown = dir.display();
    anyhow::ensure!(
        dir.is_dir(),
        "{shown} is not a folder (expected the --out folder of `peristome sweep --param flaring`)"
    );
    if !dir.join(SWEEP_JSON).exists() {
        let mut held: Vec<String> = std::fs::read_dir(dir)
            .with_context(|| format!("cannot read the folder {shown}"))?
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect();
        held.sort();
        let what = if held.iter().any(|f| f == CHECKPOINT) {
            "an unfinished sweep (its checkpoint): finish it with the same `peristome sweep` \
             command and --resume"
                .to_string()
        } else if held.iter().any(|f| f == "capture.json") {
            "a capture run, not a sweep".to_string()
        } else if held.is_empty() {
            "nothing".to_string()
        } else {
            format!("no sweep.json, only {}", held.join(", "))
        };
        anyhow::bail!(
            "{shown} is not a flaring sweep: it holds {what} (expected the --out folder of \
             `peristome sweep --param flaring`)"
        );
    }
    let file = read_sweep(dir)?;
    anyhow::ensure!(
        file.identity.is_flaring(),
        "{shown} is not a flaring sweep: it holds a sweep of the {} (expected one of the \
         flaring scale, `peristome sweep --param flaring`)",
        match file.identity.param.as_str() {
            "Ribs" => Param::Ribs.describe(),
            "Mu" => Param::Mu.describe(),
            other => other,
        }
    );
    Ok(file)
}

/// The finished steps of the checkpoint text `text` (named `shown` in messages) of the sweep
/// `identity`: an error when it is another sweep's or not a checkpoint; a last line cut short
/// by a kill is the step that did not finish, and is dropped.
pub fn read_checkpoint(text: &str, shown: &str, identity: &Identity) -> anyhow::Result<Vec<Row>> {
    let mut lines = text.lines();
    let first: Identity = serde_json::from_str(lines.next().unwrap_or(""))
        .map_err(|e| anyhow::anyhow!("{shown}:1: not a sweep checkpoint: {e}"))?;
    if let Some(d) = first_difference(&identity.fields(), &first.fields()) {
        anyhow::bail!(
            "{shown} is the checkpoint of another sweep: `{}` is {} there but {} here; it \
             cannot be resumed with these arguments",
            d.field,
            d.other,
            d.this
        );
    }
    let mut rows = Vec::new();
    let complete = text.ends_with('\n');
    let lines: Vec<&str> = lines.collect();
    for (i, line) in lines.iter().enumerate() {
        match serde_json::from_str::<Row>(line) {
            Ok(row) => rows.push(row),
            Err(_) if i + 1 == lines.len() && !complete => break,
            Err(e) => anyhow::bail!("{shown}:{}: not a sweep step: {e}", i + 2),
        }
    }
    anyhow::ensure!(
        rows.len() <= identity.values.len(),
        "{shown}: {} steps, more than the {} values of the sweep",
        rows.len(),
        identity.values.len()
    );
    for (i, (row, value)) in rows.iter().zip(&identity.values).enumerate() {
        anyhow::ensure!(
            row.value.to_bits() == value.to_bits(),
            "{shown}:{}: step {} is at {}, but the sweep's value there is {value}: steps out \
             of order",
            i + 2,
            i + 1,
            row.value
        );
    }
    Ok(rows)
}

/// Finished steps, appended one JSON line each and synced, after a first line that identifies
/// the run.
struct Checkpoint {
    file: std::fs::File,
    rows: Vec<Row>,
}

impl Checkpoint {
    fn open(path: &Path, identity: &Identity, resume: bool) -> anyhow::Result<Checkpoint> {
        use std::io::Write;
        let shown = path.display();
        if !resume {
            anyhow::ensure!(
                !path.exists(),
                "{shown} holds the finished steps of an earlier run: continue it with --resume, \
                 or remove the file to start again"
            );
            let mut file = std::fs::File::create(path)?;
            writeln!(file, "{}", serde_json::to_string(identity)?)?;
            file.sync_all()?;
            return Ok(Checkpoint {
                file,
                rows: Vec::new(),
            });
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("--resume: cannot read {shown}: {e}"))?;
        let rows = read_checkpoint(&text, &shown.to_string(), identity)?;
        // Rewrite without a cut-off last line, then append from there.
        let mut kept = serde_json::to_string(identity)? + "\n";
        for row in &rows {
            kept.push_str(&(serde_json::to_string(row)? + "\n"));
        }
        std::fs::write(path, kept)?;
        let file = std::fs::OpenOptions::new().append(true).open(path)?;
        file.sync_all()?;
        Ok(Checkpoint { file, rows })
    }

    fn append(&mut self, row: &Row) -> anyhow::Result<()> {
        use std::io::Write;
        writeln!(self.file, "{}", serde_json::to_string(row)?)?;
        self.file.sync_all()?;
        Ok(())
    }
}
