//! Fitting a surface to measured ratios: the free parameters of a config (scalars such as the
//! tilt, the values of a function of s at its knots, or one common factor of a function)
//! adjusted until the surface's measures (SI 1C: W2/L, W2/W1, H/W1, phi, L, W1, W2) reach
//! given targets, staying as close to the start as the targets allow.
//!
//! Three stages, every candidate surface validated like a config file (values in range,
//! r0 > 0 and theta1 < theta2 between the knots, no folds) and rejected when invalid:
//!
//! 1. **Reach**: damped Gauss-Newton (Levenberg-Marquardt) on the relative residuals with
//!    minimum-norm steps, from the start. Forward-difference Jacobians.
//! 2. **Nelder-Mead** (`argmin`) on the sum of squared residuals, only when stage 1 stalls
//!    (the widths W1 and W2 are a minimum and a maximum over s, whose derivatives jump where
//!    the extremum moves to another s); stage 1 then polishes its result.
//! 3. **Tie-break**: among the surfaces that meet the targets, the one closest to the start.
//!    Each step goes to the closest point of the linearised target set, is pulled back onto
//!    the targets (chord steps) and is taken only if it meets the targets within the tolerance
//!    and is closer to the start: the residuals never grow past the tolerance to buy distance.
//!
//! Distance is measured in scaled units: a knot value's change divided by the largest |value|
//! of its table at the start, a scalar's by |start| (1 for a start of 0), a common factor's as
//! it is (it starts at 1). The optimum is local: the closest point reachable from the start.

use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;

use anyhow::{bail, Context};
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use nalgebra::{DMatrix, DVector};
use peristome_runtime::{measures, CurveKind, Measures, ModelConfig, Surface, EDGES};
use serde::Serialize;

use crate::loaded::Loaded;

/// Samples of W(s) before the golden-section refinement: as `surface` measures, so a fitted
/// config measures there to what the fit reports. (On ribbed surfaces W(s) oscillates with
/// every rib, and a coarser grid can miss the narrowest valley: W1 then differs.)
pub const MEASURE_SAMPLES: usize = 257;

/// Default tolerance: the largest relative residual of a target that counts as met.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Below this magnitude a target's residual is taken absolute rather than relative.
const RESIDUAL_FLOOR: f64 = 1e-3;

/// Forward-difference step, in scaled units.
const STEP: f64 = 1e-7;

/// A surface measure a target can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    RelativeWidth,
    Flaring,
    RibProminence,
    Tilt,
    Length,
    MinWidth,
    MaxWidth,
}

impl Measure {
    pub const ALL: [Measure; 7] = [
        Measure::RelativeWidth,
        Measure::Flaring,
        Measure::RibProminence,
        Measure::Tilt,
        Measure::Length,
        Measure::MinWidth,
        Measure::MaxWidth,
    ];

    /// The key in `surface --json`'s `measures`.
    pub fn key(self) -> &'static str {
        match self {
            Measure::RelativeWidth => "relative_width",
            Measure::Flaring => "flaring",
            Measure::RibProminence => "rib_prominence",
            Measure::Tilt => "tilt",
            Measure::Length => "length",
            Measure::MinWidth => "min_width",
            Measure::MaxWidth => "max_width",
        }
    }

    /// The short form: W2/L, W2/W1, H/W1, phi, L, W1, W2.
    pub fn label(self) -> &'static str {
        match self {
            Measure::RelativeWidth => "W2/L",
            Measure::Flaring => "W2/W1",
            Measure::RibProminence => "H/W1",
            Measure::Tilt => "phi",
            Measure::Length => "L",
            Measure::MinWidth => "W1",
            Measure::MaxWidth => "W2",
        }
    }

    /// The measure a name (short form or key) stands for.
    pub fn parse(name: &str) -> Option<Measure> {
        Measure::ALL
            .into_iter()
            .find(|m| m.key() == name || m.label() == name)
    }

    /// Its value among `measures`.
    pub fn of(self, m: &Measures) -> f64 {
        match self {
            Measure::RelativeWidth => m.relative_width,
            Measure::Flaring => m.flaring,
            Measure::RibProminence => m.rib_prominence,
            Measure::Tilt => m.tilt,
            Measure::Length => m.length,
            Measure::MinWidth => m.min_width,
            Measure::MaxWidth => m.max_width,
        }
    }

    fn changes_with_widths(self) -> bool {
        matches!(
            self,
            Measure::RelativeWidth | Measure::Flaring | Measure::MinWidth | Measure::MaxWidth
        )
    }
}

/// A measure and the value it should reach.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Target {
    pub measure: Measure,
    pub value: f64,
}

