//! Sweeps: the study loop behind the reference's figures. One parameter (the flaring scale
//! beta, the rib height eps, or the friction coefficient mu) takes a list of values; each step
//! gives the measures, A, A_in, the capture fractions and the stable fraction. With a
//! checkpoint file every finished step is kept on disk, so a killed sweep resumes to the same
//! result.

use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use anyhow::Context;
use peristome_runtime::{
    area, area_converged, area_in_standard_error, capture_area, measures, seed_surface_in,
    stable_area, summarise_with, Capture, Counts, Outcome, Ribs, Surface, Valleys, AREA_MAX_PANELS,
    AREA_PANELS, DEFAULT_SEED_LIMIT, FLARING,
};
use serde::{Deserialize, Serialize};

use super::control::{run_trajectories, Stopped, Watch};
use super::provenance::{first_difference, shown, Provenance};
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{line_plot, Labels, Series};

/// The parameter a sweep steps (named `flaring`, `ribs`, `mu` in files).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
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

/// One step of a sweep. The names are those of `surface --json` (`flaring` is W2/W1,
/// `relative_width` W2/L) and of `capture --json`; docs/outputs.md lists them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The parameter stepped, so that a flaring study is known from another sweep.
    pub param: Param,
    pub value: f64,
    #[serde(alias = "flaring_w2_w1")]
    pub flaring: f64,
    #[serde(alias = "relative_width_w2_l")]
    pub relative_width: f64,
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
    /// The binomial standard errors of the percentages (percentage points) and of A_in, from
    /// the step's own seeds. Steps written before they existed get them from their counts.
    #[serde(default = "missing")]
    pub percent_in_error: f64,
    #[serde(default = "missing")]
    pub percent_out_error: f64,
    #[serde(default = "missing")]
    pub percent_retained_error: f64,
    #[serde(default = "missing")]
    pub percent_failed_error: f64,
    #[serde(default = "missing")]
    pub area_in_error: f64,
}

/// The value of an error a file did not hold (see [`Row::with_errors`]).
fn missing() -> f64 {
    f64::NAN
}

impl Row {
    /// The counts behind the percentages (exact: a percentage is 100 count / seeds).
    fn counts(&self) -> Counts {
        let count = |percent: f64| (percent * self.seeds as f64 / 100.0).round() as usize;
        Counts {
            fell_in: count(self.percent_in),
            fell_out: count(self.percent_out),
            retained: count(self.percent_retained),
            failed: count(self.percent_failed),
        }
    }

    /// The row with its errors computed from its counts where a file lacked them.
    fn with_errors(mut self) -> Row {
        if self.percent_in_error.is_nan() || self.area_in_error.is_nan() {
            let counts = self.counts();
            self.set_errors(&counts, 0.0);
        }
        self
    }

    /// Sets the errors from the counts of the step and the quadrature error of `area`.
    fn set_errors(&mut self, counts: &Counts, area_error: f64) {
        self.percent_in_error = counts.percent_error(Outcome::In);
        self.percent_out_error = counts.percent_error(Outcome::Out);
        self.percent_retained_error = counts.percent_error(Outcome::Retained);
        self.percent_failed_error = counts.percent_error(Outcome::Failed);
        self.area_in_error = if counts.total() == 0 {
            0.0
        } else {
            area_in_standard_error(counts.fell_in, counts.total(), self.area, area_error)
        };
    }
}

/// The one rule for step counts of every study (sweep, energy, ribs, reproduce): N values from
/// the first to the last, both ends included, so at least 2.
pub const STEPS: RangeInclusive<usize> = 2..=1000;

/// Refuses a step count outside [`STEPS`], naming the flag.
pub fn check_steps(flag: &str, steps: usize) -> anyhow::Result<()> {
    anyhow::ensure!(
        STEPS.contains(&steps),
        "{flag} must be between {} and {} (the values run from the first to the last, both \
         included), got {steps}",
        STEPS.start(),
        STEPS.end()
    );
    Ok(())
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
    let m = measures(&surface, kernels, super::MEASURE_SAMPLES);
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
            let (runs, area) = rayon::join(
                || run_trajectories(&surface, kernels, &seeds, &settings, &StopOnly(watch)),
                || capture_area(&surface, kernels),
            );
            summarise_with(runs?, area)
        }
    };
    // The stable share of the surface itself (ribbed if it has ribs), at equal panels.
    let stable = stable_area(&surface, kernels, mu, AREA_PANELS);
    let whole = area(&surface, kernels, AREA_PANELS);
    let surface_area = area_converged(&surface, kernels, 1e-7, AREA_MAX_PANELS);
    let counts = capture.counts;
    let mut row = Row {
        param: spec.param,
        value,
        flaring: m.flaring,
        relative_width: m.relative_width,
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
        percent_in_error: 0.0,
        percent_out_error: 0.0,
        percent_retained_error: 0.0,
        percent_failed_error: 0.0,
        area_in_error: 0.0,
    };
    row.set_errors(&counts, capture.area.error);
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
    /// The parameter stepped (`flaring`, `ribs` or `mu`, as the rows name it) and its values.
    pub param: Param,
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
            param: spec.param,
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
            ("param", self.param.describe().to_string()),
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
        self.param == Param::Flaring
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
const CSV_HEADER: [&str; 19] = [
    "param",
    "value",
    "flaring",
    "relative_width",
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
    "percent_in_error",
    "percent_out_error",
    "percent_retained_error",
    "percent_failed_error",
    "area_in_error",
];

