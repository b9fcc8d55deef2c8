//! The emitted kernels' exponential against libm (error in units in the last place, exact
//! special values, libm's answers beyond the table's range), and its table against an
//! independent route: double-double arithmetic raising each entry to the 128th power.

use peristome_codegen::exp::exp;

use crate::against_libm;
use against_libm::{ulps, worse, Uniform};

#[test]
fn within_one_ulp_of_libm() {
    let mut u = Uniform(11);
    for half_width in [1e-6, 0.01, 1.0, 10.0, 100.0, 699.9] {
        let mut worst = 0.0f64;
        for _ in 0..200_000 {
            let x = (2.0 * u.next() - 1.0) * half_width;
            worst = worse(worst, ulps(exp(x), x.exp()));
        }
        println!("|x| < {half_width}: {worst:.3} ulp");
        assert!(worst <= 1.0, "|x| < {half_width}: {worst} ulp");
    }
}

#[test]
fn one_at_zero_and_below_the_rounding() {
    for x in [0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-17, -1e-17] {
        assert_eq!(exp(x), 1.0, "{x:e}");
    }
}

#[test]
fn within_one_ulp_beside_the_table_points() {
    // x near k ln 2 / 128, where the remainder r is near zero and the table entry is all.
    for k in -90_000..90_000 {
        let x = f64::from(k) * std::f64::consts::LN_2 / 128.0;
        for x in [x, x.next_up(), x.next_down()] {
            let e = ulps(exp(x), x.exp());
            assert!(e <= 1.0, "x = {x:e}: {e} ulp");
        }
    }
}

#[test]
fn beyond_the_table_it_is_libm() {
    for x in [700.0, -700.0, 709.7, -745.0, -800.0, 1e10, f64::INFINITY] {
        assert_eq!(exp(x).to_bits(), x.exp().to_bits(), "{x}");
    }
    assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    assert!(exp(f64::NAN).is_nan());
    // Just inside the limit the table's scale is still a normal number.
    for x in [699.999, -699.999] {
        assert!(ulps(exp(x), x.exp()) <= 1.0, "{x}");
    }
}

/// A double-double `hi + lo`, |lo| <= ulp(hi) / 2.
#[derive(Clone, Copy)]
struct Dd(f64, f64);

impl Dd {
    /// Exact product of two doubles (`mul_add` is exact-rounded, in software if need be).
    fn prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd(p, a.mul_add(b, -p))
    }

    fn sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let v = s - a;
        Dd(s, (a - (s - v)) + (b - v))
    }

    fn square(self) -> Dd {
        let Dd(hi, lo) = Dd::prod(self.0, self.0);
        let lo = lo + 2.0 * self.0 * self.1 + self.1 * self.1;
        Dd::sum(hi, lo)
    }
}

#[test]
fn every_table_entry_raised_to_the_128th_power_is_its_power_of_two() {
    let (scale, tail) = peristome_codegen::exp::table();
    for k in 0..128 {
        // scale is the nearest double: the relative rest is at most half an ulp of [1, 2).
        assert!(
            tail[k].abs() <= f64::EPSILON / 2.0,
            "tail {k}: {:e}",
            tail[k]
        );
        // (scale (1 + tail))^128 = 2^k to double-double accuracy (seven squarings multiply a
        // relative error by 128; an entry off by 2^-96 relative would miss by 2^-89).
        let Dd(hi, lo) = Dd::prod(scale[k], tail[k]);
        let mut v = Dd::sum(scale[k], hi);
        v.1 += lo;
        for _ in 0..7 {
            v = v.square();
        }
        let want = 2f64.powi(k as i32);
        let rel = ((v.0 - want) + v.1) / want;
        assert!(rel.abs() < 2f64.powi(-95), "entry {k}: relative {rel:e}");
    }
}
