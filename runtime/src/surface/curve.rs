//! Base curves (x(s), y(s)) with jets to the third derivative, and their arc length lambda(s)
//! measured from the first knot.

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

const GAUSS_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GAUSS_W: [f64; 4] = [
    0.347_854_845_137_453_85,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_85,
];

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
            let cell: f64 = GAUSS_X
                .iter()
                .zip(GAUSS_W)
                .map(|(x, w)| w * curve.speed(mid + 0.5 * step * x))
                .sum();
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
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * m1
    }
}
