//! Base curves (x(s), y(s)) with jets to the third derivative, and their arc length lambda(s)
//! measured from the first knot.

use crate::numerics::hermite::cubic_hermite;
use crate::numerics::quadrature::GAUSS_LEGENDRE_4;
use crate::surface::kernel::{Lanes, LANES};
use crate::surface::quintic::QuinticSpline;

/// A plane base curve.
#[derive(Clone, Debug, PartialEq)]
pub enum BaseCurve {
    /// x = a sin s, y = -b cos s.
    Ellipse { a: f64, b: f64 },
    /// Quintic splines x(s), y(s) through user points.
    Points(Box<(QuinticSpline, QuinticSpline)>),
}

impl BaseCurve {
    /// `(x, y)` and their first three derivatives at `s`.
    pub fn jets(&self, s: f64) -> ([f64; 4], [f64; 4]) {
        match *self {
            BaseCurve::Ellipse { a, b } => {
                let (sn, cs) = s.sin_cos();
                (
                    [a * sn, a * cs, -a * sn, -a * cs],
                    [-b * cs, b * sn, b * cs, -b * sn],
                )
            }
            BaseCurve::Points(ref xy) => (xy.0.jet(s), xy.1.jet(s)),
        }
    }

    /// [`BaseCurve::jets`] for [`LANES`](crate::surface::kernel::LANES) points, `[derivative][lane]`: every lane equals
    /// `jets` at its s to the bit.
    // Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
    #[inline(always)]
    pub fn jets_lanes(&self, s: Lanes) -> ([Lanes; 4], [Lanes; 4]) {
        match *self {
            BaseCurve::Ellipse { a, b } => {
                // libm lane by lane, as `jets` calls it.
                let sin_cos: [(f64, f64); LANES] = std::array::from_fn(|l| s[l].sin_cos());
                let sn: Lanes = std::array::from_fn(|l| sin_cos[l].0);
                let cs: Lanes = std::array::from_fn(|l| sin_cos[l].1);
                let times = |k: f64, v: Lanes| -> Lanes { std::array::from_fn(|l| k * v[l]) };
                (
                    [times(a, sn), times(a, cs), times(-a, sn), times(-a, cs)],
                    [times(-b, cs), times(b, sn), times(b, cs), times(-b, sn)],
                )
            }
            BaseCurve::Points(ref xy) => (xy.0.jet_lanes(s), xy.1.jet_lanes(s)),
        }
    }

    /// The speed alpha = |(x', y')|.
    pub fn speed(&self, s: f64) -> f64 {
        let (x, y) = self.jets(s);
        x[1].hypot(y[1])
    }
}

/// Arc length lambda(s) = integral of alpha from `start`, tabulated on a fine grid by 4-point
/// Gauss-Legendre per cell and interpolated by cubic Hermite pieces with slope alpha.
#[derive(Clone, Debug, PartialEq)]
pub struct ArcLength {
    start: f64,
    step: f64,
    inverse_step: f64,
    values: Vec<f64>,
    speeds: Vec<f64>,
}

impl ArcLength {
    /// Tabulates lambda on `[start, end]` with `cells` cells.
    pub fn new(curve: &BaseCurve, start: f64, end: f64, cells: usize) -> ArcLength {
        let cells = cells.max(1);
        let step = (end - start) / cells as f64;
        let mut values = Vec::with_capacity(cells + 1);
        let mut speeds = Vec::with_capacity(cells + 1);
        let mut total = 0.0;
        for i in 0..=cells {
            let s = start + i as f64 * step;
            values.push(total);
            speeds.push(curve.speed(s));
            let mid = s + 0.5 * step;
            let cell = GAUSS_LEGENDRE_4.cell(mid, step, |s| curve.speed(s));
            total += 0.5 * step * cell;
        }
        ArcLength {
            start,
            step,
            inverse_step: 1.0 / step,
            values,
            speeds,
        }
    }

    /// lambda(s) (the end cells are extended beyond the table).
    pub fn value(&self, s: f64) -> f64 {
        let cells = self.values.len() - 1;
        let u = (s - self.start) * self.inverse_step;
        // `as usize` truncates towards zero and saturates negative values at 0.
        let i = (u as usize).min(cells - 1);
        let t = u - i as f64;
        let (p0, p1) = (self.values[i], self.values[i + 1]);
        let (m0, m1) = (self.speeds[i] * self.step, self.speeds[i + 1] * self.step);
        cubic_hermite(p0, m0, p1, m1, t)
    }

    /// [`ArcLength::value`] for [`LANES`](crate::surface::kernel::LANES) points: each lane its own cell, the same operations.
    // Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
    #[inline(always)]
    pub fn value_lanes(&self, s: Lanes) -> Lanes {
        let cells = self.values.len() - 1;
        let u: Lanes = std::array::from_fn(|l| (s[l] - self.start) * self.inverse_step);
        let i: [usize; LANES] = std::array::from_fn(|l| (u[l] as usize).min(cells - 1));
        std::array::from_fn(|l| {
            let t = u[l] - i[l] as f64;
            let (p0, p1) = (self.values[i[l]], self.values[i[l] + 1]);
            let (m0, m1) = (
                self.speeds[i[l]] * self.step,
                self.speeds[i[l] + 1] * self.step,
            );
            cubic_hermite(p0, m0, p1, m1, t)
        })
    }
}
