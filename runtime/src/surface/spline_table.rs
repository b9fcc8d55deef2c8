//! The kernel inputs that come from the parameter splines as one table: for each piece of the
//! shared knots, the polynomial coefficients of every spline-read input slot, stored so that
//! consecutive slots of the same derivative order are evaluated by one loop over contiguous
//! arrays (which the compiler vectorises) and stored contiguously.
//!
//! Each slot performs the same floating-point operations in the same order as
//! [`Spline::jet_in`] followed by the flaring scale, so the values are the same to the bit.

use crate::surface::spline::{interval, Spline};

/// A run of consecutive input slots that read the same derivative order.
#[derive(Clone, Debug, PartialEq)]
struct Run {
    /// The first slot of the run in the kernels' inputs.
    first_slot: usize,
    len: usize,
    /// The derivative order 0 to 3.
    order: usize,
    /// Where the run's coefficients start within a piece's row (`4 - order` arrays of `len`).
    offset: usize,
    /// Where the run's scales start in [`SplineTable::scales`].
    scale_offset: usize,
}

/// The spline-read slots of a surface's inputs, all pieces in one contiguous table.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SplineTable {
    knots: Vec<f64>,
    runs: Vec<Run>,
    /// Per piece, `stride` coefficients: for each run, its `4 - order` coefficient arrays.
    coefficients: Vec<f64>,
    stride: usize,
    /// The scale of each slot, run after run.
    scales: Vec<f64>,
}

/// The coefficients of derivative `order` of the cubic c0 + c1 u + c2 u^2 + c3 u^3, as
/// [`Spline::jet_in`] multiplies them out: value c0 + u (c1 + u (c2 + u c3)); first derivative
/// c1 + u (2 c2 + (3 c3) u); second 2 c2 + (6 c3) u; third 6 c3.
fn coefficients_of(order: usize, [c0, c1, c2, c3]: [f64; 4]) -> Vec<f64> {
    match order {
        0 => vec![c0, c1, c2, c3],
        1 => vec![c1, 2.0 * c2, 3.0 * c3],
        2 => vec![2.0 * c2, 6.0 * c3],
        _ => vec![6.0 * c3],
    }
}

impl SplineTable {
    /// The table for `slots`: (input slot, spline, derivative order 0 to 3, scale), slots
    /// increasing. Every spline must have the knots `knots`.
    pub fn new(knots: &[f64], slots: &[(usize, &Spline, usize, f64)]) -> SplineTable {
        let mut runs: Vec<Run> = Vec::new();
        let mut scales = Vec::with_capacity(slots.len());
        let mut offset = 0;
        for &(slot, spline, order, scale) in slots {
            debug_assert_eq!(spline.knots(), knots, "the splines share their knots");
            scales.push(scale);
            match runs.last_mut() {
                Some(run) if run.order == order && run.first_slot + run.len == slot => {
                    run.len += 1;
                    offset += 4 - order;
                }
                _ => {
                    runs.push(Run {
                        first_slot: slot,
                        len: 1,
                        order,
                        offset,
                        scale_offset: scales.len() - 1,
                    });
                    offset += 4 - order;
                }
            }
        }
        let stride = offset;
        let pieces = knots.len().saturating_sub(1);
        let mut coefficients = Vec::with_capacity(pieces * stride);
        for piece in 0..pieces {
            for run in &runs {
                let members = &slots[run.scale_offset..run.scale_offset + run.len];
                let per_slot: Vec<Vec<f64>> = members
                    .iter()
                    .map(|&(_, spline, order, _)| coefficients_of(order, spline.pieces()[piece]))
                    .collect();
                // Array by array: coefficient a of every slot of the run, then a + 1.
                for a in 0..4 - run.order {
                    coefficients.extend(per_slot.iter().map(|c| c[a]));
                }
            }
        }
        SplineTable {
            knots: knots.to_vec(),
            runs,
            coefficients,
            stride,
            scales,
        }
    }

    /// Writes every spline-read slot of `out` at `s` (one knot search for all).
    #[inline]
    pub fn fill(&self, s: f64, out: &mut [f64]) {
        if self.runs.is_empty() {
            return;
        }
        let piece = interval(&self.knots, s);
        let u = s - self.knots[piece];
        let row = &self.coefficients[piece * self.stride..(piece + 1) * self.stride];
        for run in &self.runs {
            let len = run.len;
            let out = &mut out[run.first_slot..run.first_slot + len];
            let scales = &self.scales[run.scale_offset..run.scale_offset + len];
            let c = &row[run.offset..run.offset + len * (4 - run.order)];
            match run.order {
                0 => {
                    let (c0, rest) = c.split_at(len);
                    let (c1, rest) = rest.split_at(len);
                    let (c2, c3) = rest.split_at(len);
                    for j in 0..len {
                        out[j] = scales[j] * (c0[j] + u * (c1[j] + u * (c2[j] + u * c3[j])));
                    }
                }
                1 => {
                    let (c1, rest) = c.split_at(len);
                    let (d2, d3) = rest.split_at(len);
                    for j in 0..len {
                        out[j] = scales[j] * (c1[j] + u * (d2[j] + d3[j] * u));
                    }
                }
                2 => {
                    let (d2, d3) = c.split_at(len);
                    for j in 0..len {
                        out[j] = scales[j] * (d2[j] + d3[j] * u);
                    }
                }
                _ => {
                    for j in 0..len {
                        out[j] = scales[j] * c[j];
                    }
                }
            }
        }
    }
}
