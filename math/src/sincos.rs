//! Sine and cosine of several arguments at once, for the emitted kernels: one call in place of
//! a libm call per argument, which keeps the kernel's registers live (a libm call spills every
//! vector register): lane by lane on any target, two lanes to a register with SSE2 (every
//! x86-64 CPU), four with AVX2 or eight with AVX-512.
//!
//! This file is compiled twice: as a module of the crate `peristome-math` (its tests are the
//! code generator's, in `codegen/tests/`) and, verbatim, as a module of every generated file
//! (see `codegen/src/back/emit.rs`), so that generated code stays self-contained. A kernel is
//! generic over [`SinCos`]; the caller picks the implementation.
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

/// How a kernel computes a batch of sines and cosines (and its exponentials: see
/// [`Speculative`]).
pub trait SinCos: Copy {
    /// The reduction's `(sin x, cos x)` in every lane of `x`, and whether every lane was below
    /// [`LIMIT`] (not for infinities and NaN), where they are the sine and cosine. Where it
    /// says no, some lane's values are not its sine and cosine.
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool);

    /// `(sin x, cos x)` for every lane of `x`: [`SinCos::sin_cos_reduced`]'s values when every
    /// lane is inside its range, else each lane on its own, libm's beyond the range (so that no
    /// lane depends on another).
    #[inline(always)]
    fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        // Checked after the lanes are computed, so that the argument stays in registers until
        // here.
        let (sin, cos, inside) = self.sin_cos_reduced(x);
        if inside {
            (sin, cos)
        } else {
            sin_cos_mixed(x)
        }
    }

    /// e^x (the kernels call it here, so that [`Speculative`] can note its range too). Every
    /// implementation keeps this default and the next (`Speculative` takes the fast path of
    /// this one, [`super::exp::exp_reduced`], whatever `L`).
    #[inline(always)]
    fn exp(self, x: f64) -> f64 {
        super::exp::exp(x)
    }

    /// e^x of every lane (the lane kernels' [`super::f64x8::exp`]).
    #[inline(always)]
    fn exp_lanes<const N: usize>(self, x: [f64; N]) -> [f64; N] {
        super::exp::exp_lanes(x)
    }
}

/// `L`'s sines, cosines and exponentials without their fallbacks to libm: each call notes in
/// `in_range` whether its arguments were inside the ranges where the fast paths are tested
/// ([`SinCos::sin_cos_reduced`], [`super::exp::exp_reduced`],
/// [`super::exp::exp_lanes_reduced`]). A kernel computed with it stands only if `in_range` is
/// still true after it; else its caller computes it again with `L`, whose fallbacks give those
/// arguments libm's answers (and whatever the kernel wrote, such as jets, is written again).
/// While it holds, every value is `L`'s to the bit; and the kernel has no call that it almost
/// never makes (a call clobbers every vector register, so the compiler would keep the
/// kernel's values on the stack around it).
#[derive(Clone, Copy, Debug)]
pub struct Speculative<'a, L> {
    lanes: L,
    in_range: &'a std::cell::Cell<bool>,
}

impl<'a, L: SinCos> Speculative<'a, L> {
    /// `lanes` noting into `in_range` (start it at true).
    #[inline(always)]
    pub fn new(lanes: L, in_range: &'a std::cell::Cell<bool>) -> Speculative<'a, L> {
        Speculative { lanes, in_range }
    }

    #[inline(always)]
    fn note(self, inside: bool) {
        self.in_range.set(self.in_range.get() & inside);
    }
}

impl<L: SinCos> SinCos for Speculative<'_, L> {
    #[inline(always)]
    fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        let (sin, cos, inside) = self.lanes.sin_cos_reduced(x);
        self.note(inside);
        (sin, cos)
    }

    #[inline(always)]
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool) {
        self.lanes.sin_cos_reduced(x)
    }

    #[inline(always)]
    fn exp(self, x: f64) -> f64 {
        let (e, inside) = super::exp::exp_reduced(x);
        self.note(inside);
        e
    }

    #[inline(always)]
    fn exp_lanes<const N: usize>(self, x: [f64; N]) -> [f64; N] {
        let (e, inside) = super::exp::exp_lanes_reduced(x);
        self.note(inside);
        e
    }
}

