//! Sine and cosine of several arguments at once, for the emitted kernels: one call in place of
//! a libm call per argument, which keeps the kernel's registers live (a libm call spills every
//! vector register), lane by lane on any target or four lanes to a register with AVX2.
//!
//! This file is compiled twice: as a module of the code generator (where its tests live) and,
//! verbatim, as a module of every generated file (see `emit.rs`), so that generated code stays
//! self-contained. A kernel is generic over [`SinCos`]; the caller picks the implementation.
//!
//! Method: fdlibm's (Sun Microsystems, 1993): the argument is reduced by the nearest multiple
//! n pi/2, with pi/2 split in three parts of at most 33 bits (so n * part is exact for
//! |n| < 2^20) and a fourth for the rest, so that the remainder is right to the last place
//! even beside a multiple of pi/2; the sine and cosine of the remainder |r| <= pi/4 come from
//! fdlibm's minimax polynomials `__kernel_sin` and `__kernel_cos` (without their correction
//! for the remainder's own rounding); the quadrant n mod 4 swaps and negates them. Below
//! |x| = 1e5 the result is within 2 units in the last place of libm's (tested); a lane beyond
//! that, infinite or NaN is libm's own answer, and the other lanes do not depend on it. Every
//! implementation performs the same operations in the same order (no fused multiply-add), so
//! they agree to the bit (tested).

/// How a kernel computes a batch of sines and cosines.
pub trait SinCos: Copy {
    /// `(sin x, cos x)` for every lane of `x`.
    fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]);
}

/// Lane by lane, on any target.
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

impl SinCos for Portable {
    #[inline(always)]
    fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        sin_cos(x)
    }
}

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

/// `(sin x, cos x)` for every lane of `x`, lane by lane (what [`Portable`] computes).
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

/// Four lanes to a 256-bit register; a value of this type is proof that the CPU runs AVX2.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// `Some` if this CPU runs AVX2.
    pub fn new() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
    }

    /// # Safety
    /// The CPU must run AVX2 (for instance: the caller is compiled for it and only called
    /// where it runs).
    #[inline(always)]
    pub unsafe fn new_unchecked() -> Avx2 {
        Avx2(())
    }
}

#[cfg(target_arch = "x86_64")]
impl SinCos for Avx2 {
    #[inline(always)]
    fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for start in (0..N).step_by(4) {
            let n = (N - start).min(4);
            let mut four = [0.0; 4];
            four[..n].copy_from_slice(&x[start..start + n]);
            // SAFETY: `self` exists only where the CPU runs AVX2.
            let (s, c) = unsafe { avx2::sin_cos(four) };
            sin[start..start + n].copy_from_slice(&s[..n]);
            cos[start..start + n].copy_from_slice(&c[..n]);
        }
        (sin, cos)
    }
}

/// [`reduced`] for four lanes at once, operation for operation.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{COS, LIMIT, PIO2, ROUND, SIN};
    use std::arch::x86_64::*;

    /// `(sin x, cos x)` for four lanes; a lane beyond [`LIMIT`], infinite or NaN sends the
    /// four to [`mixed`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn sin_cos(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        let k = _mm256_set1_pd;
        let add = |a, b| _mm256_add_pd(a, b);
        let sub = |a, b| _mm256_sub_pd(a, b);
        let mul = |a, b| _mm256_mul_pd(a, b);
        // Lanes from registers, not from memory: a load would stall on the stores filling it.
        let x = _mm256_set_pd(x[3], x[2], x[1], x[0]);
        let sign_bit = k(-0.0);
        let ax = _mm256_andnot_pd(sign_bit, x);
        // Checked after the lanes are computed: the cold call's argument then stays in a
        // register until that call.
        let inside = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(ax, k(LIMIT))) == 0b1111;
        let t = add(mul(ax, k(std::f64::consts::FRAC_2_PI)), k(ROUND));
        let n = sub(t, k(ROUND));
        let r = sub(
            sub(
                sub(sub(ax, mul(n, k(PIO2[0]))), mul(n, k(PIO2[1]))),
                mul(n, k(PIO2[2])),
            ),
            mul(n, k(PIO2[3])),
        );
        let z = mul(r, r);
        let w = mul(z, z);
        let ps = add(
            add(k(SIN[1]), mul(z, add(k(SIN[2]), mul(z, k(SIN[3]))))),
            mul(mul(z, w), add(k(SIN[4]), mul(z, k(SIN[5])))),
        );
        let s = add(r, mul(mul(r, z), add(k(SIN[0]), mul(z, ps))));
        let pc = add(
            mul(z, add(k(COS[0]), mul(z, add(k(COS[1]), mul(z, k(COS[2])))))),
            mul(
                mul(w, w),
                add(k(COS[3]), mul(z, add(k(COS[4]), mul(z, k(COS[5]))))),
            ),
        );
        let half = mul(k(0.5), z);
        let one_minus = sub(k(1.0), half);
        let c = add(
            one_minus,
            add(sub(sub(k(1.0), one_minus), half), mul(z, pc)),
        );
        // The quadrant from the low bits of t, as in `reduced`.
        let q = _mm256_castpd_si256(t);
        let one = _mm256_set1_epi64x(1);
        let two = _mm256_set1_epi64x(2);
        let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(q, one), one));
        let a = _mm256_blendv_pd(s, c, odd);
        let b = _mm256_blendv_pd(c, s, odd);
        let sin_flip = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(q, two)));
        let cos_flip = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(
            _mm256_add_epi64(q, one),
            two,
        )));
        let sin = _mm256_xor_pd(_mm256_xor_pd(a, sin_flip), _mm256_and_pd(sign_bit, x));
        let cos = _mm256_xor_pd(b, cos_flip);
        if !inside {
            return mixed(x);
        }
        (lanes(sin), lanes(cos))
    }

    /// Some lane is beyond [`LIMIT`], infinite or NaN: those lanes are libm's, the others
    /// [`super::reduced`]'s, which are the same to the bit as the vector's.
    #[cold]
    #[inline(never)]
    #[target_feature(enable = "avx2")]
    fn mixed(x: __m256d) -> ([f64; 4], [f64; 4]) {
        let x = lanes(x);
        let mut sin = [0.0; 4];
        let mut cos = [0.0; 4];
        for i in 0..4 {
            (sin[i], cos[i]) = if x[i].abs() < LIMIT {
                super::reduced(x[i])
            } else {
                x[i].sin_cos()
            };
        }
        (sin, cos)
    }

    /// The four lanes of a register.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn lanes(v: __m256d) -> [f64; 4] {
        let mut out = [0.0; 4];
        // SAFETY: writes four doubles to an array of four.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
        out
    }
}
