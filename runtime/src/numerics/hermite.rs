//! The cubic Hermite interpolant on a unit cell: the value at t in [0, 1] from the values p0,
//! p1 and the slopes m0, m1 (per unit of t) at the cell's ends.

/// p(t) = h00 p0 + h10 m0 + h01 p1 + h11 m1 with the Hermite basis h00 = 2t^3 - 3t^2 + 1,
/// h10 = t^3 - 2t^2 + t, h01 = -2t^3 + 3t^2, h11 = t^3 - t^2.
#[inline]
pub fn cubic_hermite(p0: f64, m0: f64, p1: f64, m1: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * m1
}