/// Parses `W2/L=0.21,W2/W1=3.1,H/W1=0.05,phi=0.6` and checks each target is possible at all
/// (W2/W1 >= 1, positive lengths and widths, phi in [0, pi/2], H/W1 >= 0, no measure twice,
/// W1, W2 and W2/W1 or W2, L and W2/L consistent when all are given).
pub fn parse_targets(spec: &str) -> anyhow::Result<Vec<Target>> {
    let names = || {
        Measure::ALL
            .iter()
            .map(|m| format!("{} ({})", m.label(), m.key()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut targets: Vec<Target> = Vec::new();
    for item in spec.split(',').map(str::trim).filter(|i| !i.is_empty()) {
        let (name, value) = item
            .split_once('=')
            .with_context(|| format!("target `{item}`: expected NAME=VALUE, such as W2/L=0.21"))?;
        let (name, value) = (name.trim(), value.trim());
        if name == "fraction_in" {
            bail!(
                "target `{item}`: capture targets (fraction_in) are not implemented yet; the \
                 measures are {}",
                names()
            );
        }
        let measure = Measure::parse(name).with_context(|| {
            format!(
                "target `{item}`: no measure `{name}`; the measures are {}",
                names()
            )
        })?;
        let value: f64 = value
            .parse()
            .with_context(|| format!("target `{item}`: `{value}` is not a number"))?;
        if let Some(t) = targets.iter().find(|t| t.measure == measure) {
            bail!(
                "target `{item}`: {} is already targeted ({} = {})",
                measure.label(),
                t.measure.label(),
                t.value
            );
        }
        let target = Target { measure, value };
        check_possible(&target).with_context(|| format!("target `{item}` cannot be met"))?;
        targets.push(target);
    }
    if targets.is_empty() {
        bail!(
            "no targets: give --target NAME=VALUE,..., the measures are {}",
            names()
        );
    }
    check_consistent(&targets)?;
    Ok(targets)
}

fn check_possible(target: &Target) -> anyhow::Result<()> {
    let v = target.value;
    if !v.is_finite() {
        bail!("the value must be a finite number, got {v}");
    }
    match target.measure {
        Measure::Flaring if v < 1.0 => bail!(
            "W2/W1 = {v} is below 1, but the largest width W2 is never smaller than the \
             smallest W1"
        ),
        Measure::Tilt if !(0.0..=FRAC_PI_2).contains(&v) => {
            bail!("the tilt phi must lie in [0, pi/2] radians, got {v}")
        }
        Measure::RibProminence if v < 0.0 => {
            bail!("H/W1 = {v} is negative, but the rib height H is never negative")
        }
        Measure::RelativeWidth | Measure::Length | Measure::MinWidth | Measure::MaxWidth
            if v <= 0.0 =>
        {
            bail!(
                "{} = {v}: lengths and widths are positive",
                target.measure.label()
            )
        }
        _ => Ok(()),
    }
}

fn check_consistent(targets: &[Target]) -> anyhow::Result<()> {
    let get = |m: Measure| targets.iter().find(|t| t.measure == m).map(|t| t.value);
    if let (Some(w1), Some(w2)) = (get(Measure::MinWidth), get(Measure::MaxWidth)) {
        if w2 < w1 {
            bail!("W2 = {w2} is below W1 = {w1}: the largest width cannot be the smaller");
        }
        if let Some(ratio) = get(Measure::Flaring) {
            if (w2 / w1 - ratio).abs() > 1e-12 * ratio {
                bail!("W1 = {w1}, W2 = {w2} and W2/W1 = {ratio} contradict each other");
            }
        }
    }
    if let (Some(w2), Some(l), Some(ratio)) = (
        get(Measure::MaxWidth),
        get(Measure::Length),
        get(Measure::RelativeWidth),
    ) {
        if (w2 / l - ratio).abs() > 1e-12 * ratio {
            bail!("W2 = {w2}, L = {l} and W2/L = {ratio} contradict each other");
        }
    }
    Ok(())
}

/// One free number of a config.
#[derive(Clone, Debug, PartialEq)]
pub enum Knob {
    /// `[orientation] tilt`.
    Tilt,
    /// `[flaring] scale`.
    Flaring,
    /// `[ribs] height`.
    RibHeight,
    /// `[ribs] wavenumber`.
    RibWavenumber,
    /// The ellipse's semi-axis `a` (along x) or `b` (along y; it sets L).
    CurveA,
    CurveB,
    /// A `[constants]` entry.
    Constant(String),
    /// One knot value of a `[parameters]` table.
    Knot(String, usize),
    /// One factor multiplying every value of a table (1 at the start).
    Scale(String),
}

impl Knob {
    /// How the command line names it.
    pub fn name(&self) -> String {
        match self {
            Knob::Tilt => "tilt".into(),
            Knob::Flaring => "flaring".into(),
            Knob::RibHeight => "ribs.height".into(),
            Knob::RibWavenumber => "ribs.wavenumber".into(),
            Knob::CurveA => "base_curve.a".into(),
            Knob::CurveB => "base_curve.b".into(),
            Knob::Constant(c) => c.clone(),
            Knob::Knot(t, i) => format!("{t}[{i}]"),
            Knob::Scale(t) => format!("{t}:scale"),
        }
    }

    /// Its value in `config` (a factor's is 1).
    fn get(&self, config: &ModelConfig) -> f64 {
        match self {
            Knob::Tilt => config.orientation.tilt,
            Knob::Flaring => config.flaring.scale,
            Knob::RibHeight => config.ribs.as_ref().map_or(0.0, |r| r.height),
            Knob::RibWavenumber => config.ribs.as_ref().map_or(0.0, |r| r.wavenumber),
            Knob::CurveA => config.base_curve.a.unwrap_or(0.0),
            Knob::CurveB => config.base_curve.b.unwrap_or(0.0),
            Knob::Constant(c) => config.constants[c],
            Knob::Knot(t, i) => config.parameters.tables[t][*i],
            Knob::Scale(_) => 1.0,
        }
    }

    /// Sets it to `v` in `config`, which holds the start's values (a factor scales them).
    fn set(&self, config: &mut ModelConfig, v: f64) {
        match self {
            Knob::Tilt => config.orientation.tilt = v,
            Knob::Flaring => config.flaring.scale = v,
            Knob::RibHeight => config.ribs.as_mut().expect("checked").height = v,
            Knob::RibWavenumber => config.ribs.as_mut().expect("checked").wavenumber = v,
            Knob::CurveA => config.base_curve.a = Some(v),
            Knob::CurveB => config.base_curve.b = Some(v),
            Knob::Constant(c) => *config.constants.get_mut(c).expect("checked") = v,
            Knob::Knot(t, i) => config.parameters.tables.get_mut(t).expect("checked")[*i] = v,
            Knob::Scale(t) => {
                for value in config.parameters.tables.get_mut(t).expect("checked") {
                    *value *= v;
                }
            }
        }
    }

    /// The range a valid config allows it (candidates are clamped into it, so a target at a
    /// bound, such as H/W1 = 0, is reached exactly rather than by an invalid step past it).
    fn bounds(&self) -> (f64, f64) {
        match self {
            Knob::Tilt => (0.0, FRAC_PI_2),
            Knob::RibHeight | Knob::RibWavenumber => (0.0, f64::INFINITY),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// The unit of its change in the distance from the start.
    fn scale(&self, config: &ModelConfig) -> f64 {
        let nonzero = |v: f64| if v.abs() > 1e-12 { v.abs() } else { 1.0 };
        match self {
            Knob::Knot(t, _) => nonzero(
                config.parameters.tables[t]
                    .iter()
                    .fold(0.0, |m, v| m.max(v.abs())),
            ),
            Knob::Scale(_) => 1.0,
            other => nonzero(other.get(config)),
        }
    }
}

/// The free parameters named by `spec` (`r0,f,tilt`, `r0:scale`, `r0[2]`, `ribs.height`,
/// `base_curve.b`, a constant): a table's name frees every knot value of it.
pub fn parse_free(spec: &str, loaded: &Loaded) -> anyhow::Result<Vec<Knob>> {
    let config = &loaded.config;
    let tables: Vec<&str> = config
        .parameters
        .tables
        .keys()
        .map(String::as_str)
        .collect();
    let available = || {
        let mut names = vec!["tilt".to_string(), "flaring".to_string()];
        if config.ribs.is_some() {
            names.extend(["ribs.height".to_string(), "ribs.wavenumber".to_string()]);
        }
        if config.base_curve.kind == CurveKind::Ellipse {
            names.extend(["base_curve.a".to_string(), "base_curve.b".to_string()]);
        }
        names.extend(config.constants.keys().cloned());
        for t in &tables {
            names.push(format!("{t} (or {t}:scale, {t}[i])"));
        }
        names.join(", ")
    };
    let mut knobs: Vec<Knob> = Vec::new();
    for item in spec.split(',').map(str::trim).filter(|i| !i.is_empty()) {
        let table = |name: &str| -> anyhow::Result<String> {
            if tables.contains(&name) {
                Ok(name.to_string())
            } else {
                bail!(
                    "free parameter `{item}`: the config has no table `{name}`; free \
                     parameters of {} are {}",
                    loaded.file,
                    available()
                )
            }
        };
        let new: Vec<Knob> = if let Some(name) = item.strip_suffix(":scale") {
            vec![Knob::Scale(table(name)?)]
        } else if let Some((name, rest)) = item.split_once('[') {
            let name = table(name)?;
            let index: usize = rest
                .strip_suffix(']')
                .and_then(|i| i.trim().parse().ok())
                .with_context(|| format!("free parameter `{item}`: expected {name}[index]"))?;
            let len = config.parameters.tables[&name].len();
            if index >= len {
                bail!(
                    "free parameter `{item}`: {name} has {len} knots, indices 0 to {}",
                    len - 1
                );
            }
            vec![Knob::Knot(name, index)]
        } else if config.constants.contains_key(item) {
            vec![Knob::Constant(item.to_string())]
        } else {
            match item {
                "tilt" | "phi" => vec![Knob::Tilt],
                "flaring" | "flaring.scale" => vec![Knob::Flaring],
                "ribs.height" | "height" | "eps" | "ribs.wavenumber" | "wavenumber" | "omega" => {
                    if config.ribs.is_none() {
                        bail!(
                            "free parameter `{item}`: {} has no [ribs] table (add one with \
                             height = 0 to fit the ribs)",
                            loaded.file
                        );
                    }
                    if item.contains("height") || item == "eps" {
                        vec![Knob::RibHeight]
                    } else {
                        vec![Knob::RibWavenumber]
                    }
                }
                "base_curve.a" | "base_curve.b" | "a" | "b" => {
                    if config.base_curve.kind != CurveKind::Ellipse {
                        bail!(
                            "free parameter `{item}`: only an ellipse base curve has the axes a \
                             and b"
                        );
                    }
                    if item.ends_with('a') {
                        vec![Knob::CurveA]
                    } else {
                        vec![Knob::CurveB]
                    }
                }
                name if tables.contains(&name) => (0..config.parameters.tables[name].len())
                    .map(|i| Knob::Knot(name.to_string(), i))
                    .collect(),
                _ => bail!(
                    "no free parameter `{item}` in {}; the free parameters are {}",
                    loaded.file,
                    available()
                ),
            }
        };
        for knob in new {
            let overlaps = |k: &Knob| match (k, &knob) {
                (Knob::Scale(a), Knob::Knot(b, _))
                | (Knob::Knot(a, _), Knob::Scale(b))
                | (Knob::Scale(a), Knob::Scale(b)) => a == b,
                (a, b) => a == b,
            };
            if let Some(old) = knobs.iter().find(|k| overlaps(k)) {
                bail!(
                    "free parameter `{item}`: {} is already free (as {}); a table is freed by \
                     its knots or by one common factor, not both",
                    knob.name(),
                    old.name()
                );
            }
            knobs.push(knob);
        }
    }
    if knobs.is_empty() {
        bail!(
            "no free parameters; the free parameters are {}",
            available()
        );
    }
    Ok(knobs)
}

/// The free parameters when none are named: for a width measure (W2/L, W2/W1, W1, W2) every
/// knot of r0 and f (of every table but the edges for a model without them, or its
/// constants if it has no such table), for phi the tilt, for H/W1 the rib height (with a
/// `[ribs]` table), for L the ellipse's b.
pub fn default_free(targets: &[Target], loaded: &Loaded) -> Vec<Knob> {
    let config = &loaded.config;
    let mut knobs = Vec::new();
    let knots = |name: &str| -> Vec<Knob> {
        (0..config.parameters.tables[name].len())
            .map(|i| Knob::Knot(name.to_string(), i))
            .collect()
    };
    if targets.iter().any(|t| t.measure.changes_with_widths()) {
        let preferred: Vec<&str> = ["r0", "f"]
            .into_iter()
            .filter(|t| config.parameters.tables.contains_key(*t))
            .collect();
        if !preferred.is_empty() {
            for t in preferred {
                knobs.extend(knots(t));
            }
        } else {
            let others: Vec<&String> = config
                .parameters
                .tables
                .keys()
                .filter(|t| !EDGES.contains(&t.as_str()))
                .collect();
            if others.is_empty() {
                knobs.extend(config.constants.keys().cloned().map(Knob::Constant));
            } else {
                for t in others {
                    knobs.extend(knots(t));
                }
            }
        }
    }
    let wants = |m: Measure| targets.iter().any(|t| t.measure == m);
    if wants(Measure::Tilt) {
        knobs.push(Knob::Tilt);
    }
    if wants(Measure::RibProminence) && config.ribs.is_some() {
        knobs.push(Knob::RibHeight);
    }
    if wants(Measure::Length) && config.base_curve.kind == CurveKind::Ellipse {
        knobs.push(Knob::CurveB);
    }
    knobs
}

/// What to fit.
#[derive(Clone, Debug)]
pub struct FitOptions {
    pub targets: Vec<Target>,
    /// The free parameters; `None` for [`default_free`].
    pub free: Option<Vec<Knob>>,
    /// The largest relative residual that counts as met (absolute below 1e-3).
    pub tolerance: f64,
    /// Surfaces the fit may evaluate (validated candidates and difference probes together).
    pub max_evaluations: usize,
}

impl FitOptions {
    pub fn new(targets: Vec<Target>) -> FitOptions {
        FitOptions {
            targets,
            free: None,
            tolerance: DEFAULT_TOLERANCE,
            max_evaluations: 20_000,
        }
    }
}

/// A target's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct MeasureRow {
    /// The short form (W2/L, ...).
    pub name: &'static str,
    /// The key in `surface --json`'s `measures`.
    pub key: &'static str,
    pub target: f64,
    pub start: f64,
    pub reached: f64,
    /// reached - target.
    pub residual: f64,
    /// (reached - target) / |target| (/ 1e-3 where |target| < 1e-3).
    pub relative_residual: f64,
}

/// A free parameter's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct FreeRow {
    pub name: String,
    pub start: f64,
    pub end: f64,
}

/// What the fit did, stage by stage.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Work {
    /// Surfaces built and measured (candidates and difference probes).
    pub evaluations: usize,
    /// Candidates refused as invalid (a fold, r0 <= 0 or theta1 >= theta2 somewhere, a value
    /// out of range).
    pub rejected: usize,
    pub reach_steps: usize,
    pub nelder_mead_iterations: u64,
    pub tie_break_steps: usize,
    /// At the end of the tie-break, how far (scaled) the closest point to the start of the
    /// linearised target set is from the fitted point (0 if there was no tie-break).
    pub gap: f64,
    /// Whether that gap is below 1e-4 (1 + distance): the fitted surface is then the closest
    /// to the start among those meeting the targets (locally), its distance within about
    /// gap^2 / 2 of the optimum. False when the tie-break stopped short of it (no step could
    /// both meet the targets and come closer, as at a fold) or the targets were not met.
    pub closest: bool,
}

/// A fit's result.
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    pub config: String,
    pub name: String,
    pub model: String,
    /// Whether every target is met within `tolerance`.
    pub met: bool,
    pub tolerance: f64,
    /// The largest |relative residual|.
    pub worst_residual: f64,
    pub measures: Vec<MeasureRow>,
    /// Every measure of the fitted surface.
    pub all_measures: Measures,
    pub free: Vec<FreeRow>,
    /// From the start to the fitted point, in scaled units (see the module's notes).
    pub distance: f64,
    pub work: Work,
    pub seconds: f64,
    /// The fitted config.
    #[serde(skip)]
    pub fitted: ModelConfig,
}

impl FitReport {
    /// The fitted config as text: the original's text with the changed values replaced.
    pub fn fitted_text(&self, loaded: &Loaded) -> anyhow::Result<String> {
        Ok(peristome_runtime::rewrite_config(
            &loaded.text,
            &loaded.file,
            &loaded.config,
            &self.fitted,
        )?)
    }
}

/// The fit's problem in scaled coordinates x (0 at the start).
struct Problem<'a> {
    loaded: &'a Loaded,
    start_surface: Surface,
    knobs: Vec<Knob>,
    starts: Vec<f64>,
    scales: Vec<f64>,
    targets: Vec<Target>,
    weights: Vec<f64>,
    evaluations: Cell<usize>,
    rejected: Cell<usize>,
    limit: usize,
}

