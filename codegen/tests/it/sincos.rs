//! The batched sine and cosine of the emitted kernels against libm: error in units in the last
//! place over the ranges the kernels meet and beside multiples of pi/2, exact signs at zero,
//! libm's answers beyond the reduction's range and for infinities and NaN, and lanes that do
//! not depend on each other.

use peristome_codegen::sincos::sin_cos;

use crate::against_libm;
use against_libm::{ulps, worse, Uniform};

/// The largest error over `n` arguments drawn by `draw`, as (ulps of the value, absolute).
fn worst(n: usize, mut draw: impl FnMut() -> f64) -> (f64, f64) {
    let (mut rel, mut abs) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let x = [draw(), draw(), draw()];
        let (s, c) = sin_cos(x);
        for i in 0..3 {
            let (ls, lc) = x[i].sin_cos();
            abs = worse(worse(abs, (s[i] - ls).abs()), (c[i] - lc).abs());
            // Relative error only where the value is not the remnant of a cancellation.
            if ls.abs() > 1e-3 {
                rel = worse(rel, ulps(s[i], ls));
            }
            if lc.abs() > 1e-3 {
                rel = worse(rel, ulps(c[i], lc));
            }
        }
    }
    (rel, abs)
}

#[test]
fn within_two_ulps_of_libm_over_the_kernels_ranges() {
    let mut u = Uniform(1);
    for (half_width, n) in [
        (1.0, 200_000),
        (4.0, 200_000),
        (400.0, 200_000),
        (9.9e4, 200_000),
    ] {
        let (rel, abs) = worst(n, || (2.0 * u.next() - 1.0) * half_width);
        println!("|x| < {half_width}: {rel:.2} ulp, {abs:.2e} absolute");
        assert!(rel <= 2.0, "|x| < {half_width}: {rel} ulp");
        assert!(abs <= 2.3e-16, "|x| < {half_width}: {abs:e} absolute");
    }
}

#[test]
fn near_multiples_of_a_quarter_turn_the_error_stays_absolute() {
    // Where sin or cos passes through zero the reduction's rounding is all that is left.
    let mut u = Uniform(2);
    let (_, abs) = worst(100_000, || {
        let k = (u.next() * 2000.0).floor() - 1000.0;
        k * std::f64::consts::FRAC_PI_2 + (u.next() - 0.5) * 1e-9
    });
    assert!(abs <= 2.3e-16, "{abs:e}");
}

#[test]
fn tiny_and_zero_arguments_keep_their_sign() {
    let (s, c) = sin_cos([0.0, -0.0, 1e-300, -5e-324]);
    assert_eq!(
        s.map(f64::to_bits),
        [0.0, -0.0, 1e-300, -5e-324].map(f64::to_bits)
    );
    assert_eq!(c, [1.0; 4]);
}

#[test]
fn beside_multiples_of_a_quarter_turn_the_error_stays_relative() {
    // Doubles next to n pi/2, where sin or cos is tiny and only a reduction carrying pi/2 to
    // well beyond double precision keeps the last places (found by an independent review, the
    // first four against a 300-bit reference).
    let mut x = vec![
        46066.74387591393,
        92133.48775182787,
        364.424747816416,
        45.553093477052,
    ];
    x.extend(
        (1..=60_000)
            .step_by(7)
            .map(|n| f64::from(n) * std::f64::consts::FRAC_PI_2),
    );
    for v in [
        std::f64::consts::PI,
        2.0 * std::f64::consts::PI,
        1.5 * std::f64::consts::PI,
    ] {
        x.push(v);
    }
    for &v in &x {
        let (s, c) = sin_cos([v]);
        let (ls, lc) = v.sin_cos();
        assert!(
            ulps(s[0], ls) <= 2.0,
            "sin({v:e}) = {:e}, libm {ls:e}",
            s[0]
        );
        assert!(
            ulps(c[0], lc) <= 2.0,
            "cos({v:e}) = {:e}, libm {lc:e}",
            c[0]
        );
    }
}

#[test]
fn outside_the_reduction_range_a_lane_is_libm_and_the_others_do_not_change() {
    let x = [0.5, 1.0e5, -3.0e7, 198.42700507417516];
    let (s, c) = sin_cos(x);
    for i in 1..3 {
        assert_eq!((s[i], c[i]), x[i].sin_cos(), "lane {i}");
    }
    for i in [0, 3] {
        let (alone_s, alone_c) = sin_cos([x[i]]);
        assert_eq!((s[i], c[i]), (alone_s[0], alone_c[0]), "lane {i}");
    }
    let (s, c) = sin_cos([f64::INFINITY, f64::NAN, 198.42700507417516]);
    assert!(s[0].is_nan() && c[0].is_nan() && s[1].is_nan() && c[1].is_nan());
    let (alone_s, alone_c) = sin_cos([198.42700507417516]);
    assert_eq!((s[2], c[2]), (alone_s[0], alone_c[0]));
}

