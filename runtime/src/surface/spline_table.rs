//! The kernel inputs that come from the parameter splines as one table: for each piece of the
//! shared knots, one row per spline-read input slot (where it goes, the coefficients of its
//! derivative, the scale), grouped by derivative order so that each order is one branch-free
//! loop of independent multiply-adds over contiguous rows.
//!
//! Each slot performs the same floating-point operations in the same order as
//! [`Spline::jet_in`] followed by the flaring scale, so the values are the same to the bit.
//!
//! [`SplineTable::fill_lanes`] does the same for [`LANES`] points at once: one knot search per
//! lane, then each row of the table for all lanes, each lane reading the row of its own piece
//! (a gather: row `j` of piece `p` sits at `p * count + j`), with the arithmetic element-wise
//! on `[f64; LANES]` so that it runs in one vector register.

use crate::surface::kernel::{Lanes, LANES};
use crate::surface::spline::{interval, Spline};

/// One input slot on one piece: the coefficients of the derivative it reads (`4 - order` of
/// them, see [`coefficients_of`]) and the scale.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row<const N: usize> {
    slot: usize,
    c: [f64; N],
    scale: f64,
}

/// The spline-read slots of a surface's inputs, all pieces in one contiguous table per order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SplineTable {
    knots: Vec<f64>,
    /// Piece after piece, the rows of each order: `counts[k]` rows per piece.
    values: Vec<Row<4>>,
    first: Vec<Row<3>>,
    second: Vec<Row<2>>,
    third: Vec<Row<1>>,
    counts: [usize; 4],
}

/// The coefficients of derivative `order` of the cubic c0 + c1 u + c2 u^2 + c3 u^3, as
/// [`Spline::jet_in`] multiplies them out: value c0 + u (c1 + u (c2 + u c3)); first derivative
/// c1 + u (2 c2 + (3 c3) u); second 2 c2 + (6 c3) u; third 6 c3.
fn coefficients_of(order: usize, [c0, c1, c2, c3]: [f64; 4]) -> [f64; 4] {
    match order {
        0 => [c0, c1, c2, c3],
        1 => [c1, 2.0 * c2, 3.0 * c3, 0.0],
        2 => [2.0 * c2, 6.0 * c3, 0.0, 0.0],
        _ => [6.0 * c3, 0.0, 0.0, 0.0],
    }
}

impl SplineTable {
    /// The table for `slots`: (input slot, spline, derivative order 0 to 3, scale). Every
    /// spline must have the knots `knots`.
    pub fn new(knots: &[f64], slots: &[(usize, &Spline, usize, f64)]) -> SplineTable {
        let mut table = SplineTable {
            knots: knots.to_vec(),
            ..SplineTable::default()
        };
        for &(_, spline, order, _) in slots {
            debug_assert_eq!(spline.knots(), knots, "the splines share their knots");
            table.counts[order.min(3)] += 1;
        }
        for piece in 0..knots.len().saturating_sub(1) {
            for &(slot, spline, order, scale) in slots {
                let c = coefficients_of(order, spline.pieces()[piece]);
                match order {
                    0 => table.values.push(Row { slot, c, scale }),
                    1 => table.first.push(Row {
                        slot,
                        c: [c[0], c[1], c[2]],
                        scale,
                    }),
                    2 => table.second.push(Row {
                        slot,
                        c: [c[0], c[1]],
                        scale,
                    }),
                    _ => table.third.push(Row {
                        slot,
                        c: [c[0]],
                        scale,
                    }),
                }
            }
        }
        table
    }

    /// Writes every spline-read slot of `out` at `s` (one knot search for all).
    #[inline]
    pub fn fill(&self, s: f64, out: &mut [f64]) {
        let piece = interval(&self.knots, s);
        let u = s - self.knots[piece];
        let rows = |k: usize| piece * self.counts[k]..(piece + 1) * self.counts[k];
        for r in &self.values[rows(0)] {
            let [c0, c1, c2, c3] = r.c;
            out[r.slot] = r.scale * (c0 + u * (c1 + u * (c2 + u * c3)));
        }
        for r in &self.first[rows(1)] {
            let [c1, d2, d3] = r.c;
            out[r.slot] = r.scale * (c1 + u * (d2 + d3 * u));
        }
        for r in &self.second[rows(2)] {
            let [d2, d3] = r.c;
            out[r.slot] = r.scale * (d2 + d3 * u);
        }
        for r in &self.third[rows(3)] {
            out[r.slot] = r.scale * r.c[0];
        }
    }
}

impl SplineTable {
    /// [`SplineTable::fill`] for [`LANES`] points, lane `l` at `s[l]`, into `out[slot][l]`:
    /// every lane's values equal `fill`'s at its s to the bit.
    // Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
    #[inline(always)]
    pub fn fill_lanes(&self, s: Lanes, out: &mut [Lanes]) {
        let piece: [usize; LANES] = std::array::from_fn(|l| interval(&self.knots, s[l]));
        let u: Lanes = std::array::from_fn(|l| s[l] - self.knots[piece[l]]);
        // Each lane's rows of order k: those of its piece.
        let n = self.counts;
        // (`std::array::from_fn` rather than `map`, which is not always inlined into the AVX2
        // copy.)
        let rows = |k: usize| -> [std::ops::Range<usize>; LANES] {
            std::array::from_fn(|l| piece[l] * n[k]..(piece[l] + 1) * n[k])
        };
        // Every piece has the same slots in the same order with the same scales (see `new`):
        // those of piece 0, one for all lanes; only the coefficients are gathered.
        let values: [&[Row<4>]; LANES] = {
            let rows = rows(0);
            std::array::from_fn(|l| &self.values[rows[l].clone()])
        };
        for (j, row) in self.values[..n[0]].iter().enumerate() {
            let c: [[f64; 4]; LANES] = std::array::from_fn(|l| values[l][j].c);
            out[row.slot] = std::array::from_fn(|l| {
                let [c0, c1, c2, c3] = c[l];
                row.scale * (c0 + u[l] * (c1 + u[l] * (c2 + u[l] * c3)))
            });
        }
        let first: [&[Row<3>]; LANES] = {
            let rows = rows(1);
            std::array::from_fn(|l| &self.first[rows[l].clone()])
        };
        for (j, row) in self.first[..n[1]].iter().enumerate() {
            let c: [[f64; 3]; LANES] = std::array::from_fn(|l| first[l][j].c);
            out[row.slot] = std::array::from_fn(|l| {
                let [c1, d2, d3] = c[l];
                row.scale * (c1 + u[l] * (d2 + d3 * u[l]))
            });
        }
        let second: [&[Row<2>]; LANES] = {
            let rows = rows(2);
            std::array::from_fn(|l| &self.second[rows[l].clone()])
        };
        for (j, row) in self.second[..n[2]].iter().enumerate() {
            let c: [[f64; 2]; LANES] = std::array::from_fn(|l| second[l][j].c);
            out[row.slot] = std::array::from_fn(|l| {
                let [d2, d3] = c[l];
                row.scale * (d2 + d3 * u[l])
            });
        }
        let third: [&[Row<1>]; LANES] = {
            let rows = rows(3);
            std::array::from_fn(|l| &self.third[rows[l].clone()])
        };
        for (j, row) in self.third[..n[3]].iter().enumerate() {
            out[row.slot] = std::array::from_fn(|l| row.scale * third[l][j].c[0]);
        }
    }
}
