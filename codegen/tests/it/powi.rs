//! The emitted kernels' whole power with a run-time exponent against `f64::powi` with one
//! (which calls `compiler-builtins`' `__powidf2`): the same bits everywhere.

use peristome_codegen::powi::powi;
use std::hint::black_box;

#[test]
fn same_bits_as_f64_powi() {
    let mut state = 7u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut bases: Vec<f64> = (0..2000).map(|_| (2.0 * next() - 1.0) * 3.0).collect();
    bases.extend([
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-200,
        1e200,
        f64::INFINITY,
        f64::NAN,
        5e-324,
    ]);
    for &x in &bases {
        for n in (-40..=40).chain([i32::MAX, i32::MIN, 1 << 20]) {
            let want = black_box(x).powi(black_box(n));
            let got = powi(x, n);
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{x:e}^{n}: {got:e} against {want:e}"
            );
        }
    }
}