#[test]
fn each_lane_is_its_own_argument() {
    let x = [0.3, 48.0, -2.5, 0.04, 7.0];
    let (s, c) = sin_cos(x);
    for i in 0..x.len() {
        let (one_s, one_c) = sin_cos([x[i]]);
        assert_eq!((s[i], c[i]), (one_s[0], one_c[0]), "lane {i}");
    }
    assert_eq!(sin_cos::<0>([]), ([], []));
}

/// Every implementation this CPU runs, by name.
fn implementations() -> Vec<&'static str> {
    let mut names = vec!["portable"];
    #[cfg(target_arch = "x86_64")]
    {
        names.push("sse2");
        if peristome_codegen::sincos::Avx2::new().is_some() {
            names.push("avx2");
            names.push("avx2, inlined into an AVX2 function");
        }
        if peristome_codegen::sincos::Avx512::new().is_some() {
            names.push("avx512");
            names.push("avx512, inlined into an AVX-512 function");
        }
    }
    names
}

/// `(sin, cos)` of `x` by the implementation `name`.
fn by<const N: usize>(name: &str, x: [f64; N]) -> ([f64; N], [f64; N]) {
    use peristome_codegen::sincos::{Portable, SinCos};
    match name {
        "portable" => Portable.sin_cos(x),
        #[cfg(target_arch = "x86_64")]
        "sse2" => peristome_codegen::sincos::Sse2.sin_cos(x),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: listed only where the CPU runs AVX2.
        "avx2, inlined into an AVX2 function" => unsafe { inside_avx2(x) },
        #[cfg(target_arch = "x86_64")]
        "avx2" => peristome_codegen::sincos::Avx2::new()
            .expect("listed only where it runs")
            .sin_cos(x),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: listed only where the CPU runs AVX-512 F.
        "avx512, inlined into an AVX-512 function" => unsafe { inside_avx512(x) },
        #[cfg(target_arch = "x86_64")]
        "avx512" => peristome_codegen::sincos::Avx512::new()
            .expect("listed only where it runs")
            .sin_cos(x),
        other => panic!("no implementation {other}"),
    }
}

/// [`peristome_codegen::sincos::Avx2`] as the kernels run it: inlined into a function compiled
/// for AVX2, where the intrinsics are inlined too.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn inside_avx2<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use peristome_codegen::sincos::{Avx2, SinCos};
    // SAFETY: this function runs only where the CPU has AVX2.
    unsafe { Avx2::new_unchecked() }.sin_cos(x)
}

/// [`peristome_codegen::sincos::Avx512`] as the kernels run it: inlined into a function
/// compiled for AVX-512, where the intrinsics are inlined too.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn inside_avx512<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use peristome_codegen::sincos::{Avx512, SinCos};
    // SAFETY: this function runs only where the CPU has AVX-512 F.
    unsafe { Avx512::new_unchecked() }.sin_cos(x)
}

/// Asserts that every implementation gives the portable bits for `x`.
fn same_bits_everywhere<const N: usize>(x: [f64; N]) {
    let (ps, pc) = sin_cos(x);
    for name in implementations() {
        let (s, c) = by(name, x);
        for i in 0..N {
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (ps[i].to_bits(), pc[i].to_bits()),
                "{name}, lane {i} of {x:?}"
            );
        }
    }
}

#[test]
fn every_implementation_gives_the_portable_bits() {
    println!("implementations here: {:?}", implementations());
    let mut u = Uniform(3);
    for half_width in [1.0, 8.0, 400.0, 9.9e4] {
        for _ in 0..20_000 {
            let mut draw = || (2.0 * u.next() - 1.0) * half_width;
            same_bits_everywhere([draw(), draw(), draw()]);
            same_bits_everywhere([draw(), draw(), draw(), draw(), draw()]);
            same_bits_everywhere(std::array::from_fn::<_, 11, _>(|_| draw()));
        }
    }
    // Signed zeros, tiny arguments, multiples of pi/2, and lanes that go to libm beside ones
    // that do not, in every position of a batch of four or eight and across a batch boundary.
    let special = [
        0.0,
        -0.0,
        5e-324,
        -1e-300,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::PI,
        46066.74387591393,
        1.0e5,
        -3.0e7,
        f64::INFINITY,
        f64::NAN,
    ];
    for &a in &special {
        for &b in &special {
            same_bits_everywhere([a, 0.7, b, -2.5]);
            same_bits_everywhere([a, b]);
            same_bits_everywhere([1.5, -0.25, 3.0, 0.125, a, b, 9.0]);
            same_bits_everywhere([1.5, -0.25, 3.0, 0.125, 2.0, 0.5, -9.0, a, b, 4.0]);
            same_bits_everywhere([1.5, -0.25, 3.0, a, 0.125, 2.0, b, -9.0, 4.0]);
        }
    }
    same_bits_everywhere::<0>([]);
    same_bits_everywhere([0.3; 9]);
    same_bits_everywhere([0.3; 17]);
}
