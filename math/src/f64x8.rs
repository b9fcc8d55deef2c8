//! Eight f64 lanes, for the emitted kernels that advance eight points at once
//! (`*_lanes_using`): every operation is the scalar one lane by lane (element-wise `+ - * /`,
//! `sqrt`, negation; never a fused multiply-add), so each lane's result is the scalar kernel's
//! to the bit, and LLVM turns the element-wise array operations into one 512-bit instruction
//! where the caller is compiled for AVX-512 (two 256-bit ones for AVX2, four for SSE2).
//! Eight, not four: the lane kernels are bound by their dependency chains, and eight
//! independent lanes in one chain cut its cost a lane by 40 % (BENCHMARKS.md, "2026-12-24:
//! issue 18, fifth round"). Hand-written: the portable SIMD crates either need nightly
//! (`std::simd`) or do not promise the element-wise IEEE operations with no contraction.
//!
//! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math`
//! (tested there) and verbatim as a module of every generated file, beside `sincos`, `exp` and
//! `powi`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The number of lanes: one AVX-512 register of f64.
pub const LANES: usize = 8;

/// `[e(0), ..., e(7)]` with `$lane` bound to each lane's index, written out: a lane function
/// applied over `iter_mut()` stays a loop of calls at the tests' `opt-level = 1` (with that and
/// the operators over `iter_mut().zip`, the README's help examples took 80 s there, not 20 s).
macro_rules! each_lane {
    ($lane:ident => $e:expr) => {
        [
            {
                let $lane = 0;
                $e
            },
            {
                let $lane = 1;
                $e
            },
            {
                let $lane = 2;
                $e
            },
            {
                let $lane = 3;
                $e
            },
            {
                let $lane = 4;
                $e
            },
            {
                let $lane = 5;
                $e
            },
            {
                let $lane = 6;
                $e
            },
            {
                let $lane = 7;
                $e
            },
        ]
    };
}
const _: () = assert!(LANES == 8, "`each_lane` writes out eight lanes");

/// One f64 per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(transparent)]
pub struct F64x8(pub [f64; LANES]);

impl F64x8 {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> F64x8 {
        F64x8([x; LANES])
    }

    /// `f` lane by lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> F64x8 {
        // Written out, not `array::map`: its `try_map` is not always inlined.
        let a = self.0;
        F64x8(each_lane!(l => f(a[l])))
    }

    /// `f(self, other)` lane by lane.
    #[inline(always)]
    pub fn map2(self, other: F64x8, f: impl Fn(f64, f64) -> f64) -> F64x8 {
        let (a, b) = (self.0, other.0);
        F64x8(each_lane!(l => f(a[l], b[l])))
    }

    /// The square root of every lane (correctly rounded, like `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F64x8 {
        self.map(f64::sqrt)
    }

    /// `powi::powi` of every lane, its exponent the lane of `n` cast to `i32`: the same
    /// multiplications in the same order in each lane (squaring and multiplying from the
    /// exponent's lowest bit); a lane whose exponent has run out of bits only squares its base
    /// further, which its result never reads.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // One loop body per lane, three arrays read.
    pub fn powi(self, n: F64x8) -> F64x8 {
        let n = n.0;
        let mut m = [0i32; LANES];
        for i in 0..LANES {
            m[i] = n[i] as i32;
        }
        let n = m;
        let mut e = [0u32; LANES];
        for i in 0..LANES {
            e[i] = n[i].unsigned_abs();
        }
        let mut base = self.0;
        let mut r = [1.0; LANES];
        loop {
            for i in 0..LANES {
                r[i] = if e[i] & 1 == 1 { r[i] * base[i] } else { r[i] };
                e[i] >>= 1;
            }
            if e == [0; LANES] {
                break;
            }
            for b in &mut base {
                *b *= *b;
            }
        }
        for i in 0..LANES {
            if n[i] < 0 {
                r[i] = 1.0 / r[i];
            }
        }
        F64x8(r)
    }
}

impl From<f64> for F64x8 {
    #[inline(always)]
    fn from(x: f64) -> F64x8 {
        F64x8::splat(x)
    }
}

/// `(sin x, cos x)` of every lane of `K` values by `lanes`, as one call over their
/// `N = LANES K` lanes (so that an implementation filling whole registers sees them all); each
/// lane's result does not depend on the others (see [`super::sincos`]).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // One loop body per value, two arrays written.
pub fn sin_cos<L: super::sincos::SinCos, const K: usize, const N: usize>(
    lanes: L,
    x: [F64x8; K],
) -> ([F64x8; K], [F64x8; K]) {
    const { assert!(N == LANES * K, "N is the number of lanes of K values") };
    let mut flat = [0.0; N];
    for (k, v) in x.iter().enumerate() {
        flat[LANES * k..LANES * (k + 1)].copy_from_slice(&v.0);
    }
    let (sin, cos) = super::sincos::SinCos::sin_cos(lanes, flat);
    let mut s = [F64x8::default(); K];
    let mut c = [F64x8::default(); K];
    for k in 0..K {
        s[k].0.copy_from_slice(&sin[LANES * k..LANES * (k + 1)]);
        c[k].0.copy_from_slice(&cos[LANES * k..LANES * (k + 1)]);
    }
    (s, c)
}

/// `exp::exp` of every lane, as `lanes` computes it ([`super::sincos::SinCos::exp_lanes`]): the
/// same operations as the scalar function lane by lane (see [`super::exp::exp_lanes`]).
#[inline(always)]
pub fn exp<L: super::sincos::SinCos>(lanes: L, x: F64x8) -> F64x8 {
    F64x8(lanes.exp_lanes(x.0))
}

macro_rules! binary {
    ($trait:ident, $method:ident, $op:tt, $assign:tt) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, b: F64x8) -> F64x8 {
                // An indexed loop: one 512-bit instruction at opt-level 3 (11.0 ns a lane for
                // the lane accel, against 13.5 written out with `each_lane` and 12.0 with
                // `iter_mut().zip`, which at opt-level 1 also stays a loop of calls).
                let mut a = self.0;
                for l in 0..LANES {
                    a[l] $assign b.0[l];
                }
                F64x8(a)
            }
        }

        impl $trait<f64> for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, b: f64) -> F64x8 {
                self $op F64x8::splat(b)
            }
        }

        impl $trait<F64x8> for f64 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, b: F64x8) -> F64x8 {
                F64x8::splat(self) $op b
            }
        }
    };
}

binary!(Add, add, +, +=);
binary!(Sub, sub, -, -=);
binary!(Mul, mul, *, *=);
binary!(Div, div, /, /=);

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        self.map(|x| -x)
    }
}