/// Lane by lane, on any target.
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

impl SinCos for Portable {
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // One loop body per lane, two arrays written.
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool) {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for i in 0..N {
            (sin[i], cos[i]) = reduced(x[i]);
        }
        (sin, cos, x.iter().all(|v| v.abs() < LIMIT))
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
/// The range where the reduction is tested (n below 2^16, well inside the |n| < 2^20 where
/// n * part is exact); libm takes over beyond it.
const LIMIT: f64 = 1.0e5;

/// `(sin x, cos x)` for every lane of `x`, lane by lane (what [`Portable`] computes).
#[inline(always)]
pub fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    Portable.sin_cos(x)
}

/// Some lane is beyond [`LIMIT`], infinite or NaN: those lanes are libm's, the others as
/// always (so that no lane depends on another). Returning arrays by value keeps the hot
/// path's arrays out of memory.
#[cold]
#[inline(never)]
#[allow(clippy::needless_range_loop)] // One loop body per lane, two arrays written.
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

/// The widest implementation every CPU of the target runs: [`Sse2`] on x86-64, [`Portable`]
/// elsewhere. The kernels without an explicit choice use it.
#[cfg(target_arch = "x86_64")]
pub type Baseline = Sse2;
/// The widest implementation every CPU of the target runs: [`Sse2`] on x86-64, [`Portable`]
/// elsewhere. The kernels without an explicit choice use it.
#[cfg(not(target_arch = "x86_64"))]
pub type Baseline = Portable;

/// Two lanes to a 128-bit register: SSE2, which every x86-64 CPU has.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug, Default)]
pub struct Sse2;

#[cfg(target_arch = "x86_64")]
impl SinCos for Sse2 {
    #[inline(always)]
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool) {
        // SAFETY: every x86-64 CPU runs SSE2.
        unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m128d, N>(x) }
    }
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
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool) {
        // SAFETY: `self` exists only where the CPU runs AVX2.
        unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m256d, N>(x) }
    }
}

/// Eight lanes to a 512-bit register; a value of this type is proof that the CPU runs AVX-512 F.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx512(());

#[cfg(target_arch = "x86_64")]
impl Avx512 {
    /// `Some` if this CPU runs AVX-512 F.
    pub fn new() -> Option<Avx512> {
        std::arch::is_x86_feature_detected!("avx512f").then_some(Avx512(()))
    }

    /// # Safety
    /// The CPU must run AVX-512 F (for instance: the caller is compiled for it and only called
    /// where it runs).
    #[inline(always)]
    pub unsafe fn new_unchecked() -> Avx512 {
        Avx512(())
    }
}

#[cfg(target_arch = "x86_64")]
impl SinCos for Avx512 {
    #[inline(always)]
    fn sin_cos_reduced<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N], bool) {
        // SAFETY: `self` exists only where the CPU runs AVX-512 F.
        unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m512d, N>(x) }
    }
}

/// [`reduced`] for a register of lanes at once, operation for operation, over the register
/// types of [`Sse2`], [`Avx2`] and [`Avx512`].
#[cfg(target_arch = "x86_64")]
mod vector {
    use super::{COS, LIMIT, PIO2, ROUND, SIN};
    use std::arch::x86_64::*;

