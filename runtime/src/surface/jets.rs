//! Filling the kernels' inputs from a model config: a plan made once from the model's typed
//! inputs, then one pass per s with no allocation.

use crate::surface::config::{ConfigError, ModelConfig, NamedSplines};
use crate::surface::curve::{ArcLength, BaseCurve, Trig};
use crate::surface::inputs::{constant_value, BASE_CURVE, FLARING};
use crate::surface::kernel::{Input, Interface, Lanes, SurfaceKernels, LANES};
use crate::surface::spline_table::{self, Gather, SplineTable};
use peristome_math::sincos::{self, SinCos};

/// Where one input comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// Base curve x (0) or y (1), derivative `order`.
    Curve(usize, usize),
    /// Parameter spline `index` (see [`NamedSplines::index`]), derivative `order`, times `scale`.
    Spline(usize, usize, f64),
    ArcLength,
    Constant(f64),
}

/// An input the config cannot provide.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the surface model `{model}` reads {what}, which this config does not provide")]
pub struct UnknownInput {
    pub model: String,
    pub what: String,
}

/// The model config made ready for evaluation at any s. Its public fields are for reading:
/// the jets' own tables (the splines' coefficients laid out for lanes, the ellipse's factors,
/// the plan of slots) are built from them in [`Surface::new`], so a change means a new surface.
#[derive(Clone, Debug)]
pub struct Surface {
    pub config: ModelConfig,
    pub curve: BaseCurve,
    pub splines: NamedSplines,
    pub arc_length: ArcLength,
    interface: &'static Interface,
    plan: Vec<Source>,
    varying: Varying,
}

/// Cells of the arc-length table: Hermite interpolation error ~ (length / cells)^4.
const ARC_CELLS: usize = 4096;

/// Highest derivative the splines and base curves give.
const MAX_ORDER: usize = 3;

impl Surface {
    /// Prepares `config` for `kernels`. The config should have passed
    /// [`crate::check_against_model`] (which places its errors in the file); this checks only
    /// that every input has a source.
    pub fn new(
        config: ModelConfig,
        file: &str,
        kernels: &dyn SurfaceKernels,
    ) -> Result<Surface, SurfaceSetupError> {
        Surface::reusing(config, file, kernels, None)
    }

    /// Prepares `config` for `kernels` like [`Surface::new`], taking from `previous` what is
    /// the same: its splines when the `[parameters]` tables are, its base curve and arc-length
    /// table when the base curve and the knots are (a flaring sweep changes neither).
    pub fn reusing(
        config: ModelConfig,
        file: &str,
        kernels: &dyn SurfaceKernels,
        previous: Option<&Surface>,
    ) -> Result<Surface, SurfaceSetupError> {
        let same_tables = previous.filter(|p| p.config.parameters == config.parameters);
        let splines = match same_tables {
            Some(p) => p.splines.clone(),
            None => config.splines(file)?,
        };
        let knots = &config.parameters.s;
        let same_curve = previous.filter(|p| {
            p.config.base_curve == config.base_curve && p.config.parameters.s == *knots
        });
        let (curve, arc_length) = match same_curve {
            Some(p) => (p.curve.clone(), p.arc_length.clone()),
            None => {
                let curve = config.base_curve(file)?;
                let arc_length =
                    ArcLength::new(&curve, knots[0], knots[knots.len() - 1], ARC_CELLS);
                (curve, arc_length)
            }
        };
        let interface = kernels.interface();
        let plan = plan(&config, &splines, interface)?;
        let varying = Varying::of(&plan, &curve, &splines, knots);
        Ok(Surface {
            config,
            curve,
            splines,
            arc_length,
            interface,
            plan,
            varying,
        })
    }

    /// The name of the model the surface was prepared for.
    pub fn model(&self) -> &'static str {
        self.interface.name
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

    /// (theta1, theta2), the edges, at `s`.
    pub fn edges(&self, s: f64) -> (f64, f64) {
        self.splines.edges(s)
    }

    /// The same surface without ribs (eps = 0), for the smooth area that A_in is measured on.
    pub fn without_ribs(&self) -> Surface {
        let mut smooth = self.clone();
        smooth.config.ribs = None;
        smooth.plan = plan(&smooth.config, &smooth.splines, self.interface)
            .expect("the inputs were accepted before");
        smooth.varying = Varying::of(
            &smooth.plan,
            &smooth.curve,
            &smooth.splines,
            &smooth.config.parameters.s,
        );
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
        self.fill_varying_using(sincos::Portable, s, out);
    }

