//! Base curves (x(s), y(s)) with jets to the third derivative, and their arc length lambda(s)
//! measured from the first knot.

use crate::numerics::hermite::cubic_hermite;
use crate::numerics::quadrature::GAUSS_LEGENDRE_4;
use crate::surface::kernel::{Lanes, LANES};
use crate::surface::quintic::QuinticSpline;
use peristome_math::sincos::{self, SinCos};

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
                // The generated kernels' fdlibm-style sine and cosine (within 2 ulp of libm's,
                // whose `sin_cos` costs about 21 ns a point), as `jets_lanes` computes them for
                // all lanes at once, a register of four or two at a time: every implementation
                // gives the same bits.
                let ([sn], [cs]) = sincos::sin_cos([s]);
                (
                    [a * sn, a * cs, -a * sn, -a * cs],
                    [-b * cs, b * sn, b * cs, -b * sn],
                )
            }
            BaseCurve::Points(ref xy) => (xy.0.jet(s), xy.1.jet(s)),
        }
    }

    /// [`BaseCurve::jets`] for [`LANES`](crate::surface::kernel::LANES) points,
    /// `[derivative][lane]`, the ellipse's sines and cosines from `sincos` (any implementation:
    /// the same bits): every lane equals `jets` at its s to the bit.
    // Inlined into each instruction set's copy of `Surface::fill_varying_lanes`.
    #[inline(always)]
    pub fn jets_lanes<L: SinCos>(&self, s: Lanes, sincos: L) -> ([Lanes; 4], [Lanes; 4]) {
        match *self {
            BaseCurve::Ellipse { a, b } => {
                let (sn, cs) = sincos.sin_cos(s);
                let times = |k: f64, v: Lanes| -> Lanes { std::array::from_fn(|l| k * v[l]) };
                (
                    [times(a, sn), times(a, cs), times(-a, sn), times(-a, cs)],
                    [times(-b, cs), times(b, sn), times(b, cs), times(-b, sn)],
                )
            }
            BaseCurve::Points(ref xy) => (xy.0.jet_lanes(s), xy.1.jet_lanes(s)),
        }
    }

    /// For the ellipse, each of the 8 values of [`BaseCurve::jets`] (x and its 3 derivatives,
    /// then y's) as a factor times the sine or the cosine of s: `jets` computes value `i` as
    /// `factor * sin s` or `factor * cos s` with the `(Trig, factor)` of entry `i`, so a filler
    /// multiplies straight into its slot (the same bits, tested). None for other curves.
    pub fn ellipse_terms(&self) -> Option<[(Trig, f64); 8]> {
        match *self {
            BaseCurve::Ellipse { a, b } => Some([
                (Trig::Sin, a),
                (Trig::Cos, a),
                (Trig::Sin, -a),
                (Trig::Cos, -a),
                (Trig::Cos, -b),
                (Trig::Sin, b),
                (Trig::Cos, b),
                (Trig::Sin, -b),
            ]),
            BaseCurve::Points(_) => None,
        }
    }

    /// The speed alpha = |(x', y')|.
    pub fn speed(&self, s: f64) -> f64 {
        let (x, y) = self.jets(s);
        x[1].hypot(y[1])
    }
}