    /// A register of doubles and the operations [`sin_cos_and_range`] needs; every method needs
    /// the CPU to run the register's instruction set (the callers' promise).
    pub(super) trait Register: Copy {
        const LANES: usize;
        /// The first `LANES` values of `x` (zero beyond its end), from registers: a load of
        /// an array filled just before would stall on its stores.
        unsafe fn from_lanes(x: &[f64]) -> Self;
        unsafe fn to_lanes(self, out: &mut [f64]);
        unsafe fn splat(c: f64) -> Self;
        unsafe fn add(self, b: Self) -> Self;
        unsafe fn sub(self, b: Self) -> Self;
        unsafe fn mul(self, b: Self) -> Self;
        unsafe fn and(self, b: Self) -> Self;
        unsafe fn and_not(self, b: Self) -> Self;
        unsafe fn xor(self, b: Self) -> Self;
        /// Whether every lane is below `limit` (false for NaN).
        unsafe fn all_below(self, limit: f64) -> bool;
        /// Per lane: `b` where the low bit of `q`'s lane is set, else `a`.
        unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self;
        /// Per lane: the lane's bit 1 moved to the sign bit.
        unsafe fn bit1_to_sign(q: Self) -> Self;
        /// Per lane: the lane plus one, as an integer.
        unsafe fn plus_one(q: Self) -> Self;
    }

    /// The reduction's values of `x`, `R::LANES` lanes at a time, and whether every lane was
    /// below [`LIMIT`] (see [`super::SinCos::sin_cos_reduced`]).
    ///
    /// # Safety
    /// The CPU must run `R`'s instruction set.
    #[inline(always)]
    pub(super) unsafe fn reduced_in_registers<R: Register, const N: usize>(
        x: [f64; N],
    ) -> ([f64; N], [f64; N], bool) {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        let mut inside = true;
        for start in (0..N).step_by(R::LANES) {
            let end = (start + R::LANES).min(N);
            let (s, c, all_below) = sin_cos_and_range(R::from_lanes(&x[start..end]));
            s.to_lanes(&mut sin[start..end]);
            c.to_lanes(&mut cos[start..end]);
            inside &= all_below;
        }
        (sin, cos, inside)
    }

    /// The reduction's `(sin x, cos x)` lane by lane, and whether every lane is below
    /// [`LIMIT`] (where they are the sine and cosine).
    #[inline(always)]
    unsafe fn sin_cos_and_range<R: Register>(x: R) -> (R, R, bool) {
        let k = |c| R::splat(c);
        let sign_bit = k(-0.0);
        let ax = sign_bit.and_not(x);
        let inside = ax.all_below(LIMIT);
        let t = ax.mul(k(std::f64::consts::FRAC_2_PI)).add(k(ROUND));
        let n = t.sub(k(ROUND));
        let r = ax
            .sub(n.mul(k(PIO2[0])))
            .sub(n.mul(k(PIO2[1])))
            .sub(n.mul(k(PIO2[2])))
            .sub(n.mul(k(PIO2[3])));
        let z = r.mul(r);
        let w = z.mul(z);
        let ps = k(SIN[1])
            .add(z.mul(k(SIN[2]).add(z.mul(k(SIN[3])))))
            .add(z.mul(w).mul(k(SIN[4]).add(z.mul(k(SIN[5])))));
        let s = r.add(r.mul(z).mul(k(SIN[0]).add(z.mul(ps))));
        let pc = z
            .mul(k(COS[0]).add(z.mul(k(COS[1]).add(z.mul(k(COS[2]))))))
            .add(
                w.mul(w)
                    .mul(k(COS[3]).add(z.mul(k(COS[4]).add(z.mul(k(COS[5])))))),
            );
        let half = k(0.5).mul(z);
        let one_minus = k(1.0).sub(half);
        let c = one_minus.add(k(1.0).sub(one_minus).sub(half).add(z.mul(pc)));
        // The quadrant from the low bits of t, as in `reduced`.
        let a = R::select_odd(t, s, c);
        let b = R::select_odd(t, c, s);
        let sin = a.xor(R::bit1_to_sign(t)).xor(sign_bit.and(x));
        let cos = b.xor(R::bit1_to_sign(R::plus_one(t)));
        (sin, cos, inside)
    }

