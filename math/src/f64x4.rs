//! Four f64 lanes, for the emitted kernels that advance four points at once (`*_lanes_using`):
//! every operation is the scalar one lane by lane (element-wise `+ - * /`, `sqrt`, negation;
//! never a fused multiply-add), so each lane's result is the scalar kernel's to the bit, and
//! LLVM turns the element-wise array operations into one 256-bit instruction where the caller
//! is compiled for AVX2. Hand-written: the portable SIMD crates either need nightly
//! (`std::simd`) or do not promise the element-wise IEEE operations with no contraction.
//!
//! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math` (tested
//! there) and verbatim as a module of every generated file, beside `sincos`, `exp` and `powi`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// One f64 per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(transparent)]
pub struct F64x4(pub [f64; 4]);

impl F64x4 {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> F64x4 {
        F64x4([x; 4])
    }

    /// `f` lane by lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> F64x4 {
        // Written out, not `array::map`: its `try_map` is not always inlined.
        let a = self.0;
        F64x4([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }

    /// `f(self, other)` lane by lane.
    #[inline(always)]
    pub fn map2(self, other: F64x4, f: impl Fn(f64, f64) -> f64) -> F64x4 {
        let (a, b) = (self.0, other.0);
        F64x4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }

    /// The square root of every lane (correctly rounded, like `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F64x4 {
        self.map(f64::sqrt)
    }

    /// `powi::powi` of every lane, its exponent the lane of `n` cast to `i32`: the same
    /// multiplications in the same order in each lane (squaring and multiplying from the
    /// exponent's lowest bit); a lane whose exponent has run out of bits only squares its base
    /// further, which its result never reads.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // One loop body per lane, three arrays read.
    pub fn powi(self, n: F64x4) -> F64x4 {
        let n = n.0;
        let n = [n[0] as i32, n[1] as i32, n[2] as i32, n[3] as i32];
        let mut e = [0u32; 4];
        for i in 0..4 {
            e[i] = n[i].unsigned_abs();
        }
        let mut base = self.0;
        let mut r = [1.0; 4];
        loop {
            for i in 0..4 {
                r[i] = if e[i] & 1 == 1 { r[i] * base[i] } else { r[i] };
                e[i] >>= 1;
            }
            if e == [0; 4] {
                break;
            }
            for b in &mut base {
                *b *= *b;
            }
        }
        for i in 0..4 {
            if n[i] < 0 {
                r[i] = 1.0 / r[i];
            }
        }
        F64x4(r)
    }
}

impl From<f64> for F64x4 {
    #[inline(always)]
    fn from(x: f64) -> F64x4 {
        F64x4::splat(x)
    }
}

/// `(sin x, cos x)` of every lane of `K` values by `lanes`, as one call over their `N = 4 K`
/// lanes (so that a 4-wide implementation fills whole registers); each lane's result does not
/// depend on the others (see [`super::sincos`]).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // One loop body per value, two arrays written.
pub fn sin_cos<L: super::sincos::SinCos, const K: usize, const N: usize>(
    lanes: L,
    x: [F64x4; K],
) -> ([F64x4; K], [F64x4; K]) {
    const { assert!(N == 4 * K, "N is the number of lanes of K values") };
    let mut flat = [0.0; N];
    for (k, v) in x.iter().enumerate() {
        flat[4 * k..4 * k + 4].copy_from_slice(&v.0);
    }
    let (sin, cos) = super::sincos::SinCos::sin_cos(lanes, flat);
    let mut s = [F64x4::default(); K];
    let mut c = [F64x4::default(); K];
    for k in 0..K {
        s[k].0.copy_from_slice(&sin[4 * k..4 * k + 4]);
        c[k].0.copy_from_slice(&cos[4 * k..4 * k + 4]);
    }
    (s, c)
}

/// `exp::exp` of every lane: the same operations as the scalar function lane by lane (see
/// [`super::exp::exp_lanes`]).
#[inline(always)]
pub fn exp(x: F64x4) -> F64x4 {
    F64x4(super::exp::exp_lanes(x.0))
}

macro_rules! binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, b: F64x4) -> F64x4 {
                let a = self.0;
                let b = b.0;
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }

        impl $trait<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, b: f64) -> F64x4 {
                self $op F64x4::splat(b)
            }
        }

        impl $trait<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, b: F64x4) -> F64x4 {
                F64x4::splat(self) $op b
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        self.map(|x| -x)
    }
}
