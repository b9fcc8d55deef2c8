//! The emitted lane kernels' eight-lane type against the scalar operations: every lane the
//! scalar result to the bit, whatever the other lanes hold.

use peristome_codegen::f64x8::{exp, sin_cos, F64x8, LANES};
use peristome_codegen::{powi, sincos};

/// A scalar operation of two values.
type Scalar = fn(f64, f64) -> f64;

/// Awkward values: signed zeros, subnormals, huge, infinite, NaN, ordinary.
const VALUES: [f64; 12] = [
    0.0,
    -0.0,
    1.0e-310,
    -3.5,
    0.7,
    1.0e300,
    -1.0e-300,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    std::f64::consts::SQRT_2,
    -123.456,
];

fn lane_values() -> impl Iterator<Item = [f64; LANES]> {
    (0..VALUES.len()).map(|i| std::array::from_fn(|l| VALUES[(i + 5 * l) % VALUES.len()]))
}

#[test]
fn every_operation_is_the_scalar_one_in_every_lane() {
    for a in lane_values() {
        for b in lane_values() {
            let (x, y) = (F64x8(a), F64x8(b));
            let lanes: [(F64x8, Scalar); 4] = [
                (x + y, |a, b| a + b),
                (x - y, |a, b| a - b),
                (x * y, |a, b| a * b),
                (x / y, |a, b| a / b),
            ];
            for (got, scalar) in lanes {
                for l in 0..LANES {
                    assert_eq!(got.0[l].to_bits(), scalar(a[l], b[l]).to_bits());
                }
            }
            for l in 0..LANES {
                assert_eq!((a[0] * y).0[l].to_bits(), (a[0] * b[l]).to_bits());
                assert_eq!((x - b[1]).0[l].to_bits(), (a[l] - b[1]).to_bits());
                assert_eq!((-x).0[l].to_bits(), (-a[l]).to_bits());
                assert_eq!(x.sqrt().0[l].to_bits(), a[l].sqrt().to_bits());
            }
        }
    }
}

#[test]
fn powi_is_the_scalar_powi_in_every_lane_whatever_the_other_exponents() {
    let exponents = [
        0.0,
        1.0,
        2.0,
        3.0,
        7.0,
        30.0,
        -1.0,
        -4.0,
        -13.0,
        1.0e10,
        f64::NAN,
    ];
    for a in lane_values() {
        for (i, _) in exponents.iter().enumerate() {
            let n: [f64; LANES] = std::array::from_fn(|l| exponents[(i + 3 * l) % exponents.len()]);
            let got = F64x8(a).powi(F64x8(n));
            for l in 0..LANES {
                let want = powi::powi(a[l], n[l] as i32);
                assert_eq!(got.0[l].to_bits(), want.to_bits(), "{} ^ {}", a[l], n[l]);
            }
        }
    }
}

#[test]
fn sin_cos_and_exp_are_the_scalar_functions_in_every_lane() {
    let x = [
        F64x8([0.3, -2.0, 1.0e6, f64::NAN, 701.0, -0.0, 5.5, -1.0e-9]),
        F64x8([3.0, 1.0e-300, -709.0, 12.25, -7.5, 2.5e5, 1.0e-5, 40.0]),
        // Every lane inside the sines' and the exponential's tables.
        F64x8([0.25, -40.0, 699.0, -1.0e-12, 1.5, -3.25, 0.0, 100.0]),
    ];
    let (s, c) = sin_cos::<_, 3, { 3 * LANES }>(sincos::Portable, x);
    for k in 0..3 {
        let e = exp(x[k]);
        for l in 0..LANES {
            let v = x[k].0[l];
            let (ws, wc) = sincos::sin_cos([v]);
            assert_eq!(s[k].0[l].to_bits(), ws[0].to_bits());
            assert_eq!(c[k].0[l].to_bits(), wc[0].to_bits());
            assert_eq!(e.0[l].to_bits(), peristome_codegen::exp::exp(v).to_bits());
        }
    }
}