    /// [`Surface::fill_varying`] with an ellipse's sine and cosine computed by `lanes` (every
    /// implementation gives the same bits; `SurfaceKernels::rhs` passes the accel's, so that
    /// a `sincos::Speculative` sees this argument too).
    // Inlined where it is called, so that `SurfaceKernels::rhs` compiles it into each of its
    // instruction sets.
    #[inline(always)]
    pub fn fill_varying_using<L: SinCos>(&self, lanes: L, s: f64, out: &mut [f64]) {
        let ellipse = &self.varying.ellipse;
        if !ellipse.is_empty() {
            assert!(
                ellipse.slot_end <= out.len(),
                "the ellipse's slots in `out`"
            );
            // Straight into the slots, as `BaseCurve::jets` multiplies them.
            let ([sn], [cs]) = lanes.sin_cos([s]);
            for (terms, trig) in [(&ellipse.sin, sn), (&ellipse.cos, cs)] {
                for &(slot, factor) in terms {
                    // SAFETY: every slot is below `slot_end`, checked above.
                    unsafe { *out.get_unchecked_mut(slot) = factor * trig };
                }
            }
        }
        if !self.varying.curve.is_empty() {
            let (x, y) = self.curve.jets(s);
            let xy = [x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]];
            for &(slot, index) in &self.varying.curve {
                out[slot] = xy[index];
            }
        }
        // The splines share their knots: one search finds the piece for all.
        self.varying.splines.fill(s, out);
        for &slot in &self.varying.arc_length {
            out[slot] = self.arc_length.value(s);
        }
    }
}

/// The source of every input of `model`, or the first that `config` cannot give.
fn plan(
    config: &ModelConfig,
    splines: &NamedSplines,
    interface: &Interface,
) -> Result<Vec<Source>, UnknownInput> {
    let model = interface.name;
    let unknown = |what: String| UnknownInput {
        model: model.to_string(),
        what,
    };
    let constant = |name: &str| {
        constant_value(config, name).ok_or_else(|| unknown(format!("the scalar `{name}`")))
    };
    // An input that no kernel reads while some scalar is 0 is filled with 0.
    let idle = |slot: usize| {
        interface
            .idle_when_zero
            .iter()
            .any(|&(k, p)| k == slot && constant_value(config, p) == Some(0.0))
    };
    interface
        .inputs
        .iter()
        .enumerate()
        .map(|(slot, input)| match *input {
            _ if idle(slot) => Ok(Source::Constant(0.0)),
            Input::Constant(name) => constant(name).map(Source::Constant),
            Input::Sin(name) => constant(name).map(|c| Source::Constant(c.sin())),
            Input::Cos(name) => constant(name).map(|c| Source::Constant(c.cos())),
            Input::ArcLength => Ok(Source::ArcLength),
            Input::Jet { order, function } if order > MAX_ORDER => Err(unknown(format!(
                "derivative {order} of `{function}` (splines give {MAX_ORDER})"
            ))),
            Input::Jet { function, order } => {
                if let Some(which) = BASE_CURVE.iter().position(|c| *c == function) {
                    return Ok(Source::Curve(which, order));
                }
                let index = splines
                    .index(function)
                    .ok_or_else(|| unknown(format!("the function `{function}` of s")))?;
                let scale = if function == FLARING {
                    config.flaring.scale
                } else {
                    1.0
                };
                Ok(Source::Spline(index, order, scale))
            }
        })
        .collect()
}

impl Surface {
    /// [`Surface::fill_constants`] for [`LANES`] points: `out[slot][lane]`.
    pub fn fill_constants_lanes(&self, out: &mut [Lanes]) {
        for (slot, src) in out.iter_mut().zip(&self.plan) {
            if let Source::Constant(c) = *src {
                *slot = [c; LANES];
            }
        }
    }

