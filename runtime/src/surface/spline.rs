//! Cubic interpolating splines with value and first to third derivatives, under the three end
//! conditions a model config may ask for.

use nalgebra::{DMatrix, DVector};
use serde::Deserialize;

use crate::surface::kernel::{Lanes, LANES};

/// How a spline ends at the first and last knots.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum EndCondition {
    /// Zero slope at both ends (the default: both ends lie on the symmetry plane).
    #[default]
    Clamped,
    /// Third derivative continuous across the second and second-to-last knots.
    NotAKnot,
    /// Zero second derivative at both ends.
    Natural,
}

/// Why a spline cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SplineError {
    #[error("needs at least 2 knots, found {0}")]
    TooFewKnots(usize),
    #[error("has {knots} knots but {values} values")]
    Lengths { knots: usize, values: usize },
    #[error(
        "knots must increase strictly, but knot {index} ({value}) does not exceed the one before"
    )]
    NotIncreasing { index: usize, value: f64 },
    #[error("value {index} is not a finite number")]
    NotFinite { index: usize },
    #[error("a curve through points needs at least 3 of them, found {0}")]
    TooFewPoints(usize),
    #[error("the interpolation equations are singular")]
    Singular,
}

/// A C2 piecewise cubic through `(knots[i], values[i])`, stored by its second derivatives at
/// the knots. Outside the knots the end pieces are extended.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    knots: Vec<f64>,
    values: Vec<f64>,
    moments: Vec<f64>,
    /// Per piece i, the cubic c0 + c1 u + c2 u^2 + c3 u^3 in u = s - knots[i] (no divisions
    /// when evaluated).
    pieces: Vec<[f64; 4]>,
}

