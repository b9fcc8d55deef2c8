//! The first time inside one integrator step at which a gap function g(t) (positive on the
//! surface) falls below zero, found on the step's dense output. Two crossings inside one step
//! (out and back in) are caught: a cubic Hermite model of g from its values and rates at the
//! step ends flags steps where g may dip below zero, and those steps are sampled densely.

/// Values and rates of a gap function at the two ends of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEnds {
    pub t0: f64,
    pub t1: f64,
    pub g0: f64,
    pub rate0: f64,
    pub g1: f64,
    pub rate1: f64,
}

/// Samples inside a flagged step: a dip narrower than a sixteenth of a step that the Hermite
/// model does not see is below what the step-size control resolves anyway.
const SAMPLES: usize = 16;

impl StepEnds {
    /// The cubic Hermite model of g at `tau` in [0, 1].
    fn hermite(&self, tau: f64) -> f64 {
        let h = self.t1 - self.t0;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        (2.0 * t3 - 3.0 * t2 + 1.0) * self.g0
            + (t3 - 2.0 * t2 + tau) * h * self.rate0
            + (-2.0 * t3 + 3.0 * t2) * self.g1
            + (t3 - t2) * h * self.rate1
    }

    /// True when the Hermite model has an interior minimum that comes within half of the
    /// smaller end value of zero: g may leave and re-enter the surface inside the step.
    fn may_dip(&self) -> bool {
        let h = self.t1 - self.t0;
        // H'(tau) = a tau^2 + b tau + c.
        let a = 6.0 * self.g0 + 3.0 * h * self.rate0 - 6.0 * self.g1 + 3.0 * h * self.rate1;
        let b = -6.0 * self.g0 - 4.0 * h * self.rate0 + 6.0 * self.g1 - 2.0 * h * self.rate1;
        let c = h * self.rate0;
        let floor = 0.5 * self.g0.min(self.g1);
        let mut stationary = [f64::NAN; 2];
        if a.abs() > 1e-300 {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                let root = disc.sqrt();
                stationary = [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)];
            }
        } else if b.abs() > 1e-300 {
            stationary[0] = -c / b;
        }
        stationary
            .iter()
            .any(|&tau| tau > 0.0 && tau < 1.0 && self.hermite(tau) < floor)
    }
}

/// The first time in the step where g falls below zero, or None. `g` evaluates the gap on the
/// dense output. The start must be on the surface (g0 >= 0).
pub fn first_crossing(ends: &StepEnds, mut g: impl FnMut(f64) -> f64) -> Option<f64> {
    if ends.g0.is_nan() || ends.g0 < 0.0 {
        return None;
    }
    if ends.g1 >= 0.0 && !ends.may_dip() {
        return None;
    }
    // Scan for the first sub-interval that starts on the surface and ends off it.
    let (t0, t1) = (ends.t0, ends.t1);
    let mut a = (t0, ends.g0);
    for k in 1..=SAMPLES {
        let t = if k == SAMPLES {
            t1
        } else {
            t0 + (t1 - t0) * k as f64 / SAMPLES as f64
        };
        let gt = if k == SAMPLES { ends.g1 } else { g(t) };
        if gt < 0.0 {
            return Some(root_in(a, (t, gt), &mut g));
        }
        a = (t, gt);
    }
    None
}

/// A root of g bracketed by a = (ta, ga >= 0) and b = (tb, gb < 0): the Illinois variant of
/// regula falsi. The result is the left end of a bracket no wider than a few ulps of t, so it
/// is never past the crossing by more than that.
// Hand-written: a bracketed scalar root on a polynomial does not warrant a dependency.
fn root_in(a: (f64, f64), b: (f64, f64), g: &mut impl FnMut(f64) -> f64) -> f64 {
    let ((mut ta, mut ga), (mut tb, mut gb)) = (a, b);
    if ga == 0.0 {
        return ta;
    }
    let mut side = 0i8;
    for _ in 0..200 {
        let width = tb - ta;
        if width <= 4.0 * f64::EPSILON * ta.abs().max(tb.abs()).max(1e-300) {
            break;
        }
        let mut t = (ta * gb - tb * ga) / (gb - ga);
        if !(t > ta && t < tb) {
            t = 0.5 * (ta + tb);
        }
        let gt = g(t);
        if gt >= 0.0 {
            (ta, ga) = (t, gt);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            (tb, gb) = (t, gt);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
        if ga == 0.0 {
            break;
        }
    }
    ta
}
