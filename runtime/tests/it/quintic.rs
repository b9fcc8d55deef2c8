//! Quintic base curves through points: interpolation, four continuous derivatives, the mirror
//! end conditions, convergence to a known curve, and config errors.

use std::f64::consts::PI;

use peristome_runtime::{ModelConfig, Parity, QuinticSpline, SplineError};

fn ellipse_samples(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let s: Vec<f64> = (0..n).map(|i| PI * i as f64 / (n - 1) as f64).collect();
    let x = s.iter().map(|s| 1.3 * s.sin()).collect();
    let y = s.iter().map(|s| -0.8 * s.cos()).collect();
    (s, x, y)
}

#[test]
fn it_interpolates_and_has_four_continuous_derivatives() {
    // Uneven knots and values that are not from a smooth function.
    let s = [0.0, 0.3, 1.1, 1.5, 2.6, 3.0];
    let v = [0.0, 0.7, -0.2, 1.4, 0.9, 0.0];
    for parity in [Parity::Odd, Parity::Even] {
        let q = QuinticSpline::new(&s, &v, parity).unwrap();
        for (k, value) in s.iter().zip(v) {
            assert!((q.derivatives(*k)[0] - value).abs() < 1e-12);
        }
        let delta = 1e-7;
        for k in &s[1..s.len() - 1] {
            let (left, right) = (q.derivatives(k - delta), q.derivatives(k + delta));
            for j in 0..5 {
                // Across the knot derivative j changes by about delta times derivative j + 1.
                let scale = 1.0 + left[j + 1].abs().max(right[j + 1].abs());
                assert!(
                    (left[j] - right[j]).abs() < 4.0 * delta * scale,
                    "{parity:?}, knot {k}, derivative {j}: {} vs {}",
                    left[j],
                    right[j]
                );
            }
        }
        // The mirror end conditions.
        let orders: [usize; 2] = if parity == Parity::Odd {
            [2, 4]
        } else {
            [1, 3]
        };
        for end in [s[0], s[s.len() - 1]] {
            let d = q.derivatives(end);
            for j in orders {
                assert!(
                    d[j].abs() < 1e-9,
                    "{parity:?} end {end}: derivative {j} = {}",
                    d[j]
                );
            }
        }
    }
}

/// The largest error of value and derivatives 1-3 against the ellipse on a fine grid.
fn ellipse_errors(n: usize) -> [f64; 4] {
    let (s, x, _) = ellipse_samples(n);
    let q = QuinticSpline::new(&s, &x, Parity::Odd).unwrap();
    let mut worst = [0.0f64; 4];
    for i in 0..=2000 {
        let t = PI * i as f64 / 2000.0;
        let exact = [1.3 * t.sin(), 1.3 * t.cos(), -1.3 * t.sin(), -1.3 * t.cos()];
        let jet = q.jet(t);
        for j in 0..4 {
            worst[j] = worst[j].max((jet[j] - exact[j]).abs());
        }
    }
    worst
}

#[test]
fn it_converges_to_a_sampled_ellipse_at_the_expected_orders() {
    // x = a sin s is odd about both ends, so the end conditions are exact and the error of
    // derivative j falls like h^(6 - j).
    let (coarse, fine) = (ellipse_errors(9), ellipse_errors(17));
    for j in 0..4 {
        let order = (coarse[j] / fine[j]).log2();
        assert!(
            order > 5.5 - j as f64,
            "derivative {j}: order {order:.2} ({:e} -> {:e})",
            coarse[j],
            fine[j]
        );
    }
    assert!(fine[0] < 1e-6 && fine[3] < 1e-2, "{fine:?}");
}

#[test]
fn bad_point_tables_are_errors() {
    assert_eq!(
        QuinticSpline::new(&[0.0, 1.0], &[0.0, 1.0], Parity::Odd),
        Err(SplineError::TooFewPoints(2))
    );
    assert!(matches!(
        QuinticSpline::new(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0], Parity::Even),
        Err(SplineError::NotIncreasing { index: 2, .. })
    ));
}

fn config(base_curve: &str) -> Result<ModelConfig, String> {
    let text = format!(
        "name = \"points\"\n[base_curve]\n{base_curve}\n[parameters]\ns = [0.0, 1.5, 3.141592653589793]\n\
         h2 = [0.0, 0.0, 0.0]\nr0 = [0.1, 0.1, 0.1]\nf = [0.0, 0.0, 0.0]\nvarphi = [0.0, 0.0, 0.0]\n\
         Theta = [0.0, 0.0, 0.0]\ntheta1 = [-1.0, -1.0, -1.0]\ntheta2 = [2.0, 2.0, 2.0]\n"
    );
    let config = ModelConfig::parse(&text, "points.toml").map_err(|e| e.to_string())?;
    config
        .base_curve("points.toml")
        .map_err(|e| e.to_string())?;
    Ok(config)
}

#[test]
fn config_errors_name_the_key() {
    let (s, x, y) = ellipse_samples(7);
    let good = format!("kind = \"points\"\ns = {s:?}\nx = {x:?}\ny = {y:?}");
    assert!(config(&good).is_ok(), "{:?}", config(&good));
    let cases = [
        (
            format!("kind = \"points\"\ns = {s:?}\ny = {y:?}"),
            "base_curve.x: missing",
        ),
        (
            format!("{good}\na = 1.0"),
            "base_curve.a: does not belong to kind = \"points\"",
        ),
        (
            "kind = \"points\"\ns = [0.0, 1.0, 3.0]\nx = [0.0, 1.0, 0.0]\ny = [-1.0, 0.0, 1.0]"
                .to_string(),
            "base_curve.s: must run from the first to the last parameter knot",
        ),
        (
            format!("kind = \"points\"\ns = {s:?}\nx = [0.0, 1.0]\ny = {y:?}"),
            "base_curve.x: has 7 knots but 2 values",
        ),
        (
            "kind = \"ellipse\"\na = 1.0".to_string(),
            "base_curve.b: missing",
        ),
        (
            "kind = \"ellipse\"\na = 1.0\nb = -2.0".to_string(),
            "base_curve.b: must be a positive number",
        ),
        (
            format!("kind = \"ellipse\"\na = 1.0\nb = 1.0\nx = {x:?}"),
            "base_curve.x: does not belong",
        ),
        (
            "kind = \"spiral\"\na = 1.0\nb = 1.0".to_string(),
            "unknown variant `spiral`",
        ),
    ];
    for (text, expected) in cases {
        let err = config(&text).expect_err(&text);
        // file:line:column, or toml's own message with its line.
        let located = err
            .strip_prefix("points.toml:")
            .is_some_and(|rest| rest.starts_with(|c: char| c.is_ascii_digit()));
        assert!(located || err.contains("line"), "{err}");
        assert!(
            err.contains(expected),
            "{text}\n gave: {err}\n expected: {expected}"
        );
    }
}