impl Spline {
    /// Interpolates `values` at `knots` under `end`.
    pub fn new(knots: &[f64], values: &[f64], end: EndCondition) -> Result<Spline, SplineError> {
        let n = knots.len();
        if n < 2 {
            return Err(SplineError::TooFewKnots(n));
        }
        check_table(knots, values)?;
        let moments = moments(knots, values, end);
        let pieces = (0..n - 1)
            .map(|i| {
                let h = knots[i + 1] - knots[i];
                let (y0, y1, m0, m1) = (values[i], values[i + 1], moments[i], moments[i + 1]);
                [
                    y0,
                    (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0,
                    0.5 * m0,
                    (m1 - m0) / (6.0 * h),
                ]
            })
            .collect();
        Ok(Spline {
            knots: knots.to_vec(),
            values: values.to_vec(),
            moments,
            pieces,
        })
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The cubic of each piece, (c0, c1, c2, c3) in u = s - knots[i].
    pub fn pieces(&self) -> &[[f64; 4]] {
        &self.pieces
    }

    /// Value and derivatives 1 to 3 at `s`.
    pub fn jet(&self, s: f64) -> [f64; 4] {
        self.jet_in(interval_counted(&self.knots, s), s)
    }

    /// [`Spline::jet`] on a known piece (`interval(knots, s)`), for splines sharing their knots.
    pub fn jet_in(&self, i: usize, s: f64) -> [f64; 4] {
        let [c0, c1, c2, c3] = self.pieces[i];
        let u = s - self.knots[i];
        [
            c0 + u * (c1 + u * (c2 + u * c3)),
            c1 + u * (2.0 * c2 + 3.0 * c3 * u),
            2.0 * c2 + 6.0 * c3 * u,
            6.0 * c3,
        ]
    }

    /// The value at `s`.
    pub fn value(&self, s: f64) -> f64 {
        self.jet(s)[0]
    }
}

/// Checks an interpolation table: one value per knot, all finite, knots strictly increasing.
pub fn check_table(knots: &[f64], values: &[f64]) -> Result<(), SplineError> {
    let n = knots.len();
    if values.len() != n {
        return Err(SplineError::Lengths {
            knots: n,
            values: values.len(),
        });
    }
    for (i, v) in knots.iter().chain(values).enumerate() {
        if !v.is_finite() {
            return Err(SplineError::NotFinite { index: i % n });
        }
    }
    for i in 1..n {
        if knots[i] <= knots[i - 1] {
            return Err(SplineError::NotIncreasing {
                index: i,
                value: knots[i],
            });
        }
    }
    Ok(())
}

/// [`interval`] for [`LANES`] points without a branch: for
/// increasing knots (as [`Spline`] checks them) `partition_point(k <= s)` is the number of
/// knots at or below s, so the piece is the number of interior knots at or below s (0 below
/// the second knot and for NaN, the last piece from the last interior knot on): the same
/// piece as `interval`'s (tested). One compare of all lanes per interior knot, cheaper than
/// a binary search a lane over the few knots of a surface's parameters.
// Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
#[inline(always)]
pub fn intervals_lanes(knots: &[f64], s: Lanes) -> [usize; LANES] {
    let interior = &knots[1..knots.len() - 1];
    let mut piece = [0usize; LANES];
    for &k in interior {
        for (p, &s) in piece.iter_mut().zip(&s) {
            *p += usize::from(k <= s);
        }
    }
    piece
}

/// [`interval`] by [`intervals_lanes`]'s count for up to [`COUNTED_KNOTS`] knots (one compare
/// and add per interior knot, no branch to mispredict), by `interval`'s binary search beyond:
/// the same piece either way (tested).
#[inline]
pub fn interval_counted(knots: &[f64], s: f64) -> usize {
    if knots.len() > COUNTED_KNOTS {
        return interval(knots, s);
    }
    let interior = &knots[1..knots.len() - 1];
    interior.iter().map(|&k| usize::from(k <= s)).sum()
}

/// Up to this many knots [`interval_counted`] counts rather than searches.
pub const COUNTED_KNOTS: usize = 16;

/// The piece of `knots` that holds `s` (the end pieces extend beyond the knots).
pub fn interval(knots: &[f64], s: f64) -> usize {
    let n = knots.len();
    match knots.partition_point(|&k| k <= s) {
        0 => 0,
        p if p >= n => n - 2,
        p => p - 1,
    }
}

/// Second derivatives at the knots, from the continuity of the first derivative and the end
/// conditions. The system is small (one row per knot): a dense LU solve is plenty.
fn moments(x: &[f64], y: &[f64], end: EndCondition) -> Vec<f64> {
    let n = x.len();
    if n == 2 {
        // One piece: clamped ends make it a cubic with zero end slopes, else a straight line.
        let h = x[1] - x[0];
        let d = (y[1] - y[0]) / h;
        return match end {
            EndCondition::Clamped => vec![6.0 * d / h, -6.0 * d / h],
            _ => vec![0.0, 0.0],
        };
    }
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut r = DVector::<f64>::zeros(n);
    for i in 1..n - 1 {
        a[(i, i - 1)] = h[i - 1];
        a[(i, i)] = 2.0 * (h[i - 1] + h[i]);
        a[(i, i + 1)] = h[i];
        r[i] = 6.0 * (slope[i] - slope[i - 1]);
    }
    match end {
        EndCondition::Clamped => {
            a[(0, 0)] = 2.0 * h[0];
            a[(0, 1)] = h[0];
            r[0] = 6.0 * slope[0];
            a[(n - 1, n - 2)] = h[n - 2];
            a[(n - 1, n - 1)] = 2.0 * h[n - 2];
            r[n - 1] = -6.0 * slope[n - 2];
        }
        EndCondition::Natural => {
            a[(0, 0)] = 1.0;
            a[(n - 1, n - 1)] = 1.0;
        }
        EndCondition::NotAKnot if n == 3 => {
            // The unique parabola: equal second derivatives everywhere.
            a[(0, 0)] = 1.0;
            a[(0, 1)] = -1.0;
            a[(n - 1, n - 2)] = -1.0;
            a[(n - 1, n - 1)] = 1.0;
        }
        EndCondition::NotAKnot => {
            a[(0, 0)] = h[1];
            a[(0, 1)] = -(h[0] + h[1]);
            a[(0, 2)] = h[0];
            a[(n - 1, n - 3)] = h[n - 2];
            a[(n - 1, n - 2)] = -(h[n - 3] + h[n - 2]);
            a[(n - 1, n - 1)] = h[n - 3];
        }
    }
    let m = a
        .lu()
        .solve(&r)
        .expect("spline systems with increasing knots are regular");
    m.iter().copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The count of interior knots gives `interval`'s binary-search piece at the knots, just
    /// beside them, between them, at and beyond the ends, at the infinities and NaN, in every
    /// lane, for knot tables of 2 to 6 knots.
    #[test]
    fn intervals_lanes_finds_the_pieces_interval_finds() {
        for n in (2..=6).chain([COUNTED_KNOTS, COUNTED_KNOTS + 1, 40]) {
            let knots: Vec<f64> = (0..n).map(|i| -0.3 + 0.7 * (i as f64).powf(1.3)).collect();
            let mut s = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -0.0,
                0.0,
                -1e300,
            ];
            for &k in &knots {
                s.extend([k, k.next_down(), k.next_up(), k - 0.1, k + 0.1]);
            }
            let mut checked = 0;
            for &a in &s {
                for (position, &b) in s.iter().cycle().skip(checked % 7).take(LANES).enumerate() {
                    let mut lanes: Lanes = [b, a, 0.25, f64::NAN, -0.0, 1.7, b, 1e300];
                    lanes[position] = a;
                    let found = intervals_lanes(&knots, lanes);
                    for (l, &s) in lanes.iter().enumerate() {
                        assert_eq!(
                            found[l],
                            interval(&knots, s),
                            "{n} knots, lane {l}, s = {s:e}"
                        );
                        assert_eq!(
                            interval_counted(&knots, s),
                            interval(&knots, s),
                            "{n} knots, s = {s:e}, counted"
                        );
                        assert!(found[l] + 1 < n, "a piece of {n} knots");
                    }
                    checked += 1;
                }
            }
            assert!(checked >= 4 * 16, "{checked} cases");
        }
        // By hand: pieces [0, 1) and [1, 2] of the knots 0, 1, 2, extended beyond the ends.
        let knots = [0.0, 1.0, 2.0];
        assert_eq!(
            intervals_lanes(&knots, [-1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0, f64::NAN]),
            [0, 0, 0, 1, 1, 1, 1, 0]
        );
    }
}