    /// [`Surface::fill_varying`] for [`LANES`] points at once, lane `l` at `s[l]`, into
    /// `out[slot][l]`: every lane's values equal `fill_varying`'s at its s to the bit (each
    /// lane performs its operations; the lanes are element-wise arithmetic on `[f64; LANES]`),
    /// in AVX2 registers where the CPU has them. Rust never contracts `a * b + c` into a fused
    /// multiply-add, so the AVX2 copy and [`Surface::fill_varying_lanes_baseline`] give the
    /// same bits.
    pub fn fill_varying_lanes(&self, s: Lanes, out: &mut [Lanes]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            /// # Safety
            /// The CPU must run AVX2.
            #[target_feature(enable = "avx2")]
            unsafe fn in_avx2(surface: &Surface, s: Lanes, out: &mut [Lanes]) {
                // SAFETY: the caller promises AVX2.
                let (sincos, gather) = unsafe {
                    (
                        sincos::Avx2::new_unchecked(),
                        spline_table::Avx2::new_unchecked(),
                    )
                };
                surface.fill_lanes_inlined(s, out, sincos, gather)
            }
            // SAFETY: checked just above.
            return unsafe { in_avx2(self, s, out) };
        }
        self.fill_lanes_inlined(s, out, sincos::Baseline::default(), spline_table::Loads)
    }

    /// [`Surface::fill_varying_lanes`] compiled for the target's baseline (SSE2 on x86-64)
    /// whatever the CPU: the same bits (tested).
    pub fn fill_varying_lanes_baseline(&self, s: Lanes, out: &mut [Lanes]) {
        self.fill_lanes_inlined(s, out, sincos::Baseline::default(), spline_table::Loads)
    }

    /// The body of [`Surface::fill_varying_lanes`], inlined into each instruction set's copy.
    #[inline(always)]
    fn fill_lanes_inlined<L: SinCos, G: Gather>(
        &self,
        s: Lanes,
        out: &mut [Lanes],
        sincos: L,
        gather: G,
    ) {
        let ellipse = &self.varying.ellipse;
        if !ellipse.is_empty() {
            assert!(
                ellipse.slot_end <= out.len(),
                "the ellipse's slots in `out`"
            );
            // Straight into the slots, as `BaseCurve::jets_lanes` multiplies them.
            let (sn, cs) = sincos.sin_cos(s);
            for (terms, trig) in [(&ellipse.sin, &sn), (&ellipse.cos, &cs)] {
                for &(slot, factor) in terms {
                    let mut value = [0.0; LANES];
                    for (value, &t) in value.iter_mut().zip(trig) {
                        *value = factor * t;
                    }
                    // SAFETY: every slot is below `slot_end`, checked above.
                    unsafe { *out.get_unchecked_mut(slot) = value };
                }
            }
        }
        if !self.varying.curve.is_empty() {
            let (x, y) = self.curve.jets_lanes(s, sincos);
            let xy = [x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]];
            for &(slot, index) in &self.varying.curve {
                out[slot] = xy[index];
            }
        }
        self.varying.splines.fill_lanes(s, out, gather);
        if !self.varying.arc_length.is_empty() {
            let lambda = self.arc_length.value_lanes(s);
            for &slot in &self.varying.arc_length {
                out[slot] = lambda;
            }
        }
    }
}

/// The s-dependent part of the plan, grouped by source so that filling does not branch.
#[derive(Clone, Debug, Default)]
struct Varying {
    /// The base curve's slots when it is an ellipse, written as a factor times sin or cos.
    ellipse: EllipseSlots,
    /// (slot, derivative order of x, or 4 + that of y), for other base curves.
    curve: Vec<(usize, usize)>,
    /// Every slot read from a parameter spline.
    splines: SplineTable,
    arc_length: Vec<usize>,
}

/// The ellipse's slots (see [`BaseCurve::ellipse_terms`]): (slot, factor) of those that
/// multiply sin s, and of those that multiply cos s.
#[derive(Clone, Debug, Default)]
struct EllipseSlots {
    sin: Vec<(usize, f64)>,
    cos: Vec<(usize, f64)>,
    /// One more than the largest slot (0 without slots).
    slot_end: usize,
}

impl EllipseSlots {
    fn is_empty(&self) -> bool {
        self.sin.is_empty() && self.cos.is_empty()
    }
}

impl Varying {
    fn of(plan: &[Source], curve: &BaseCurve, splines: &NamedSplines, knots: &[f64]) -> Varying {
        let mut varying = Varying::default();
        let mut spline_slots = Vec::new();
        let terms = curve.ellipse_terms();
        for (slot, src) in plan.iter().enumerate() {
            match *src {
                Source::Curve(which, k) => match terms {
                    Some(terms) => {
                        let (trig, factor) = terms[4 * which + k];
                        let ellipse = &mut varying.ellipse;
                        match trig {
                            Trig::Sin => ellipse.sin.push((slot, factor)),
                            Trig::Cos => ellipse.cos.push((slot, factor)),
                        }
                        ellipse.slot_end = ellipse.slot_end.max(slot + 1);
                    }
                    None => varying.curve.push((slot, 4 * which + k)),
                },
                Source::ArcLength => varying.arc_length.push(slot),
                Source::Spline(index, k, scale) => {
                    spline_slots.push((slot, splines.at(index), k, scale))
                }
                Source::Constant(_) => {}
            }
        }
        varying.splines = SplineTable::new(knots, &spline_slots);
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