/// The file of a finished sweep: its identity and steps.
pub const SWEEP_JSON: &str = "sweep.json";

/// Writes sweep.csv, sweep.json and the plot of the sweep over `param` into `dir`, and
/// removes the checkpoint there, which they replace (sweep.json identifies the run, so a
/// `--resume` finds it finished); returns the paths written.
pub fn write_files(dir: &Path, param: Param, file: &SweepFile) -> anyhow::Result<Vec<PathBuf>> {
    let rows = &file.rows;
    let mut table = csv::Writer::from_writer(Vec::new());
    table.write_record(CSV_HEADER)?;
    for r in rows {
        table.serialize((
            (
                r.param,
                r.value,
                r.flaring,
                r.relative_width,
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
            ),
            (
                r.percent_in_error,
                r.percent_out_error,
                r.percent_retained_error,
                r.percent_failed_error,
                r.area_in_error,
            ),
        ))?;
    }
    let csv = table.into_inner().context("the sweep table")?;
    let mut written = vec![dir.join("sweep.csv"), dir.join(SWEEP_JSON)];
    write_atomically(&written[0], &csv)?;
    write_atomically(
        &written[1],
        (serde_json::to_string_pretty(file)? + "\n").as_bytes(),
    )?;
    let name = param.describe();
    let title = format!("capture and stability against the {name}");
    let labels = Labels {
        title: &title,
        x: name,
        y: "percent of seeds / of area",
    };
    written.extend(line_plot(
        &dir.join("sweep"),
        &labels,
        &capture_series(rows),
    )?);
    // Everything is in sweep.csv and sweep.json now.
    let _ = std::fs::remove_file(dir.join(CHECKPOINT));
    Ok(written)
}

/// The series of a sweep's plot: fall-in and fall-out with error bars of one binomial
/// standard error from each step's own seeds, and the stable fraction of the area.
pub fn capture_series(rows: &[Row]) -> Vec<Series> {
    let series = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.value, f(r))).collect::<Vec<_>>();
    let errors = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<_>>();
    vec![
        Series::new("fall in (% of seeds)", series(|r| r.percent_in))
            .with_errors(errors(|r| r.percent_in_error)),
        Series::new("fall out (% of seeds)", series(|r| r.percent_out))
            .with_errors(errors(|r| r.percent_out_error)),
        Series::new(
            "stable at rest (% of area)",
            series(|r| 100.0 * r.stable_fraction),
        ),
    ]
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
        file.identity.param.describe()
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
            Ok(row) => rows.push(row.with_errors()),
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

#[cfg(test)]
mod tests {
    use super::Row;

    #[test]
    fn a_row_written_before_the_errors_existed_gets_them_from_its_counts() {
        // 37 of 50 in, 13 out: the errors by hand, sqrt(p (1 - p) / n).
        let old = r#"{"param":"flaring","value":0.5,"flaring_w2_w1":1.6,"relative_width_w2_l":0.1,"area":2.0,
            "area_in":1.48,"surface_area":2.0,"seeds":50,"percent_in":74.0,"percent_out":26.0,
            "percent_retained":0.0,"percent_failed":0.0,"mu":0.5,"stable_fraction":0.1}"#;
        let row: Row = serde_json::from_str::<Row>(old).unwrap().with_errors();
        let se = (0.74_f64 * 0.26 / 50.0).sqrt();
        assert!((row.percent_in_error - 100.0 * se).abs() < 1e-12);
        assert!((row.percent_out_error - 100.0 * se).abs() < 1e-12);
        assert_eq!(row.percent_retained_error, 0.0);
        assert!((row.area_in_error - 2.0 * se).abs() < 1e-12);
        // A row that has them keeps them.
        let mut kept = row.clone();
        kept.area_in_error = 0.125;
        let again: Row = serde_json::from_str::<Row>(&serde_json::to_string(&kept).unwrap())
            .unwrap()
            .with_errors();
        assert_eq!(again.area_in_error, 0.125);
    }
}
