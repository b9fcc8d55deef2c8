//! Area and stable area on a torus, where both are known in closed form.

use crate::support;

use peristome_runtime::{area, stable_area, Surface};
use support::torus::{config, Torus};

/// pi r (R (b - a) - r (sin b - sin a)): the area of theta in [a, b], s in [0, pi].
fn torus_area(big: f64, r: f64, a: f64, b: f64) -> f64 {
    std::f64::consts::PI * r * (big * (b - a) - r * (b.sin() - a.sin()))
}

#[test]
fn area_of_a_torus_strip() {
    let (big, r) = (1.3, 0.2);
    let surface = Surface::new(config(big, r, ""), "torus.toml", &Torus).unwrap();
    let a = area(&surface, &Torus, 4);
    let want = torus_area(big, r, -1.0, 2.0);
    assert!((a.value - want).abs() < 1e-12, "{} vs {want}", a.value);
    assert!(a.error < 1e-10);
}

#[test]
fn stable_area_of_a_torus_strip_within_its_error_estimate() {
    // At rest on the torus, n_z = -sin(theta), so F/N = |cot(theta)| < mu for theta in
    // (atan(1 / mu), pi - atan(1 / mu)); on [-1, 2] that is (atan(1 / mu), 2].
    let (big, r, mu) = (1.3, 0.2, 0.5);
    let surface = Surface::new(config(big, r, ""), "torus.toml", &Torus).unwrap();
    let est = stable_area(&surface, &Torus, mu, 64);
    let want = torus_area(big, r, (1.0f64 / mu).atan(), 2.0);
    assert!(
        (est.value - want).abs() <= 3.0 * est.error + 1e-6,
        "{est:?} vs {want}"
    );
    assert!((est.value - want).abs() < 1e-2 * want);
}

#[test]
fn measures_of_a_torus_strip() {
    // Every cross-section is the same arc: W = |P(theta1) - P(theta2)| = 2 r sin((b - a) / 2);
    // L = y(pi) - y(0) = 2 R.
    let (big, r) = (1.3, 0.2);
    let surface = Surface::new(config(big, r, ""), "torus.toml", &Torus).unwrap();
    let m = peristome_runtime::measures(&surface, &Torus, 33);
    let chord = 2.0 * r * (1.5f64).sin();
    assert!((m.length - 2.0 * big).abs() < 1e-14);
    assert!((m.min_width - chord).abs() < 1e-12 && (m.max_width - chord).abs() < 1e-12);
    assert!((m.flaring - 1.0).abs() < 1e-12);
    assert!((m.relative_width - chord / (2.0 * big)).abs() < 1e-12);
    assert_eq!(m.rib_height, 0.0);
}
