//! The Python module `peristome`: the library's surfaces, captures, trajectories and studies
//! for notebooks. Results are numpy arrays and plain dicts whose keys are those of the CLI's
//! `--json` outputs; errors are `peristome.Error` (a `ValueError`) with the CLI's messages;
//! long calls release the GIL and stop at Ctrl-C (`KeyboardInterrupt`).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, OnceLock};
use std::time::Duration;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2};
use peristome::loaded::Loaded;
use peristome::mesh::Mesh;
use peristome::models::{ModelInfo, MODELS};
use peristome::study::capture::{capture, CaptureOptions, CaptureRun, Seeding};
use peristome::study::control::{Stopped, Watch};
use peristome::study::{prey as prey_study, probe, stability, trajectory, MEASURE_SAMPLES};
use peristome_runtime::{
    area_converged, measures, seed_surface_in, Settings, Surface as RuntimeSurface, Valleys,
    AREA_MAX_PANELS, DEFAULT_SEED_LIMIT,
};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;

pyo3::create_exception!(
    peristome,
    Error,
    PyValueError,
    "An error of peristome (a bad config, seeds off the surface, ...), with the CLI's message."
);

/// An error of the library as a Python exception: a study stopped by Ctrl-C is a
/// `KeyboardInterrupt`, anything else a `peristome.Error` with the message the CLI prints
/// after `error: `.
fn error(e: anyhow::Error) -> PyErr {
    if e.is::<Stopped>() {
        PyKeyboardInterrupt::new_err("interrupted: nothing kept")
    } else {
        Error::new_err(format!("{e:#}"))
    }
}

/// A serializable result as a Python object, through JSON so that its keys, their order and
/// every number are those of the CLI's `--json` output (floats are printed shortest and read
/// back exactly).
fn to_python<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| Error::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

fn to_dict<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyDict>> {
    Ok(to_python(py, value)?.cast_into::<PyDict>()?)
}

/// Rows of N numbers as an (n, N) array.
fn rows<'py, const N: usize>(py: Python<'py>, rows: &[[f64; N]]) -> Bound<'py, PyAny> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), N), flat)
        .expect("n x N values")
        .into_pyarray(py)
        .into_any()
}

fn column<T: numpy::Element>(py: Python<'_>, values: Vec<T>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, values).into_any()
}

/// Strings as a numpy array of str.
fn strings<'py>(py: Python<'py>, values: Vec<String>) -> PyResult<Bound<'py, PyAny>> {
    py.import("numpy")?
        .call_method1("array", (PyList::new(py, values)?, "U"))
}

/// A long computation's watch: it stops the study once the Python thread saw a signal.
struct Flag(AtomicBool);

