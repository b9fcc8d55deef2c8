//! Scalar searches on an interval: bracketed roots (the Illinois variant of regula falsi, and
//! bisection of an increasing function) and golden-section search for a minimum.

// Hand-written: bracketed scalar searches on smooth functions do not warrant a dependency, and
// the trajectories' event location needs their exact stopping rules.

/// The golden ratio's conjugate, (sqrt 5 - 1) / 2.
fn golden() -> f64 {
    0.5 * (5f64.sqrt() - 1.0)
}

/// A root of `g` bracketed by a = (ta, ga >= 0) and b = (tb, gb < 0), by the Illinois variant of
/// regula falsi. The result is the left end of a bracket no wider than a few ulps of t, so it
/// is never past the crossing by more than that.
pub fn illinois(a: (f64, f64), b: (f64, f64), g: &mut impl FnMut(f64) -> f64) -> f64 {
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

/// The t in [lo, hi] with f(t) = target for an increasing `f` with f(lo) <= target <= f(hi),
/// by bisection to a few ulps.
pub fn bisect_increasing(mut f: impl FnMut(f64) -> f64, target: f64, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Golden-section search for the minimum of `f` on (lo, hi), at most `iterations` steps or
/// until the interval is a few ulps wide. `stop(x, f(x))` is asked of every new point; the
/// first point it accepts is returned as `Err((x, f(x)))`, otherwise `Ok((lo, hi))`, the final
/// interval.
pub fn golden_section(
    lo: f64,
    hi: f64,
    iterations: usize,
    mut f: impl FnMut(f64) -> f64,
    mut stop: impl FnMut(f64, f64) -> bool,
) -> Result<(f64, f64), (f64, f64)> {
    let r = golden();
    let (mut lo, mut hi) = (lo, hi);
    let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..iterations {
        for (x, fx) in [(x1, f1), (x2, f2)] {
            if stop(x, fx) {
                return Err((x, fx));
            }
        }
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
            break;
        }
    }
    Ok((lo, hi))
}
