//! Sine and cosine of several arguments at once, lane by lane, for the emitted kernels: one
//! call in place of a libm call per argument, which keeps the kernel's registers live (a libm call
//! spills every vector register) and lets the compiler run the lanes side by side.
//!
//! This file is compiled twice: as a module of the code generator (where its tests live) and,
//! verbatim, as a private module of every generated file that calls it (see `emit.rs`), so that
//! generated code stays self-contained.
//!
//! Method: fdlibm's (Sun Microsystems, 1993): the argument is reduced by the nearest multiple
//! n pi/2, with pi/2 split in three parts of at most 33 bits (so n * part is exact for
//! |n| < 2^20) and a fourth for the rest, so that the remainder is right to the last place
//! even beside a multiple of pi/2; the sine and cosine of the remainder |r| <= pi/4 come from
//! fdlibm's minimax polynomials `__kernel_sin` and `__kernel_cos` (without their correction
//! for the remainder's own rounding); the quadrant n mod 4 swaps and negates them. Below
//! |x| = 1e5 the result is within 2 units in the last place of libm's (tested); a lane beyond
//! that, infinite or NaN is libm's own answer, and the other lanes do not depend on it.

/// pi/2 in four parts: fdlibm's `pio2_1`, `pio2_2`, `pio2_3` (at most 33 significant bits)
/// and `pio2_3t`, the rest.
const PIO2: [f64; 4] = [
    1.5707963267341256,
    6.077100506303966e-11,
    2.0222662487111665e-21,
    8.4784276603689e-32,
];
/// `__kernel_sin`'s coefficients of r^3, r^5, ..., r^13.
const SIN: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
/// `__kernel_cos`'s coefficients of r^4, r^6, ..., r^14.
const COS: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];
/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer (ties to even)
/// and leaves that integer in the low bits of the sum.
const ROUND: f64 = 6755399441055744.0;
/// Beyond this the reduction loses accuracy (n * part is no longer exact); libm takes over.
const LIMIT: f64 = 1.0e5;

/// `(sin x, cos x)` for every lane of `x`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // One loop body per lane, two arrays written.
pub fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    if !x.iter().all(|v| v.abs() < LIMIT) {
        return sin_cos_mixed(x);
    }
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for i in 0..N {
        (sin[i], cos[i]) = reduced(x[i]);
    }
    (sin, cos)
}

/// Some lane is beyond [`LIMIT`], infinite or NaN: those lanes are libm's, the others as
/// always (so that no lane depends on another).
#[cold]
#[inline(never)]
fn sin_cos_mixed<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for i in 0..N {
        (sin[i], cos[i]) = if x[i].abs() < LIMIT {
            reduced(x[i])
        } else {
            x[i].sin_cos()
        };
    }
    (sin, cos)
}

/// `(sin x, cos x)` for |x| < [`LIMIT`].
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    // sin is odd and cos even: reduce |x| and give the sine x's sign at the end, which
    // also keeps sin(-0) = -0.
    let ax = x.abs();
    let t = ax * std::f64::consts::FRAC_2_PI + ROUND;
    let n = t - ROUND;
    let r = (((ax - n * PIO2[0]) - n * PIO2[1]) - n * PIO2[2]) - n * PIO2[3];
    let z = r * r;
    let w = z * z;
    let ps = SIN[1] + z * (SIN[2] + z * SIN[3]) + z * w * (SIN[4] + z * SIN[5]);
    let s = r + r * z * (SIN[0] + z * ps);
    let pc =
        z * (COS[0] + z * (COS[1] + z * COS[2])) + w * w * (COS[3] + z * (COS[4] + z * COS[5]));
    let half = 0.5 * z;
    let one_minus = 1.0 - half;
    let c = one_minus + (((1.0 - one_minus) - half) + z * pc);
    // Quadrant q = n mod 4 (the low bits of t): odd q swaps sine and cosine, q = 2, 3
    // negate the sine and q = 1, 2 the cosine.
    let q = t.to_bits();
    let (a, b) = if q & 1 == 1 { (c, s) } else { (s, c) };
    let sign_of_x = x.to_bits() & (1 << 63);
    (
        f64::from_bits(a.to_bits() ^ ((q & 2) << 62) ^ sign_of_x),
        f64::from_bits(b.to_bits() ^ ((q.wrapping_add(1) & 2) << 62)),
    )
}