/// Which of sine and cosine a value of the ellipse's jets multiplies (see
/// [`BaseCurve::ellipse_terms`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trig {
    Sin,
    Cos,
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
        use rayon::prelude::*;
        let cells = cells.max(1);
        let step = (end - start) / cells as f64;
        // Each cell's speed and integral on its own (in parallel), then summed in order.
        // (The last value is lambda(end): the cell past it is not integrated.)
        let (speeds, integrals): (Vec<f64>, Vec<f64>) = (0..cells + 1)
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let s = start + i as f64 * step;
                let mid = s + 0.5 * step;
                let integral = if i < cells {
                    0.5 * step * GAUSS_LEGENDRE_4.cell(mid, step, |s| curve.speed(s))
                } else {
                    0.0
                };
                (curve.speed(s), integral)
            })
            .unzip();
        let mut values = Vec::with_capacity(cells + 1);
        let mut total = 0.0;
        for integral in integrals {
            values.push(total);
            total += integral;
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
        assert_eq!(self.speeds.len(), self.values.len(), "a speed per value");
        let mut lambda = [0.0; LANES];
        // (A loop over the lanes rather than `std::array::from_fn`, whose closure here was not
        // inlined into the AVX2 copy: one call a lane, each with its bounds checks.)
        for (lambda, &s) in lambda.iter_mut().zip(&s) {
            let u = (s - self.start) * self.inverse_step;
            let i = (u as usize).min(cells - 1);
            let t = u - i as f64;
            // SAFETY: i + 1 <= cells = values.len() - 1, and speeds has as many (checked above).
            let (p0, p1, v0, v1) = unsafe {
                (
                    *self.values.get_unchecked(i),
                    *self.values.get_unchecked(i + 1),
                    *self.speeds.get_unchecked(i),
                    *self.speeds.get_unchecked(i + 1),
                )
            };
            let (m0, m1) = (v0 * self.step, v1 * self.step);
            *lambda = cubic_hermite(p0, m0, p1, m1, t);
        }
        lambda
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::quintic::Parity;

    type Jets = ([Lanes; 4], [Lanes; 4]);

    /// Units in the last place between `a` and `b` (along the doubles in order).
    fn ulps(a: f64, b: f64) -> u64 {
        let ordered = |x: f64| {
            let bits = x.to_bits() as i64;
            if bits < 0 {
                i64::MIN - bits
            } else {
                bits
            }
        };
        ordered(a).abs_diff(ordered(b))
    }

    #[test]
    fn the_ellipse_jets_are_within_a_few_ulp_of_libms_sine_and_cosine() {
        let (a, b) = (1.0, 1.5);
        let curve = BaseCurve::Ellipse { a, b };
        let mut worst = 0;
        for i in -200..=1200 {
            let s = std::f64::consts::PI * f64::from(i) / 1000.0 + 1e-3 * f64::from(i % 7);
            // The independent route: libm's sine and cosine, the curve's formulas.
            let (sn, cs) = s.sin_cos();
            let expected = (
                [a * sn, a * cs, -a * sn, -a * cs],
                [-b * cs, b * sn, b * cs, -b * sn],
            );
            let (x, y) = curve.jets(s);
            for (got, want) in x.iter().chain(&y).zip(expected.0.iter().chain(&expected.1)) {
                worst = worst.max(ulps(*got, *want));
                assert!(
                    ulps(*got, *want) <= 3,
                    "at s = {s}: {got:e} against libm's {want:e}"
                );
            }
        }
        // Beyond the reduction's range, and NaN: libm's own answer.
        for s in [1e6, -3e7, f64::INFINITY, f64::NAN] {
            let (x, _) = curve.jets(s);
            assert_eq!(x[0].to_bits(), (a * s.sin()).to_bits(), "at s = {s}");
        }
        assert!(worst <= 3, "{worst} ulp");
    }

    /// `ellipse_terms` against `jets` and `jets_lanes` bit for bit, at ordinary s, at the
    /// signed zeros (where a product's sign shows), beyond the reduction's range, at the
    /// infinities and NaN; and None for a curve through points.
    #[test]
    fn the_ellipse_terms_give_the_jets_bits() {
        let curve = BaseCurve::Ellipse { a: 0.7, b: 1.3 };
        let terms = curve.ellipse_terms().expect("an ellipse");
        let mut s: Vec<f64> = (-300..=1300).map(|i| 0.0031 * f64::from(i)).collect();
        s.extend([
            0.0,
            -0.0,
            1e6,
            -3e7,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
        for &s in &s {
            let (x, y) = curve.jets(s);
            let (sn, cs) = (s.sin(), s.cos());
            let ([fsn], [fcs]) = sincos::sin_cos([s]);
            // The independent route, up to libm's last bits: the curve's formulas.
            let formulas = [
                0.7 * sn,
                0.7 * cs,
                -0.7 * sn,
                -0.7 * cs,
                -1.3 * cs,
                1.3 * sn,
                1.3 * cs,
                -1.3 * sn,
            ];
            let lanes = curve.jets_lanes([s; LANES], sincos::Portable);
            for (i, (&(trig, factor), jet)) in terms.iter().zip(x.iter().chain(&y)).enumerate() {
                let trig = match trig {
                    Trig::Sin => fsn,
                    Trig::Cos => fcs,
                };
                assert_eq!(
                    (factor * trig).to_bits(),
                    jet.to_bits(),
                    "value {i} at s = {s}"
                );
                let lane = if i < 4 {
                    lanes.0[i][0]
                } else {
                    lanes.1[i - 4][0]
                };
                assert_eq!(lane.to_bits(), jet.to_bits(), "lane value {i} at s = {s}");
                if s.is_finite() {
                    assert!(ulps(*jet, formulas[i]) <= 3, "value {i} at s = {s}");
                } else {
                    assert!(jet.is_nan() && formulas[i].is_nan(), "value {i} at s = {s}");
                }
            }
        }
        let points = BaseCurve::Points(Box::new((
            QuinticSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], Parity::Odd).unwrap(),
            QuinticSpline::new(&[0.0, 1.0, 2.0], &[1.0, 0.0, 1.0], Parity::Even).unwrap(),
        )));
        assert_eq!(points.ellipse_terms(), None);
    }

    #[test]
    fn the_ellipse_jets_in_lanes_equal_the_scalar_jets_to_the_bit() {
        let curve = BaseCurve::Ellipse { a: 0.7, b: 1.3 };
        for i in 0..500 {
            let s: Lanes = std::array::from_fn(|l| -1.0 + 0.0131 * f64::from(i) + 1.7 * l as f64);
            let mut implementations = vec![curve.jets_lanes(s, sincos::Portable)];
            #[cfg(target_arch = "x86_64")]
            {
                implementations.push(curve.jets_lanes(s, sincos::Sse2));
                if let Some(avx2) = sincos::Avx2::new() {
                    /// # Safety
                    /// The CPU must run AVX2.
                    #[target_feature(enable = "avx2")]
                    unsafe fn in_avx2(curve: &BaseCurve, s: Lanes, avx2: sincos::Avx2) -> Jets {
                        curve.jets_lanes(s, avx2)
                    }
                    // SAFETY: `Avx2::new` found AVX2.
                    implementations.push(unsafe { in_avx2(&curve, s, avx2) });
                }
            }
            for (x, y) in implementations {
                for (lane, &s) in s.iter().enumerate() {
                    let (sx, sy) = curve.jets(s);
                    for k in 0..4 {
                        assert_eq!(x[k][lane].to_bits(), sx[k].to_bits(), "x{k} at {s}");
                        assert_eq!(y[k][lane].to_bits(), sy[k].to_bits(), "y{k} at {s}");
                    }
                }
            }
        }
    }
}