impl Problem<'_> {
    /// x with every free parameter clamped into its bounds.
    fn clamp(&self, mut x: DVector<f64>) -> DVector<f64> {
        for (j, knob) in self.knobs.iter().enumerate() {
            let (lo, hi) = knob.bounds();
            let value = (self.starts[j] + self.scales[j] * x[j]).clamp(lo, hi);
            if value == lo || value == hi {
                x[j] = (value - self.starts[j]) / self.scales[j];
            }
        }
        x
    }

    fn config_at(&self, x: &[f64]) -> ModelConfig {
        let mut config = self.loaded.config.clone();
        for (j, knob) in self.knobs.iter().enumerate() {
            knob.set(&mut config, self.starts[j] + self.scales[j] * x[j]);
        }
        config
    }

    /// The measures at x: of a validated candidate (`None` if invalid), or, for a difference
    /// probe next to one, of the surface without the checks.
    fn measures_at(&self, x: &[f64], checked: bool) -> Option<Measures> {
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        self.evaluations.set(self.evaluations.get() + 1);
        let config = self.config_at(x);
        let kernels = self.loaded.kernels();
        let surface = if checked {
            peristome_runtime::validate(&config, &self.loaded.text, &self.loaded.file)
                .ok()
                .and_then(|_| {
                    self.loaded
                        .surface_like(config, Some(&self.start_surface))
                        .ok()
                })
                .map(|(surface, _)| surface)
        } else {
            Surface::reusing(
                config,
                &self.loaded.file,
                kernels,
                Some(&self.start_surface),
            )
            .ok()
        };
        let Some(surface) = surface else {
            if checked {
                self.rejected.set(self.rejected.get() + 1);
            }
            return None;
        };
        let m = measures(&surface, kernels, MEASURE_SAMPLES);
        let finite = self.targets.iter().all(|t| t.measure.of(&m).is_finite());
        if !finite && checked {
            self.rejected.set(self.rejected.get() + 1);
        }
        finite.then_some(m)
    }

    fn residuals(&self, m: &Measures) -> DVector<f64> {
        DVector::from_iterator(
            self.targets.len(),
            self.targets
                .iter()
                .zip(&self.weights)
                .map(|(t, w)| (t.measure.of(m) - t.value) / w),
        )
    }

    fn exhausted(&self) -> bool {
        self.evaluations.get() >= self.limit
    }

    /// Forward differences at x (whose residuals are r); a probe that fails steps back.
    fn jacobian(&self, x: &DVector<f64>, r: &DVector<f64>) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(r.len(), x.len());
        for c in 0..x.len() {
            for h in [STEP, -STEP] {
                let mut probe = x.clone();
                probe[c] += h;
                if let Some(m) = self.measures_at(probe.as_slice(), false) {
                    j.set_column(c, &((self.residuals(&m) - r) / h));
                    break;
                }
            }
        }
        j
    }
}