impl Watch for Flag {
    fn stop(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Runs `work` on another thread with the GIL released; meanwhile this (the calling) thread
/// checks for Python signals every 20 ms, so Ctrl-C stops the study (it starts no more
/// trajectories) and raises `KeyboardInterrupt` once the ones under way have finished.
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&dyn Watch) -> anyhow::Result<T> + Send,
) -> PyResult<T> {
    let flag = Flag(AtomicBool::new(false));
    let mut signal = None;
    let result = py.detach(|| {
        let (done, finished) = mpsc::channel::<()>();
        std::thread::scope(|scope| {
            let flag = &flag;
            let worker = scope.spawn(move || {
                let result = work(flag);
                let _ = done.send(());
                result
            });
            while let Err(mpsc::RecvTimeoutError::Timeout) =
                finished.recv_timeout(Duration::from_millis(20))
            {
                if signal.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        flag.0.store(true, Ordering::Relaxed);
                        signal = Some(e);
                    }
                }
            }
            worker.join()
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    match result {
        Ok(result) => result.map_err(error),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// The valley rule `name`, refused as the command line refuses `--valleys reference` where the
/// config has no `[ribs]` (no valley rule applies there: it would be ignored without a word).
fn valleys(name: &str, loaded: &Loaded) -> PyResult<Valleys> {
    let rule = match name {
        "true" => Valleys::True,
        "reference" => Valleys::Reference,
        _ => {
            return Err(Error::new_err(format!(
                "valleys must be \"true\" or \"reference\", got \"{name}\""
            )))
        }
    };
    if rule == Valleys::Reference && loaded.config.ribs.is_none() {
        return Err(Error::new_err(format!(
            "valleys=\"reference\" chooses where a ribbed surface is seeded, but {} has no [ribs]",
            loaded.file
        )));
    }
    Ok(rule)
}

fn grid_of(grid: (usize, usize)) -> PyResult<(usize, usize)> {
    let (n_s, n_theta) = grid;
    if !(2..=2000).contains(&n_s) || !(2..=2000).contains(&n_theta) {
        return Err(Error::new_err(format!(
            "--grid wants two numbers between 2 and 2000, got {n_s} {n_theta}"
        )));
    }
    Ok(grid)
}

/// A surface: a model config, loaded and checked, with the model it selects.
#[pyclass(module = "peristome", frozen)]
struct Surface {
    loaded: Loaded,
    /// The surface, not checked for folds (what `probe` looks at).
    unchecked: RuntimeSurface,
    /// The surface once checked for folds (what the studies need).
    checked: OnceLock<RuntimeSurface>,
}

impl Surface {
    fn new(py: Python<'_>, loaded: Loaded) -> PyResult<Surface> {
        let warnings = py.import("warnings")?;
        for warning in &loaded.warnings {
            warnings.call_method1("warn", (warning.as_str(),))?;
        }
        let unchecked = loaded.surface_unchecked().map_err(error)?;
        Ok(Surface {
            loaded,
            unchecked,
            checked: OnceLock::new(),
        })
    }

    /// The surface checked for folds, as the CLI's commands check it.
    fn checked(&self) -> PyResult<&RuntimeSurface> {
        if let Some(surface) = self.checked.get() {
            return Ok(surface);
        }
        let (surface, _) = self.loaded.surface().map_err(error)?;
        Ok(self.checked.get_or_init(|| surface))
    }

    fn settings(&self) -> Settings {
        Settings::from_dynamics(&self.loaded.config.dynamics)
    }
}

/// A TOML value from a Python number, bool, string or list of them.
fn toml_value(value: &Bound<'_, PyAny>, key: &str) -> PyResult<toml_edit::Value> {
    if let Ok(b) = value.extract::<bool>() {
        return Ok(b.into());
    }
    if let Ok(i) = value.extract::<i64>() {
        return Ok(i.into());
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(x.into());
    }
    if let Ok(s) = value.extract::<String>() {
        return Ok(s.into());
    }
    if let Ok(items) = value.try_iter() {
        let mut array = toml_edit::Array::new();
        for item in items {
            array.push(toml_value(&item?, key)?);
        }
        return Ok(array.into());
    }
    Err(Error::new_err(format!(
        "{key}: a number, a bool, a string or a list of numbers, not {}",
        value.get_type().name()?
    )))
}

/// Sets `table.key = value` in `doc`, creating `[table]` if the config has none.
fn set(
    doc: &mut toml_edit::DocumentMut,
    table: &str,
    key: &str,
    value: toml_edit::Value,
) -> PyResult<()> {
    let entry = doc
        .entry(table)
        .or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
    let Some(table_like) = entry.as_table_like_mut() else {
        return Err(Error::new_err(format!(
            "`{table}` in the config is not a table"
        )));
    };
    table_like.insert(key, toml_edit::Item::Value(value));
    Ok(())
}

/// Sets every `name = value` of a Python dict in `[table]`.
fn set_all(
    doc: &mut toml_edit::DocumentMut,
    table: &str,
    values: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    for (key, value) in values.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        let value = toml_value(&value, &format!("{table}.{key}"))?;
        set(doc, table, &key, value)?;
    }
    Ok(())
}

#[pymethods]
impl Surface {
    /// The config's name (its `name` key).
    #[getter]
    fn name(&self) -> &str {
        &self.loaded.config.name
    }

    /// The file (or preset) the config came from, as messages name it.
    #[getter]
    fn file(&self) -> &str {
        &self.loaded.file
    }

    /// The surface model the config selects.
    #[getter]
    fn model(&self) -> &str {
        self.loaded.model.name
    }

    /// The config's TOML text (after `with_changes`, the changed text).
    #[getter]
    fn config_text(&self) -> &str {
        &self.loaded.text
    }

    /// FNV-1a hashes of the model's source and of the config text, as the CLI's outputs
    /// carry them.
    #[getter]
    fn model_hash(&self) -> String {
        self.loaded.model_hash()
    }

    #[getter]
    fn config_hash(&self) -> String {
        self.loaded.config_hash()
    }

    /// The warnings of a usable but doubtful config (also issued as Python warnings).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.loaded.warnings.clone()
    }

    /// The ends s1 and sn of the surface.
    #[getter]
    fn s_range(&self) -> (f64, f64) {
        (self.unchecked.s1(), self.unchecked.sn())
    }

    /// The edges (theta1, theta2) of the cross-section at s.
    fn edges(&self, s: f64) -> (f64, f64) {
        self.unchecked.edges(s)
    }

    fn __repr__(&self) -> String {
        format!(
            "<peristome.Surface {} ({}), model {}>",
            self.loaded.file, self.loaded.config.name, self.loaded.model.name
        )
    }

    /// The measures of SI 1C (the `measures` of `peristome surface --json`): length,
    /// min_width, s_min_width, max_width, s_max_width, tilt, rib_height, relative_width,
    /// flaring, rib_prominence.
    fn measures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let surface = self.checked()?;
        let kernels = self.loaded.kernels();
        let m = py.detach(|| measures(surface, kernels, MEASURE_SAMPLES));
        to_dict(py, &m)
    }

    /// The area A (SI eq. 17), as `peristome surface --json` reports it.
    fn area(&self, py: Python<'_>) -> PyResult<f64> {
        let surface = self.checked()?;
        let kernels = self.loaded.kernels();
        Ok(py
            .detach(|| area_converged(surface, kernels, 1e-9, AREA_MAX_PANELS))
            .value)
    }

    /// The area A with its error estimate, as `peristome surface --json` gives them: a dict
    /// of `area` and `area_error` (the quadrature's estimate, from the difference of two
    /// panel counts).
    fn area_estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let surface = self.checked()?;
        let kernels = self.loaded.kernels();
        let estimate = py.detach(|| area_converged(surface, kernels, 1e-9, AREA_MAX_PANELS));
        let out = PyDict::new(py);
        out.set_item("area", estimate.value)?;
        out.set_item("area_error", estimate.error)?;
        Ok(out)
    }

    /// Every kernel at (s, theta) with velocity (sdot, thetadot): the keys of
    /// `peristome probe --json`.
    #[pyo3(signature = (s, theta, sdot=0.0, thetadot=0.0))]
    fn probe<'py>(
        &self,
        py: Python<'py>,
        s: f64,
        theta: f64,
        sdot: f64,
        thetadot: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let p =
            probe::probe(&self.loaded, &self.unchecked, s, theta, sdot, thetadot).map_err(error)?;
        to_dict(py, &p)
    }

    /// The seeds a capture with spacing `delta` starts from (SI 2A), as an (n, 2) array of
    /// (s, theta); a ribbed model is seeded in its valleys (`valleys`: "true" or
    /// "reference").
    #[pyo3(signature = (delta=0.05, valleys="true"))]
    fn seeds<'py>(
        &self,
        py: Python<'py>,
        delta: f64,
        valleys: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let rule = self::valleys(valleys, &self.loaded)?;
        let surface = self.checked()?;
        let kernels = self.loaded.kernels();
        let seeds = interruptible(py, |_| {
            Ok(seed_surface_in(
                surface,
                kernels,
                delta,
                DEFAULT_SEED_LIMIT,
                rule,
            )?)
        })?;
        let pairs: Vec<[f64; 2]> = seeds.iter().map(|s| [s.s, s.theta]).collect();
        Ok(rows(py, &pairs))
    }

    /// A capture run (SI 2C): a point mass released at rest at every seed (spread with
    /// spacing `delta`, or the (n, 2) array `seeds` of (s, theta)). Ctrl-C stops it.
    #[pyo3(signature = (delta=0.05, seeds=None, valleys="true"))]
    fn capture(
        &self,
        py: Python<'_>,
        delta: f64,
        seeds: Option<&Bound<'_, PyAny>>,
        valleys: &str,
    ) -> PyResult<Capture> {
        let seeding = match seeds {
            None => Seeding::Spread {
                delta,
                valleys: self::valleys(valleys, &self.loaded)?,
            },
            Some(seeds) => {
                let array = py
                    .import("numpy")?
                    .call_method1("asarray", (seeds, "float64"))?;
                let array: PyReadonlyArray2<f64> = array.extract().map_err(|_| {
                    Error::new_err("seeds must be an (n, 2) array of (s, theta)".to_string())
                })?;
                let view = array.as_array();
                if view.ncols() != 2 {
                    return Err(Error::new_err(format!(
                        "seeds must be an (n, 2) array of (s, theta), got {} columns",
                        view.ncols()
                    )));
                }
                // As a CSV, so that the seeds are checked (on the surface, finite) as a
                // seeds file is: row k is line k. `{:?}` prints every f64 exactly.
                let mut text = String::with_capacity(48 * view.nrows());
                for row in view.rows() {
                    text.push_str(&format!("{:?},{:?}\n", row[0], row[1]));
                }
                Seeding::Csv {
                    text,
                    file: "seeds".to_string(),
                }
            }
        };
        let options = CaptureOptions {
            seeding,
            shard: None,
        };
        let loaded = &self.loaded;
        let run = interruptible(py, |watch| capture(loaded, &options, watch))?;
        Capture::of(py, run)
    }

    /// One trajectory from (s, theta) with velocity (sdot, thetadot), sampled every `dt`
    /// (default 0.01) on the integrator's dense output: arrays t, s, theta, sdot, thetadot,
    /// x, y, z, energy (the columns of trajectory.csv) beside the keys of
    /// `peristome trajectory --json` (but `files`).
    #[pyo3(signature = (s, theta, sdot=0.0, thetadot=0.0, dt=None))]
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
        s: f64,
        theta: f64,
        sdot: f64,
        thetadot: f64,
        dt: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let loaded = &self.loaded;
        let recorded = interruptible(py, |_| {
            trajectory::record(loaded, [s, theta, sdot, thetadot], dt.unwrap_or(0.01))
        })?;
        let t = &recorded.trajectory;
        let out = PyDict::new(py);
        out.set_item("config", &loaded.file)?;
        out.set_item("model", loaded.model.name)?;
        out.set_item("outcome", t.outcome().name())?;
        out.set_item("reason", t.ending.reason())?;
        out.set_item("time", t.time)?;
        out.set_item("end", t.end.to_vec())?;
        out.set_item("end_point", t.end_point.to_vec())?;
        out.set_item("reflections", t.reflections)?;
        out.set_item("energy_start", t.energy_start)?;
        out.set_item("energy_end", t.energy_end)?;
        out.set_item("accepted_steps", t.accepted_steps)?;
        out.set_item("rejected_steps", t.rejected_steps)?;
        out.set_item("rhs_evaluations", t.rhs_evaluations)?;
        out.set_item("samples", recorded.samples.len())?;
        let samples = &recorded.samples;
        let of = |f: &dyn Fn(&trajectory::Sample) -> f64| samples.iter().map(f).collect();
        out.set_item("t", column::<f64>(py, of(&|p| p.t)))?;
        for (k, name) in ["s", "theta", "sdot", "thetadot"].into_iter().enumerate() {
            out.set_item(name, column::<f64>(py, of(&|p| p.state[k])))?;
        }
        for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
            out.set_item(name, column::<f64>(py, of(&|p| p.point[k])))?;
        }
        out.set_item("energy", column::<f64>(py, of(&|p| p.energy)))?;
        Ok(out)
    }

    /// The dry-friction map (SI 2B) at `mu` (default: the config's `friction`): the keys of
    /// `peristome stability --json` (but `files`) and the grid of stability.csv as arrays s,
    /// theta, x, y, z, friction_ratio, stable (bool).
    #[pyo3(signature = (mu=None, grid=(121, 41)))]
    fn stability<'py>(
        &self,
        py: Python<'py>,
        mu: Option<f64>,
        grid: (usize, usize),
    ) -> PyResult<Bound<'py, PyDict>> {
        let loaded = &self.loaded;
        let map = interruptible(py, |_| stability::stability(loaded, mu, grid.0, grid.1))?;
        let out = to_dict(py, &map.report)?;
        let g = &map.grid;
        let of = |f: &dyn Fn(&stability::GridPoint) -> f64| g.iter().map(f).collect();
        out.set_item("s", column::<f64>(py, of(&|p| p.s)))?;
        out.set_item("theta", column::<f64>(py, of(&|p| p.theta)))?;
        for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
            out.set_item(name, column::<f64>(py, of(&|p| p.point[k])))?;
        }
        out.set_item(
            "friction_ratio",
            column::<f64>(py, of(&|p| p.friction_ratio)),
        )?;
        let stable: Vec<bool> = g.iter().map(|p| p.friction_ratio < map.report.mu).collect();
        out.set_item("stable", column::<bool>(py, stable))?;
        Ok(out)
    }

    /// A triangle mesh of both halves (the right half first, then the mirror images of its
    /// vertices off the plane x = 0, which both halves share) on a grid of n_s x n_theta
    /// vertices per half (more rows in s on a ribbed surface, as `surface` makes them):
    /// (vertices (n, 3), faces (m, 3), fields), the fields a dict of per-vertex arrays
    /// (friction_ratio, stable at `mu`, default the config's `friction`, s, theta, and the
    /// unit normals nx, ny, nz) as in surface.ply.
    #[pyo3(signature = (grid=(121, 41), mu=None))]
    fn mesh<'py>(
        &self,
        py: Python<'py>,
        grid: (usize, usize),
        mu: Option<f64>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        let (n_s, n_theta) = grid_of(grid)?;
        let mu = mu.unwrap_or(self.loaded.config.dynamics.friction);
        if !(mu >= 0.0 && mu.is_finite()) {
            return Err(Error::new_err(format!(
                "--mu must be a non-negative number, got {mu}"
            )));
        }
        let surface = self.checked()?;
        let kernels = self.loaded.kernels();
        let mesh = py
            .detach(|| Mesh::resolving_ribs(surface, kernels, n_s, n_theta, mu))
            .map_err(|e| Error::new_err(format!("{e:#}")))?;
        let faces: Vec<i64> = mesh.triangles.iter().flatten().map(|&k| k as i64).collect();
        let faces = Array2::from_shape_vec((mesh.triangles.len(), 3), faces)
            .expect("three vertices a face")
            .into_pyarray(py)
            .into_any();
        let fields = PyDict::new(py);
        for (name, values) in &mesh.fields {
            fields.set_item(name, column::<f64>(py, values.clone()))?;
        }
        let (s, theta): (Vec<f64>, Vec<f64>) = mesh.coordinates.iter().copied().unzip();
        fields.set_item("s", column::<f64>(py, s))?;
        fields.set_item("theta", column::<f64>(py, theta))?;
        for (k, name) in ["nx", "ny", "nz"].into_iter().enumerate() {
            let normal: Vec<f64> = mesh.normals.iter().map(|n| n[k]).collect();
            fields.set_item(name, column::<f64>(py, normal))?;
        }
        Ok((rows(py, &mesh.points), faces, fields))
    }

    /// This surface with some of its config changed, for sweeps in a loop: `tilt`
    /// (orientation.tilt), `flaring` (flaring.scale), `ribs` (a dict of height, wavenumber,
    /// sharpness), `constants` (a dict of name to value), `parameters` (a dict of function
    /// name to its list of knot values). The config text is edited and checked again as a
    /// file would be; messages name the config as "FILE (changed)".
    #[pyo3(signature = (tilt=None, flaring=None, ribs=None, constants=None, parameters=None))]
    fn with_changes(
        &self,
        py: Python<'_>,
        tilt: Option<f64>,
        flaring: Option<f64>,
        ribs: Option<&Bound<'_, PyDict>>,
        constants: Option<&Bound<'_, PyDict>>,
        parameters: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Surface> {
        let mut doc: toml_edit::DocumentMut = self
            .loaded
            .text
            .parse()
            .map_err(|e| Error::new_err(format!("{}: {e}", self.loaded.file)))?;
        if let Some(tilt) = tilt {
            set(&mut doc, "orientation", "tilt", tilt.into())?;
        }
        if let Some(scale) = flaring {
            set(&mut doc, "flaring", "scale", scale.into())?;
        }
        set_all(&mut doc, "ribs", ribs)?;
        set_all(&mut doc, "constants", constants)?;
        set_all(&mut doc, "parameters", parameters)?;
        let file = match self.loaded.file.strip_suffix(" (changed)") {
            Some(_) => self.loaded.file.clone(),
            None => format!("{} (changed)", self.loaded.file),
        };
        let loaded = Loaded::from_text(&doc.to_string(), &file).map_err(error)?;
        Surface::new(py, loaded)
    }

    /// The integration settings of the config's `[dynamics]`: rtol, atol, t_max,
    /// max_reflections, max_steps.
    fn settings_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.settings();
        let out = PyDict::new(py);
        out.set_item("rtol", s.rtol)?;
        out.set_item("atol", s.atol)?;
        out.set_item("t_max", s.t_max)?;
        out.set_item("max_reflections", s.max_reflections)?;
        out.set_item("max_steps", s.max_steps)?;
        Ok(out)
    }
}

