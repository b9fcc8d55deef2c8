//! Whole powers with an exponent known only at run time (`c^(m-2)` for a model's integer
//! parameter m), inline: `f64::powi` with a variable exponent is a call, which spills every
//! live vector register of the kernel around it.
//!
//! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math` (tested
//! there) and verbatim as a module of every generated file.

/// x^n by squaring and multiplying from the exponent's lowest bit, the order of
/// `compiler-builtins`' `__powidf2` (what `f64::powi` calls), so the results are the same to
/// the bit (tested).
#[inline(always)]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut e = n.unsigned_abs();
    let mut base = x;
    let mut r = 1.0;
    loop {
        if e & 1 == 1 {
            r *= base;
        }
        e >>= 1;
        if e == 0 {
            break;
        }
        base *= base;
    }
    if n < 0 {
        1.0 / r
    } else {
        r
    }
}
