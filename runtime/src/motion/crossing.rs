//! The first time inside one integrator step at which a gap function g(t) (positive on the
//! surface) falls below zero, found on the step's dense output. Two crossings inside one step
//! (out and back in) are caught: a cubic Hermite model of g from its values and rates at the
//! step ends flags steps where g may dip below zero, and those steps are sampled densely.

use crate::numerics::hermite::cubic_hermite;
use crate::numerics::roots::{golden_section, illinois};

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
        cubic_hermite(self.g0, h * self.rate0, self.g1, h * self.rate1, tau)
    }

    /// The stationary points of the Hermite model in (0, 1), NaN where there is none. The roots
    /// of H' are taken in the cancellation-free form, so a model that is nearly a parabola
    /// (its cubic coefficient rounding noise) keeps its minimum.
    fn stationary_points(&self) -> [f64; 2] {
        let h = self.t1 - self.t0;
        // H'(tau) = a tau^2 + b tau + c.
        let a = 6.0 * self.g0 + 3.0 * h * self.rate0 - 6.0 * self.g1 + 3.0 * h * self.rate1;
        let b = -6.0 * self.g0 - 4.0 * h * self.rate0 + 6.0 * self.g1 - 2.0 * h * self.rate1;
        let c = h * self.rate0;
        let disc = b * b - 4.0 * a * c;
        let mut points = [f64::NAN; 2];
        if disc >= 0.0 {
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q != 0.0 {
                points = [c / q, if a != 0.0 { q / a } else { f64::NAN }];
            } else if a != 0.0 {
                points = [0.0, f64::NAN];
            }
        }
        points.map(|tau| {
            if tau > 0.0 && tau < 1.0 {
                tau
            } else {
                f64::NAN
            }
        })
    }

    /// True when the Hermite model has an interior minimum that comes within half of the
    /// smaller end value of zero: g may leave and re-enter the surface inside the step.
    #[inline]
    fn may_dip(&self) -> bool {
        let floor = 0.5 * self.g0.min(self.g1);
        !self.stays_above(floor) && self.dips_below(floor)
    }

    /// The Hermite model at its stationary points against `floor`.
    fn dips_below(&self, floor: f64) -> bool {
        self.stationary_points()
            .iter()
            .any(|&tau| !tau.is_nan() && self.hermite(tau) < floor)
    }

    /// True when the model provably stays above `floor` on the whole step, so that
    /// [`StepEnds::dips_below`] would say no (the common step, at a tenth of its cost): a cubic
    /// lies within the hull of its Bernstein control points g0, g0 + h rate0 / 3,
    /// g1 - h rate1 / 3, g1, and these clear `floor` by far more than the rounding of the
    /// model's evaluation (a few ulps of the sum of the magnitudes). False when in doubt, NaN
    /// included.
    #[inline]
    fn stays_above(&self, floor: f64) -> bool {
        let h = self.t1 - self.t0;
        let (m0, m1) = (h * self.rate0, h * self.rate1);
        let lowest = (self.g0.min(self.g1)).min((self.g0 + m0 / 3.0).min(self.g1 - m1 / 3.0));
        let margin = 1e-12 * (self.g0.abs() + self.g1.abs() + m0.abs() + m1.abs());
        lowest > floor + margin
    }
}

