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
        let e = exp(sincos::Portable, x[k]);
        for l in 0..LANES {
            let v = x[k].0[l];
            let (ws, wc) = sincos::sin_cos([v]);
            assert_eq!(s[k].0[l].to_bits(), ws[0].to_bits());
            assert_eq!(c[k].0[l].to_bits(), wc[0].to_bits());
            assert_eq!(e.0[l].to_bits(), peristome_codegen::exp::exp(v).to_bits());
        }
    }
}

/// `sincos::Speculative` (what the dispatched kernels compute first): inside the fast paths'
/// ranges the same bits as the implementation it wraps, with `in_range` left true; one value
/// past a range (or NaN) anywhere in a call turns it false, and it stays false.
#[test]
fn speculative_functions_are_the_fallbacks_bits_inside_their_ranges_and_note_the_rest() {
    use sincos::{SinCos, Speculative};
    use std::cell::Cell;
    fn check<L: SinCos>(lanes: L, name: &str) {
        let inside = F64x8([0.25, -40.0, 699.0, -1.0e-12, 1.5, -3.25, 0.0, -650.0]);
        let in_range = Cell::new(true);
        let spec = Speculative::new(lanes, &in_range);
        let (s, c) = sin_cos::<_, 1, LANES>(spec, [inside]);
        let (ws, wc) = sin_cos::<_, 1, LANES>(lanes, [inside]);
        let e = exp(spec, inside);
        let we = exp(lanes, inside);
        for l in 0..LANES {
            assert_eq!(
                s[0].0[l].to_bits(),
                ws[0].0[l].to_bits(),
                "{name}, lane {l}"
            );
            assert_eq!(
                c[0].0[l].to_bits(),
                wc[0].0[l].to_bits(),
                "{name}, lane {l}"
            );
            assert_eq!(e.0[l].to_bits(), we.0[l].to_bits(), "{name}, lane {l}");
            let v = inside.0[l];
            assert_eq!(spec.exp(v).to_bits(), lanes.exp(v).to_bits(), "{name}, {v}");
        }
        // The sine's range reaches further than exp's.
        let far = F64x8([9.99e4, -9.99e4, 5.0e4, 1.0e3, -777.0, 3.0e4, 1.0, 0.5]);
        let (s, c) = sin_cos::<_, 1, LANES>(spec, [far]);
        let (ws, wc) = sin_cos::<_, 1, LANES>(lanes, [far]);
        assert_eq!(
            s[0].0.map(f64::to_bits),
            ws[0].0.map(f64::to_bits),
            "{name}"
        );
        assert_eq!(
            c[0].0.map(f64::to_bits),
            wc[0].0.map(f64::to_bits),
            "{name}"
        );
        assert!(in_range.get(), "{name}: all inside");
        // Each range on its own, at each position: the sine's past 1e5, exp's past 700.
        for l in 0..LANES {
            for (odd, sine) in [
                (1.0e5, true),
                (-2.0e5, true),
                (f64::NAN, true),
                (701.0, false),
            ] {
                let mut x = inside;
                x.0[l] = odd;
                let in_range = Cell::new(true);
                let spec = Speculative::new(lanes, &in_range);
                if sine {
                    let _ = sin_cos::<_, 1, LANES>(spec, [x]);
                } else {
                    let _ = exp(spec, x);
                    assert!(!in_range.get(), "{name}: exp of {odd} in lane {l}");
                    in_range.set(true);
                    let _ = spec.exp(odd);
                }
                assert!(!in_range.get(), "{name}: {odd} in lane {l}");
                // Once out, out: a later call inside the ranges does not reset it.
                let _ = sin_cos::<_, 1, LANES>(spec, [inside]);
                assert!(!in_range.get(), "{name}: stays out");
            }
        }
    }
    // exp's own edges: inside strictly below 700; NaN and infinities outside.
    for (x, inside) in [
        (699.999, true),
        (-699.999, true),
        (700.0, false),
        (-700.0, false),
        (f64::INFINITY, false),
        (f64::NEG_INFINITY, false),
        (f64::NAN, false),
    ] {
        let in_range = Cell::new(true);
        let spec = Speculative::new(sincos::Portable, &in_range);
        let e = spec.exp(x);
        assert_eq!(in_range.get(), inside, "exp({x})");
        if inside {
            assert_eq!(
                e.to_bits(),
                peristome_codegen::exp::exp(x).to_bits(),
                "exp({x})"
            );
        }
        let in_range = Cell::new(true);
        let spec = Speculative::new(sincos::Portable, &in_range);
        let _ = exp(spec, F64x8::splat(x));
        assert_eq!(in_range.get(), inside, "exp of lanes of {x}");
    }
    check(sincos::Portable, "portable");
    check(sincos::Baseline::default(), "baseline");
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(avx2) = sincos::Avx2::new() {
            check(avx2, "AVX2");
        }
        if let Some(avx512) = sincos::Avx512::new() {
            check(avx512, "AVX-512");
        }
    }
}
