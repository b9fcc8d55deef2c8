//! The numerical tools against exact answers: quadrature rules integrate the polynomials of
//! their degree exactly, the Hermite cell reproduces cubics, the searches find known roots and
//! minima.

use peristome_runtime::{
    bisect_increasing, cubic_hermite, golden_section, illinois, GAUSS_LEGENDRE_4, GAUSS_LEGENDRE_8,
};

#[test]
fn gauss_legendre_rules_are_exact_up_to_their_degree_and_not_beyond() {
    // The integral of x^k on [0, 2] is 2^(k+1) / (k + 1).
    let exact = |k: i32| 2f64.powi(k + 1) / f64::from(k + 1);
    for k in 0..=7 {
        let four = GAUSS_LEGENDRE_4.integrate(0.0, 2.0, 1, |x| x.powi(k));
        assert!(
            (four - exact(k)).abs() < 1e-13 * exact(k),
            "4 points, x^{k}"
        );
    }
    for k in 0..=15 {
        let eight = GAUSS_LEGENDRE_8.integrate(0.0, 2.0, 1, |x| x.powi(k));
        assert!(
            (eight - exact(k)).abs() < 1e-12 * exact(k),
            "8 points, x^{k}"
        );
    }
    let four = GAUSS_LEGENDRE_4.integrate(0.0, 2.0, 1, |x| x.powi(8));
    assert!(
        (four - exact(8)).abs() > 1e-6,
        "degree 8 is beyond the 4-point rule"
    );
    // A cell is half its width times the weighted sum; composite panels add up.
    let cell = 0.5 * 2.0 * GAUSS_LEGENDRE_4.cell(1.0, 2.0, |x| x.powi(3));
    assert!((cell - exact(3)).abs() < 1e-13);
    let sine = GAUSS_LEGENDRE_8.integrate(0.0, std::f64::consts::PI, 16, f64::sin);
    assert!((sine - 2.0).abs() < 1e-14);
}

#[test]
fn the_hermite_cell_reproduces_a_cubic_from_its_end_values_and_slopes() {
    let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t;
    let dp = |t: f64| -2.0 + t + 9.0 * t * t;
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        let h = cubic_hermite(p(0.0), dp(0.0), p(1.0), dp(1.0), t);
        assert!((h - p(t)).abs() < 1e-14, "t = {t}: {h} against {}", p(t));
    }
}

#[test]
fn the_searches_find_known_roots_and_minima() {
    // The cube root of 2 as a root of x^3 - 2, bracketed by 1 (>= 0 side reversed) and 2.
    let mut g = |x: f64| 2.0 - x * x * x;
    let root = illinois((1.0, g(1.0)), (2.0, g(2.0)), &mut g);
    assert!((root - 2f64.cbrt()).abs() < 1e-15);
    assert!(g(root) >= 0.0, "the left end of the bracket");
    let sqrt = bisect_increasing(|x| x * x, 3.0, 0.0, 2.0);
    assert!((sqrt - 3f64.sqrt()).abs() < 1e-15);
    let (lo, hi) = golden_section(0.0, 1.0, 200, |x| (x - 0.3).powi(2), |_, _| false).unwrap();
    assert!((0.5 * (lo + hi) - 0.3).abs() < 1e-7 && hi - lo < 1e-12);
    // A stop request returns the first point that meets it.
    let found = golden_section(0.0, 1.0, 200, |x| (x - 0.3).powi(2) - 1e-4, |_, f| f < 0.0);
    let (x, f) = found.unwrap_err();
    assert!(f < 0.0 && (x - 0.3).abs() < 1e-2);
}