/// The first time in the step where g falls below zero, or None. `g` evaluates the gap on the
/// dense output. A start already off the surface (g0 < 0) crosses at t0.
pub fn first_crossing(ends: &StepEnds, mut g: impl FnMut(f64) -> f64) -> Option<f64> {
    if ends.g0.is_nan() {
        return None;
    }
    if ends.g0 < 0.0 {
        return Some(ends.t0);
    }
    if ends.g1 >= 0.0 && !ends.may_dip() {
        return None;
    }
    let (t0, t1) = (ends.t0, ends.t1);
    // Sample at k / SAMPLES and at the Hermite model's stationary points, in order (fixed
    // arrays: the step loop does not allocate).
    let mut taus = [f64::NAN; SAMPLES + 1];
    for (k, tau) in taus.iter_mut().enumerate().take(SAMPLES - 1) {
        *tau = (k + 1) as f64 / SAMPLES as f64;
    }
    let [p, q] = ends.stationary_points();
    taus[SAMPLES - 1] = p;
    taus[SAMPLES] = q;
    taus.sort_unstable_by(|a, b| a.total_cmp(b));
    // The start, every tau (uniform and stationary) and the end.
    let mut samples = [(t0, ends.g0); SAMPLES + 3];
    let mut count = 1;
    for tau in taus.into_iter().filter(|t| !t.is_nan()).chain([1.0]) {
        let t = if tau == 1.0 { t1 } else { t0 + (t1 - t0) * tau };
        let gt = if tau == 1.0 { ends.g1 } else { g(t) };
        if gt < 0.0 {
            return Some(root_in(samples[count - 1], (t, gt), &mut g));
        }
        samples[count] = (t, gt);
        count += 1;
    }
    // Every sample is on the surface: a dip narrower than the sample spacing can still hide
    // around a sample that is a local minimum well below the ends; search it by golden section.
    let samples = &samples[..count];
    let floor = 0.5 * ends.g0.min(ends.g1);
    for i in 1..count - 1 {
        let (before, here, after) = (samples[i - 1], samples[i], samples[i + 1]);
        if here.1 > before.1 || here.1 > after.1 || here.1 >= floor {
            continue;
        }
        if let Some(t) = dip_below_zero(before, after.0, &mut g) {
            return Some(t);
        }
    }
    None
}

/// Golden-section search for a point below zero of g on (a.0, b), whose left end a is on the
/// surface; the first crossing before that point, if one is found.
fn dip_below_zero(a: (f64, f64), b: f64, g: &mut impl FnMut(f64) -> f64) -> Option<f64> {
    let below = golden_section(a.0, b, 100, &mut *g, |_, f| f < 0.0).err()?;
    Some(root_in(a, below, g))
}

/// A root of g bracketed by a = (ta, ga >= 0) and b = (tb, gb < 0) (see [`illinois`]).
fn root_in(a: (f64, f64), b: (f64, f64), g: &mut impl FnMut(f64) -> f64) -> f64 {
    illinois(a, b, g)
}

#[cfg(test)]
mod tests {
    use super::StepEnds;
    use crate::numerics::random::Lcg;

    /// The Bernstein bound only ever skips steps whose Hermite model stays above the floor,
    /// checked two ways: the stationary points say no dip, and so does dense sampling.
    #[test]
    fn the_quick_bound_never_changes_whether_a_step_may_dip() {
        let mut rng = Lcg(0xd1b);
        let (mut quick, mut dips) = (0, 0);
        for trial in 0..200_000 {
            let scale = [1e-9, 1e-3, 1.0, 1e3][trial % 4];
            let t0 = 10.0 * rng.next_f64();
            let h = 1e-4 + rng.next_f64();
            let g0 = scale * rng.next_f64();
            let g1 = if trial % 7 == 0 {
                g0
            } else {
                scale * rng.next_f64()
            };
            let rate = |rng: &mut Lcg| scale * (8.0 * rng.next_f64() - 4.0) / h;
            let (rate0, rate1) = (rate(&mut rng), rate(&mut rng));
            let ends = StepEnds {
                t0,
                t1: t0 + h,
                g0,
                rate0,
                g1,
                rate1,
            };
            let floor = 0.5 * g0.min(g1);
            let full = ends.dips_below(floor);
            assert_eq!(ends.may_dip(), full, "{ends:?}");
            dips += usize::from(full);
            if ends.stays_above(floor) {
                quick += 1;
                assert!(!full, "{ends:?}");
                for k in 0..=1000 {
                    let g = ends.hermite(k as f64 / 1000.0);
                    assert!(g >= floor, "{ends:?}: {g} at tau {}", k as f64 / 1000.0);
                }
            }
        }
        // Both answers occur, and the bound decides most steps.
        assert!(
            dips > 10_000 && quick > 50_000,
            "dips {dips}, quick {quick}"
        );
        let nan = StepEnds {
            t0: 0.0,
            t1: 1.0,
            g0: 1.0,
            rate0: f64::NAN,
            g1: 1.0,
            rate1: 0.0,
        };
        assert!(!nan.stays_above(0.5));
    }
}