/// A finished capture run: `summary` (the keys of `peristome capture --json`) and one entry
/// per seed, in seed order, in the arrays `index`, `s`, `theta`, `outcome` ("in", "out",
/// "retained", "failed"), `reason`, `time`, `end` (n, 2: s and theta at the end), `end_point`
/// (n, 3: x, y, z) and `reflections` (the columns of capture.csv).
#[pyclass(module = "peristome", frozen, get_all)]
struct Capture {
    summary: Py<PyDict>,
    index: Py<PyAny>,
    s: Py<PyAny>,
    theta: Py<PyAny>,
    outcome: Py<PyAny>,
    reason: Py<PyAny>,
    time: Py<PyAny>,
    end: Py<PyAny>,
    end_point: Py<PyAny>,
    reflections: Py<PyAny>,
    /// Wall time of the trajectories, seconds.
    seconds: f64,
}

impl Capture {
    fn of(py: Python<'_>, run: CaptureRun) -> PyResult<Capture> {
        let r = &run.rows;
        let of = |f: &dyn Fn(&peristome::study::capture::SeedRow) -> f64| -> Vec<f64> {
            r.iter().map(f).collect()
        };
        let end: Vec<[f64; 2]> = r.iter().map(|x| [x.s_end, x.theta_end]).collect();
        let point: Vec<[f64; 3]> = r.iter().map(|x| [x.x_end, x.y_end, x.z_end]).collect();
        Ok(Capture {
            summary: to_dict(py, &run.summary)?.unbind(),
            index: column::<i64>(py, r.iter().map(|x| x.index as i64).collect()).unbind(),
            s: column(py, of(&|x| x.s)).unbind(),
            theta: column(py, of(&|x| x.theta)).unbind(),
            outcome: strings(py, r.iter().map(|x| x.outcome.name().to_string()).collect())?
                .unbind(),
            reason: strings(py, r.iter().map(|x| x.reason.clone()).collect())?.unbind(),
            time: column(py, of(&|x| x.time)).unbind(),
            end: rows(py, &end).unbind(),
            end_point: rows(py, &point).unbind(),
            reflections: column::<i64>(py, r.iter().map(|x| i64::from(x.reflections)).collect())
                .unbind(),
            seconds: run.seconds,
        })
    }
}