    impl Register for __m128d {
        const LANES: usize = 2;
        #[inline(always)]
        unsafe fn from_lanes(x: &[f64]) -> Self {
            let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
            _mm_set_pd(at(1), at(0))
        }
        #[inline(always)]
        unsafe fn to_lanes(self, out: &mut [f64]) {
            let mut all = [0.0; 2];
            _mm_storeu_pd(all.as_mut_ptr(), self);
            out.copy_from_slice(&all[..out.len()]);
        }
        #[inline(always)]
        unsafe fn splat(c: f64) -> Self {
            _mm_set1_pd(c)
        }
        #[inline(always)]
        unsafe fn add(self, b: Self) -> Self {
            _mm_add_pd(self, b)
        }
        #[inline(always)]
        unsafe fn sub(self, b: Self) -> Self {
            _mm_sub_pd(self, b)
        }
        #[inline(always)]
        unsafe fn mul(self, b: Self) -> Self {
            _mm_mul_pd(self, b)
        }
        #[inline(always)]
        unsafe fn and(self, b: Self) -> Self {
            _mm_and_pd(self, b)
        }
        #[inline(always)]
        unsafe fn and_not(self, b: Self) -> Self {
            _mm_andnot_pd(self, b)
        }
        #[inline(always)]
        unsafe fn xor(self, b: Self) -> Self {
            _mm_xor_pd(self, b)
        }
        #[inline(always)]
        unsafe fn all_below(self, limit: f64) -> bool {
            _mm_movemask_pd(_mm_cmplt_pd(self, _mm_set1_pd(limit))) == 0b11
        }
        #[inline(always)]
        unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
            // All ones where odd: 0 - (q & 1) (SSE2 has no 64-bit compare or blend).
            let low = _mm_and_si128(_mm_castpd_si128(q), _mm_set1_epi64x(1));
            let odd = _mm_castsi128_pd(_mm_sub_epi64(_mm_setzero_si128(), low));
            _mm_or_pd(_mm_and_pd(odd, b), _mm_andnot_pd(odd, a))
        }
        #[inline(always)]
        unsafe fn bit1_to_sign(q: Self) -> Self {
            let bit = _mm_and_si128(_mm_castpd_si128(q), _mm_set1_epi64x(2));
            _mm_castsi128_pd(_mm_slli_epi64::<62>(bit))
        }
        #[inline(always)]
        unsafe fn plus_one(q: Self) -> Self {
            _mm_castsi128_pd(_mm_add_epi64(_mm_castpd_si128(q), _mm_set1_epi64x(1)))
        }
    }

    impl Register for __m256d {
        const LANES: usize = 4;
        #[inline(always)]
        unsafe fn from_lanes(x: &[f64]) -> Self {
            let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
            _mm256_set_pd(at(3), at(2), at(1), at(0))
        }
        #[inline(always)]
        unsafe fn to_lanes(self, out: &mut [f64]) {
            let mut all = [0.0; 4];
            _mm256_storeu_pd(all.as_mut_ptr(), self);
            out.copy_from_slice(&all[..out.len()]);
        }
        #[inline(always)]
        unsafe fn splat(c: f64) -> Self {
            _mm256_set1_pd(c)
        }
        #[inline(always)]
        unsafe fn add(self, b: Self) -> Self {
            _mm256_add_pd(self, b)
        }
        #[inline(always)]
        unsafe fn sub(self, b: Self) -> Self {
            _mm256_sub_pd(self, b)
        }
        #[inline(always)]
        unsafe fn mul(self, b: Self) -> Self {
            _mm256_mul_pd(self, b)
        }
        #[inline(always)]
        unsafe fn and(self, b: Self) -> Self {
            _mm256_and_pd(self, b)
        }
        #[inline(always)]
        unsafe fn and_not(self, b: Self) -> Self {
            _mm256_andnot_pd(self, b)
        }
        #[inline(always)]
        unsafe fn xor(self, b: Self) -> Self {
            _mm256_xor_pd(self, b)
        }
        #[inline(always)]
        unsafe fn all_below(self, limit: f64) -> bool {
            _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(self, _mm256_set1_pd(limit))) == 0b1111
        }
        #[inline(always)]
        unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
            let one = _mm256_set1_epi64x(1);
            let low = _mm256_and_si256(_mm256_castpd_si256(q), one);
            _mm256_blendv_pd(a, b, _mm256_castsi256_pd(_mm256_cmpeq_epi64(low, one)))
        }
        #[inline(always)]
        unsafe fn bit1_to_sign(q: Self) -> Self {
            let bit = _mm256_and_si256(_mm256_castpd_si256(q), _mm256_set1_epi64x(2));
            _mm256_castsi256_pd(_mm256_slli_epi64::<62>(bit))
        }
        #[inline(always)]
        unsafe fn plus_one(q: Self) -> Self {
            _mm256_castsi256_pd(_mm256_add_epi64(
                _mm256_castpd_si256(q),
                _mm256_set1_epi64x(1),
            ))
        }
    }

    impl Register for __m512d {
        const LANES: usize = 8;
        #[inline(always)]
        unsafe fn from_lanes(x: &[f64]) -> Self {
            let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
            _mm512_set_pd(at(7), at(6), at(5), at(4), at(3), at(2), at(1), at(0))
        }
        #[inline(always)]
        unsafe fn to_lanes(self, out: &mut [f64]) {
            let mut all = [0.0; 8];
            _mm512_storeu_pd(all.as_mut_ptr(), self);
            out.copy_from_slice(&all[..out.len()]);
        }
        #[inline(always)]
        unsafe fn splat(c: f64) -> Self {
            _mm512_set1_pd(c)
        }
        #[inline(always)]
        unsafe fn add(self, b: Self) -> Self {
            _mm512_add_pd(self, b)
        }
        #[inline(always)]
        unsafe fn sub(self, b: Self) -> Self {
            _mm512_sub_pd(self, b)
        }
        #[inline(always)]
        unsafe fn mul(self, b: Self) -> Self {
            _mm512_mul_pd(self, b)
        }
        // The bitwise operations on integers: their f64 forms need AVX-512 DQ.
        #[inline(always)]
        unsafe fn and(self, b: Self) -> Self {
            _mm512_castsi512_pd(_mm512_and_si512(
                _mm512_castpd_si512(self),
                _mm512_castpd_si512(b),
            ))
        }
        #[inline(always)]
        unsafe fn and_not(self, b: Self) -> Self {
            _mm512_castsi512_pd(_mm512_andnot_si512(
                _mm512_castpd_si512(self),
                _mm512_castpd_si512(b),
            ))
        }
        #[inline(always)]
        unsafe fn xor(self, b: Self) -> Self {
            _mm512_castsi512_pd(_mm512_xor_si512(
                _mm512_castpd_si512(self),
                _mm512_castpd_si512(b),
            ))
        }
        #[inline(always)]
        unsafe fn all_below(self, limit: f64) -> bool {
            _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self, _mm512_set1_pd(limit)) == 0xff
        }
        #[inline(always)]
        unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
            let odd = _mm512_test_epi64_mask(_mm512_castpd_si512(q), _mm512_set1_epi64(1));
            _mm512_mask_blend_pd(odd, a, b)
        }
        #[inline(always)]
        unsafe fn bit1_to_sign(q: Self) -> Self {
            let bit = _mm512_and_si512(_mm512_castpd_si512(q), _mm512_set1_epi64(2));
            _mm512_castsi512_pd(_mm512_slli_epi64::<62>(bit))
        }
        #[inline(always)]
        unsafe fn plus_one(q: Self) -> Self {
            _mm512_castsi512_pd(_mm512_add_epi64(
                _mm512_castpd_si512(q),
                _mm512_set1_epi64(1),
            ))
        }
    }
}
