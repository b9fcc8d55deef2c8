//! Filling the kernels' inputs from a model config: a plan made once from the input names,
//! then one pass per s with no allocation.

use crate::config::{ConfigError, ModelConfig, PARAMETER_NAMES};
use crate::curve::{ArcLength, BaseCurve};
use crate::spline::{interval, Spline};

/// Where one input comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// Base curve x (0) or y (1), derivative `order`.
    Curve(usize, usize),
    /// Parameter spline `index` (in `PARAMETER_NAMES` order), derivative `order`, times `scale`.
    Spline(usize, usize, f64),
    ArcLength,
    Constant(f64),
}

/// An input the config cannot provide.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the surface model reads `{0}`, which a model config does not provide")]
pub struct UnknownInput(pub String);

/// The model config made ready for evaluation at any s.
#[derive(Clone, Debug)]
pub struct Surface {
    pub config: ModelConfig,
    pub curve: BaseCurve,
    pub splines: [Spline; 7],
    pub arc_length: ArcLength,
    names: Vec<String>,
    plan: Vec<Source>,
    varying: Varying,
}

/// Cells of the arc-length table: Hermite interpolation error ~ (length / cells)^4.
const ARC_CELLS: usize = 4096;

impl Surface {
    /// Prepares `config` for kernels reading `inputs`.
    pub fn new(
        config: ModelConfig,
        file: &str,
        inputs: &[&str],
    ) -> Result<Surface, SurfaceSetupError> {
        let splines = config.splines(file)?;
        let curve = config.base_curve(file)?;
        let knots = &config.parameters.s;
        let arc_length = ArcLength::new(&curve, knots[0], knots[knots.len() - 1], ARC_CELLS);
        let plan = inputs
            .iter()
            .map(|name| source(&config, name).ok_or_else(|| UnknownInput(name.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        let varying = Varying::of(&plan);
        Ok(Surface {
            config,
            curve,
            splines,
            arc_length,
            names: inputs.iter().map(|name| name.to_string()).collect(),
            plan,
            varying,
        })
    }

    /// The distal end s1 (first knot).
    pub fn s1(&self) -> f64 {
        self.config.parameters.s[0]
    }

    /// The proximal end sn (last knot).
    pub fn sn(&self) -> f64 {
        let knots = &self.config.parameters.s;
        knots[knots.len() - 1]
    }

    /// The same surface without ribs (eps = 0), for the smooth area that A_in is measured on.
    pub fn without_ribs(&self) -> Surface {
        let mut smooth = self.clone();
        smooth.config.ribs = None;
        smooth.plan = self
            .names
            .iter()
            .map(|name| source(&smooth.config, name).expect("the names were accepted before"))
            .collect();
        smooth.varying = Varying::of(&smooth.plan);
        smooth
    }

    /// Number of inputs per point.
    pub fn len(&self) -> usize {
        self.plan.len()
    }

    /// True when the kernels read nothing.
    pub fn is_empty(&self) -> bool {
        self.plan.is_empty()
    }

    /// Fills `out` (one slot per input) at `s`; each spline is evaluated once.
    pub fn fill(&self, s: f64, out: &mut [f64]) {
        self.fill_constants(out);
        self.fill_varying(s, out);
    }

    /// Fills only the inputs that do not depend on s (tilt, rib constants, gravity).
    pub fn fill_constants(&self, out: &mut [f64]) {
        for (slot, src) in out.iter_mut().zip(&self.plan) {
            if let Source::Constant(c) = *src {
                *slot = c;
            }
        }
    }

    /// Fills only the inputs that depend on s; the constant slots of `out` are left as they
    /// are (see [`Surface::fill_constants`]).
    pub fn fill_varying(&self, s: f64, out: &mut [f64]) {
        let (x, y) = self.curve.jets(s);
        let curve = [x, y];
        for &(slot, which, k) in &self.varying.curve {
            out[slot] = curve[which][k];
        }
        // The seven splines share their knots: one search finds the piece for all.
        let piece = interval(&self.config.parameters.s, s);
        for &(index, first) in &self.varying.splines {
            let jet = self.splines[index].jet_in(piece, s);
            for &(slot, k, scale) in &self.varying.spline_slots[first.0..first.1] {
                out[slot] = scale * jet[k];
            }
        }
        for &slot in &self.varying.arc_length {
            out[slot] = self.arc_length.value(s);
        }
    }
}

/// The s-dependent part of the plan, grouped by source so that filling does not branch.
#[derive(Clone, Debug, Default)]
struct Varying {
    /// (slot, 0 for x or 1 for y, derivative order).
    curve: Vec<(usize, usize, usize)>,
    /// (spline index, range of `spline_slots`) for each spline that is read.
    splines: Vec<(usize, (usize, usize))>,
    /// (slot, derivative order, scale).
    spline_slots: Vec<(usize, usize, f64)>,
    arc_length: Vec<usize>,
}

impl Varying {
    fn of(plan: &[Source]) -> Varying {
        let mut varying = Varying::default();
        for (slot, src) in plan.iter().enumerate() {
            match *src {
                Source::Curve(which, k) => varying.curve.push((slot, which, k)),
                Source::ArcLength => varying.arc_length.push(slot),
                Source::Spline(..) | Source::Constant(_) => {}
            }
        }
        for index in 0..7 {
            let start = varying.spline_slots.len();
            for (slot, src) in plan.iter().enumerate() {
                if let Source::Spline(i, k, scale) = *src {
                    if i == index {
                        varying.spline_slots.push((slot, k, scale));
                    }
                }
            }
            let end = varying.spline_slots.len();
            if end > start {
                varying.splines.push((index, (start, end)));
            }
        }
        varying
    }
}

/// A config that cannot feed the kernels.
#[derive(Debug, thiserror::Error)]
pub enum SurfaceSetupError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Input(#[from] UnknownInput),
}

/// `name` or `name_d<k>`.
fn split_derivative(name: &str) -> (&str, usize) {
    if let Some(i) = name.rfind("_d") {
        if let Ok(k) = name[i + 2..].parse::<usize>() {
            return (&name[..i], k);
        }
    }
    (name, 0)
}

/// The value of a constant input: the tilt, gravity and the rib constants.
fn constant(config: &ModelConfig, name: &str) -> Option<f64> {
    let ribs = config.ribs.as_ref();
    match name {
        "phi" => Some(config.orientation.tilt),
        "g" => Some(config.dynamics.gravity),
        "eps" => Some(ribs.map_or(0.0, |r| r.height)),
        "omega" => Some(ribs.map_or(0.0, |r| r.wavenumber)),
        "m" => Some(ribs.map_or(1.0, |r| f64::from(r.sharpness))),
        _ => None,
    }
}

fn source(config: &ModelConfig, name: &str) -> Option<Source> {
    // Sines and cosines of constants, hoisted out of the kernels by the generator.
    if let Some(p) = name.strip_prefix("_sin_") {
        return constant(config, p).map(|c| Source::Constant(c.sin()));
    }
    if let Some(p) = name.strip_prefix("_cos_") {
        return constant(config, p).map(|c| Source::Constant(c.cos()));
    }
    if let Some(c) = constant(config, name) {
        return Some(Source::Constant(c));
    }
    let (base, k) = split_derivative(name);
    match base {
        "x" if k <= 3 => Some(Source::Curve(0, k)),
        "y" if k <= 3 => Some(Source::Curve(1, k)),
        // Without ribs lambda only appears multiplied by eps = 0: skip the table lookup.
        "lambda" if k == 0 && config.ribs.as_ref().is_none_or(|r| r.height == 0.0) => {
            Some(Source::Constant(0.0))
        }
        "lambda" if k == 0 => Some(Source::ArcLength),
        _ => {
            let index = PARAMETER_NAMES.iter().position(|p| *p == base)?;
            let scale = if base == "f" {
                config.flaring.scale
            } else {
                1.0
            };
            (k <= 3).then_some(Source::Spline(index, k, scale))
        }
    }
}
