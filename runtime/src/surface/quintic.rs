//! Quintic interpolating splines (C4: four continuous derivatives) for base curves through user
//! points. Each end lies on the symmetry plane, so each coordinate is given the end conditions
//! of its parity there: x is odd across the plane (x'' = x'''' = 0 at the ends), y is even
//! (y' = y''' = 0), and the mirrored curve is then C4 across the plane too.

use nalgebra::{DMatrix, DVector};

use crate::surface::kernel::{Lanes, LANES};
use crate::surface::spline::SplineError;

/// How a coordinate behaves under the mirror at the ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parity {
    /// Changes sign across the plane: the 2nd and 4th derivatives vanish at the ends.
    Odd,
    /// Unchanged across the plane: the 1st and 3rd derivatives vanish at the ends.
    Even,
}

/// A piecewise quintic through `(knots[i], values[i])`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuinticSpline {
    knots: Vec<f64>,
    /// Per piece, the coefficients of sum c_k u^k in u = (s - knots[i]) / h_i.
    pieces: Vec<[f64; 6]>,
}

/// d^j/du^j of u^k at u = 1.
fn at_one(k: usize, j: usize) -> f64 {
    if j > k {
        return 0.0;
    }
    ((k - j + 1)..=k).map(|f| f as f64).product()
}

/// d^j/du^j of u^k at u = 0.
fn at_zero(k: usize, j: usize) -> f64 {
    if k == j {
        (1..=k).map(|f| f as f64).product()
    } else {
        0.0
    }
}

impl QuinticSpline {
    /// Interpolates `values` at `knots` (strictly increasing, at least 3) with the end
    /// conditions of `parity`.
    pub fn new(
        knots: &[f64],
        values: &[f64],
        parity: Parity,
    ) -> Result<QuinticSpline, SplineError> {
        let n = knots.len();
        if n < 3 {
            return Err(SplineError::TooFewPoints(n));
        }
        crate::surface::spline::check_table(knots, values)?;
        let pieces = n - 1;
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let unknowns = 6 * pieces;
        let mut a = DMatrix::<f64>::zeros(unknowns, unknowns);
        let mut r = DVector::<f64>::zeros(unknowns);
        let mut row = 0;
        for i in 0..pieces {
            // Values at both ends of the piece.
            a[(row, 6 * i)] = 1.0;
            r[row] = values[i];
            row += 1;
            for k in 0..6 {
                a[(row, 6 * i + k)] = 1.0;
            }
            r[row] = values[i + 1];
            row += 1;
        }
        // Derivatives 1 to 4 agree at interior knots (in the left piece's scale of u).
        for i in 1..pieces {
            let ratio = h[i - 1] / h[i];
            for j in 1..=4 {
                for k in 0..6 {
                    a[(row, 6 * (i - 1) + k)] = at_one(k, j);
                    a[(row, 6 * i + k)] = -ratio.powi(j as i32) * at_zero(k, j);
                }
                row += 1;
            }
        }
        let orders = match parity {
            Parity::Odd => [2, 4],
            Parity::Even => [1, 3],
        };
        for j in orders {
            for k in 0..6 {
                a[(row, k)] = at_zero(k, j);
            }
            row += 1;
            for k in 0..6 {
                a[(row, 6 * (pieces - 1) + k)] = at_one(k, j);
            }
            row += 1;
        }
        debug_assert_eq!(row, unknowns);
        let solution = a.lu().solve(&r).ok_or(SplineError::Singular)?;
        let pieces = (0..pieces)
            .map(|i| std::array::from_fn(|k| solution[6 * i + k]))
            .collect();
        Ok(QuinticSpline {
            knots: knots.to_vec(),
            pieces,
        })
    }

    /// The value and derivatives 1 to 5 with respect to s (the end pieces extend beyond the
    /// knots).
    pub fn derivatives(&self, s: f64) -> [f64; 6] {
        let i = crate::surface::spline::interval(&self.knots, s);
        let h = self.knots[i + 1] - self.knots[i];
        let u = (s - self.knots[i]) / h;
        let c = &self.pieces[i];
        let mut out = [0.0; 6];
        let mut scale = 1.0;
        for (j, slot) in out.iter_mut().enumerate() {
            // Horner on the j-th derivative's coefficients.
            let mut acc = 0.0;
            for k in (j..6).rev() {
                acc = acc * u + c[k] * at_one(k, j);
            }
            *slot = acc * scale;
            scale /= h;
        }
        out
    }

    /// The value and derivatives 1 to 3.
    pub fn jet(&self, s: f64) -> [f64; 4] {
        let d = self.derivatives(s);
        [d[0], d[1], d[2], d[3]]
    }

    /// [`QuinticSpline::jet`] for [`LANES`] points, `[derivative][lane]`: each lane performs
    /// [`QuinticSpline::derivatives`]' operations for its s (so equals `jet` to the bit), the
    /// lanes element-wise.
    // Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
    #[inline(always)]
    pub fn jet_lanes(&self, s: Lanes) -> [Lanes; 4] {
        let knots = &self.knots;
        let i: [usize; LANES] =
            std::array::from_fn(|l| crate::surface::spline::interval(knots, s[l]));
        let h: Lanes = std::array::from_fn(|l| knots[i[l] + 1] - knots[i[l]]);
        let u: Lanes = std::array::from_fn(|l| (s[l] - knots[i[l]]) / h[l]);
        let c: [&[f64; 6]; LANES] = std::array::from_fn(|l| &self.pieces[i[l]]);
        let mut out = [[0.0; LANES]; 4];
        let mut scale = [1.0; LANES];
        for (j, slot) in out.iter_mut().enumerate() {
            let mut acc = [0.0; LANES];
            for k in (j..6).rev() {
                let factor = at_one(k, j);
                acc = std::array::from_fn(|l| acc[l] * u[l] + c[l][k] * factor);
            }
            *slot = std::array::from_fn(|l| acc[l] * scale[l]);
            scale = std::array::from_fn(|l| scale[l] / h[l]);
        }
        out
    }
}