#[pymethods]
impl Capture {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.s.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let summary = self.summary.bind(py);
        let get = |key: &str| -> PyResult<String> {
            Ok(match summary.get_item(key)? {
                Some(v) => v.str()?.to_string(),
                None => "?".to_string(),
            })
        };
        Ok(format!(
            "<peristome.Capture {}: {} seeds, {} in, {} out, {} retained, {} failed>",
            get("config")?,
            get("seeds")?,
            get("fell_in")?,
            get("fell_out")?,
            get("retained")?,
            get("failed")?
        ))
    }
}

/// The model config at `path`, or the embedded preset of that name (example, flared, torus,
/// ...); without one, the embedded default (presets/example.toml).
#[pyfunction]
#[pyo3(signature = (path_or_preset_name=None))]
fn load(py: Python<'_>, path_or_preset_name: Option<std::path::PathBuf>) -> PyResult<Surface> {
    let loaded = Loaded::from_path(path_or_preset_name.as_deref()).map_err(error)?;
    Surface::new(py, loaded)
}

/// A model config from its TOML text (named `file` in messages).
#[pyfunction]
#[pyo3(signature = (toml_text, file="<string>"))]
fn loads(py: Python<'_>, toml_text: &str, file: &str) -> PyResult<Surface> {
    let loaded = Loaded::from_text(toml_text, file).map_err(error)?;
    Surface::new(py, loaded)
}

/// The surface models compiled into this build, with what a config gives each (the entries of
/// `peristome models --json`).
#[pyfunction]
fn models(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let entries: Vec<ModelInfo> = MODELS.iter().map(ModelInfo::of).collect();
    to_python(py, &entries)
}

/// The names of the embedded presets.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    peristome::presets::ALL.iter().map(|p| p.0).collect()
}

/// The finite-sized prey of SI section 3 (the keys of `peristome prey --json` but `files`):
/// half-angle `alpha` between the legs (radians), leg length `rho` in peristome radii
/// (default the optimal size rho*), friction coefficient `mu`.
#[pyfunction]
#[pyo3(signature = (alpha=std::f64::consts::FRAC_PI_4, rho=None, mu=0.1))]
fn prey(py: Python<'_>, alpha: f64, rho: Option<f64>, mu: f64) -> PyResult<Bound<'_, PyDict>> {
    let report = prey_study::prey_report(alpha, rho, mu).map_err(error)?;
    let out = to_dict(py, &report)?;
    out.del_item("files")?;
    Ok(out)
}

#[pymodule(name = "peristome")]
fn peristome_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Surface>()?;
    m.add_class::<Capture>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(loads, m)?)?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(prey, m)?)?;
    Ok(())
}