/// The damped least-squares step -(J^T J + lambda I)^-1 J^T r, which is the minimum-norm
/// step J^T (J J^T + lambda I)^-1 (-r), by the SVD (any shape of J).
fn damped_step(j: &DMatrix<f64>, r: &DVector<f64>, lambda: f64) -> DVector<f64> {
    let svd = j.clone().svd(true, true);
    let (u, vt) = (svd.u.expect("u"), svd.v_t.expect("v_t"));
    let top = svd.singular_values.max();
    let mut coefficients = u.transpose() * r;
    for (i, c) in coefficients.iter_mut().enumerate() {
        let s = svd.singular_values[i];
        *c = if s > 1e-12 * top {
            -s / (s * s + lambda) * *c
        } else {
            0.0
        };
    }
    vt.transpose() * coefficients
}

/// The minimum-norm solution y of J y = b (pseudo-inverse).
fn pseudo_solve(j: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    -damped_step(j, b, 0.0)
}

fn worst(r: &DVector<f64>) -> f64 {
    r.amax()
}

/// Stage 1: damped Gauss-Newton with minimum-norm steps from `x` until the targets are met,
/// the step stalls or the budget is spent.
fn reach(
    p: &Problem,
    mut x: DVector<f64>,
    mut r: DVector<f64>,
    tolerance: f64,
    steps: usize,
    work: &mut Work,
) -> (DVector<f64>, DVector<f64>) {
    let mut lambda = 1e-8;
    let mut stalls = 0;
    let limit = work.reach_steps + steps;
    while worst(&r) > tolerance && !p.exhausted() && stalls < 3 && work.reach_steps < limit {
        work.reach_steps += 1;
        let j = p.jacobian(&x, &r);
        let scale = j.norm_squared().max(1e-300);
        let mut accepted = false;
        while lambda < 1e12 && !p.exhausted() {
            let step = damped_step(&j, &r, lambda * scale);
            let candidate = p.clamp(&x + &step);
            if let Some(m) = p.measures_at(candidate.as_slice(), true) {
                let rc = p.residuals(&m);
                if rc.norm() < r.norm() {
                    let gain = r.norm() - rc.norm();
                    x = candidate;
                    stalls = if gain < 1e-12 * r.norm() {
                        stalls + 1
                    } else {
                        0
                    };
                    r = rc;
                    lambda = (lambda / 10.0).max(1e-12);
                    accepted = true;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    (x, r)
}

/// Stage 2: Nelder-Mead on the sum of squared residuals (invalid surfaces cost infinity).
struct SumOfSquares<'a, 'b>(&'a Problem<'b>);

impl CostFunction for SumOfSquares<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        if self.0.exhausted() {
            return Ok(f64::INFINITY);
        }
        let x = self.0.clamp(DVector::from_column_slice(x));
        Ok(self
            .0
            .measures_at(x.as_slice(), true)
            .map_or(f64::INFINITY, |m| self.0.residuals(&m).norm_squared()))
    }
}

fn nelder_mead(p: &Problem, x: &DVector<f64>, work: &mut Work) -> anyhow::Result<DVector<f64>> {
    // The simplex: x and a step of 0.05 (scaled) along each axis, halved until valid.
    let mut simplex = vec![x.as_slice().to_vec()];
    for c in 0..x.len() {
        let mut h = 0.05;
        loop {
            let mut vertex = x.as_slice().to_vec();
            vertex[c] += h;
            if p.measures_at(&vertex, true).is_some() || h.abs() < 1e-6 {
                simplex.push(vertex);
                break;
            }
            h = if h > 0.0 { -h } else { -h / 2.0 };
        }
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-24)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let iterations = (200 * x.len()).max(500) as u64;
    let result = Executor::new(SumOfSquares(p), solver)
        .configure(|state| state.max_iters(iterations))
        .run()
        .map_err(|e| anyhow::anyhow!("Nelder-Mead: {e}"))?;
    work.nelder_mead_iterations = result.state.iter;
    Ok(p.clamp(
        result
            .state
            .best_param
            .map_or_else(|| x.clone(), DVector::from_vec),
    ))
}

/// Stage 3: from a point meeting the targets, towards the closest such point to the start.
fn tie_break(
    p: &Problem,
    mut x: DVector<f64>,
    mut r: DVector<f64>,
    tolerance: f64,
    work: &mut Work,
) -> (DVector<f64>, DVector<f64>) {
    for _ in 0..60 {
        if p.exhausted() {
            break;
        }
        let j = p.jacobian(&x, &r);
        // The closest point to 0 of the linearised set {y: r + J (y - x) = 0}.
        let closest = pseudo_solve(&j, &(&j * &x - &r));
        let direction = closest - &x;
        work.gap = direction.norm();
        // The excess distance over the local optimum is about gap^2 / (2 |x|).
        work.closest = work.gap <= 1e-4 * (1.0 + x.norm());
        if work.gap <= 1e-6 * (1.0 + x.norm()) {
            break;
        }
        let mut t = 1.0;
        let mut moved = false;
        while t > 1e-3 && !p.exhausted() {
            let mut candidate = p.clamp(&x + &direction * t);
            // Chord steps back onto the targets, with this J.
            let mut met = None;
            for _ in 0..6 {
                let Some(m) = p.measures_at(candidate.as_slice(), true) else {
                    break;
                };
                let rc = p.residuals(&m);
                if worst(&rc) <= tolerance {
                    met = Some(rc);
                    break;
                }
                candidate = p.clamp(candidate + pseudo_solve(&j, &(-rc)));
            }
            if let Some(rc) = met {
                if candidate.norm() < x.norm() * (1.0 - 1e-12) {
                    x = candidate;
                    r = rc;
                    moved = true;
                    work.tie_break_steps += 1;
                    break;
                }
            }
            t /= 2.0;
        }
        if !moved {
            break;
        }
    }
    (x, r)
}

/// Fits `loaded`'s free parameters to the targets. Errors: targets that cannot be met at all
/// (see [`parse_targets`]), a target no free parameter changes, an invalid start. A fit that
/// ends without meeting the targets is a report with `met: false` and the nearest point found.
pub fn fit(loaded: &Loaded, options: &FitOptions) -> anyhow::Result<FitReport> {
    let clock = std::time::Instant::now();
    for target in &options.targets {
        check_possible(target).with_context(|| {
            format!(
                "target {} = {} cannot be met",
                target.measure.label(),
                target.value
            )
        })?;
    }
    check_consistent(&options.targets)?;
    if options.tolerance.is_nan() || options.tolerance <= 0.0 {
        bail!("the tolerance must be positive, got {}", options.tolerance);
    }
    let knobs = match &options.free {
        Some(k) => k.clone(),
        None => default_free(&options.targets, loaded),
    };
    if knobs.is_empty() {
        bail!(
            "no free parameters for the targets {}: name them with --free",
            options
                .targets
                .iter()
                .map(|t| t.measure.label())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let config = &loaded.config;
    let (start_surface, _) = loaded
        .checked_surface_of(config.clone())
        .context("the start config is not a valid surface")?;
    let problem = Problem {
        loaded,
        starts: knobs.iter().map(|k| k.get(config)).collect(),
        scales: knobs.iter().map(|k| k.scale(config)).collect(),
        knobs,
        start_surface,
        targets: options.targets.clone(),
        weights: options
            .targets
            .iter()
            .map(|t| t.value.abs().max(RESIDUAL_FLOOR))
            .collect(),
        evaluations: Cell::new(0),
        rejected: Cell::new(0),
        limit: options.max_evaluations,
    };
    let n = problem.knobs.len();
    let x0 = DVector::zeros(n);
    let m0 = problem
        .measures_at(x0.as_slice(), true)
        .context("the start surface cannot be measured")?;
    let r0 = problem.residuals(&m0);
    // A target that no free parameter changes, and that the start does not meet, is refused.
    let j0 = problem.jacobian(&x0, &r0);
    for (i, target) in options.targets.iter().enumerate() {
        if r0[i].abs() > options.tolerance && j0.row(i).amax() == 0.0 {
            let hint = match target.measure {
                Measure::Tilt => "free `tilt`",
                Measure::RibProminence if config.ribs.is_none() => {
                    "the config has no [ribs] table: add one (height = 0) and free `ribs.height`"
                }
                Measure::RibProminence => "free `ribs.height`",
                Measure::Length => "free `base_curve.b` (an ellipse's axis along y sets L)",
                _ => "free r0 or f",
            };
            bail!(
                "target {} = {}: none of the free parameters ({}) changes it (it stays {}); {hint}",
                target.measure.label(),
                target.value,
                problem
                    .knobs
                    .iter()
                    .map(Knob::name)
                    .collect::<Vec<_>>()
                    .join(", "),
                target.measure.of(&m0)
            );
        }
    }
    let tolerance = options.tolerance;
    let mut work = Work::default();
    // Reach deeper than the tolerance, so the tie-break has room to move.
    let (mut x, mut r) = reach(&problem, x0.clone(), r0, tolerance * 1e-3, 200, &mut work);
    if worst(&r) > tolerance && !problem.exhausted() {
        let y = nelder_mead(&problem, &x, &mut work)?;
        if let Some(m) = problem.measures_at(y.as_slice(), true) {
            let ry = problem.residuals(&m);
            if ry.norm() < r.norm() {
                (x, r) = (y, ry);
            }
        }
        (x, r) = reach(&problem, x, r, tolerance * 1e-3, 200, &mut work);
    }
    let met = worst(&r) <= tolerance;
    if met {
        (x, r) = tie_break(&problem, x, r, tolerance, &mut work);
        // The tie-break takes steps whose residuals are within the tolerance; a last
        // Gauss-Newton polish brings them down again where it can (it moves very little).
        (x, r) = reach(&problem, x, r, tolerance * 1e-3, 3, &mut work);
    }
    let fitted = problem.config_at(x.as_slice());
    let reached = problem
        .measures_at(x.as_slice(), true)
        .context("the fitted surface cannot be measured (a bug: it was accepted)")?;
    debug_assert_eq!(problem.residuals(&reached), r);
    work.evaluations = problem.evaluations.get();
    work.rejected = problem.rejected.get();
    let measures = options
        .targets
        .iter()
        .zip(&problem.weights)
        .map(|(t, w)| {
            let value = t.measure.of(&reached);
            MeasureRow {
                name: t.measure.label(),
                key: t.measure.key(),
                target: t.value,
                start: t.measure.of(&m0),
                reached: value,
                residual: value - t.value,
                relative_residual: (value - t.value) / w,
            }
        })
        .collect();
    let free = problem
        .knobs
        .iter()
        .enumerate()
        .map(|(j, k)| FreeRow {
            name: k.name(),
            start: problem.starts[j],
            end: problem.starts[j] + problem.scales[j] * x[j],
        })
        .collect();
    Ok(FitReport {
        config: loaded.file.clone(),
        name: config.name.clone(),
        model: loaded.model.name.to_string(),
        met,
        tolerance,
        worst_residual: worst(&r),
        measures,
        all_measures: reached,
        free,
        distance: x.norm(),
        work,
        seconds: clock.elapsed().as_secs_f64(),
        fitted,
    })
}

/// The error of a fit that ended without meeting its targets (the CLI exits with status 1).
#[derive(Debug, thiserror::Error)]
#[error(
    "the targets were not met (worst relative residual {worst:.3e} > tolerance {tolerance:e}): \
     they are out of reach from this start with these free parameters; the report shows the \
     nearest point found"
)]
pub struct NotMet {
    pub worst: f64,
    pub tolerance: f64,
}
