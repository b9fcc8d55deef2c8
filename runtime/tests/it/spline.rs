//! Splines and arc length against exact answers.

use peristome_runtime::{ArcLength, BaseCurve, EndCondition, Spline, SplineError};
use proptest::prelude::*;

const ENDS: [EndCondition; 3] = [
    EndCondition::Clamped,
    EndCondition::NotAKnot,
    EndCondition::Natural,
];

fn knots_and_values() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (2usize..9).prop_flat_map(|n| {
        (
            proptest::collection::vec(0.1..1.0f64, n),
            proptest::collection::vec(-2.0..2.0f64, n),
        )
            .prop_map(|(gaps, values)| {
                let mut s = 0.0;
                let knots = gaps.iter().map(|g| {
                    s += g;
                    s
                });
                (knots.collect(), values)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn interpolates_the_knots_and_derivatives_match_differences((knots, values) in knots_and_values(), t in 0.0..1.0f64) {
        for end in ENDS {
            let sp = Spline::new(&knots, &values, end).unwrap();
            for (k, v) in knots.iter().zip(&values) {
                prop_assert!((sp.value(*k) - v).abs() < 1e-12);
            }
            let s = knots[0] + t * (knots[knots.len() - 1] - knots[0]);
            let h = 1e-6;
            let (jp, jm, j) = (sp.jet(s + h), sp.jet(s - h), sp.jet(s));
            for order in 0..3 {
                let fd = (jp[order] - jm[order]) / (2.0 * h);
                // A knot between s - h and s + h makes the third derivative jump.
                if order < 2 || !knots.iter().any(|k| (k - s).abs() < 2.0 * h) {
                    prop_assert!((j[order + 1] - fd).abs() < 1e-5 * (1.0 + fd.abs()), "order {}: {} vs {fd}", order + 1, j[order + 1]);
                }
            }
        }
    }

    #[test]
    fn end_conditions_hold((knots, values) in knots_and_values()) {
        let (a, b) = (knots[0], knots[knots.len() - 1]);
        let clamped = Spline::new(&knots, &values, EndCondition::Clamped).unwrap();
        prop_assert!(clamped.jet(a)[1].abs() < 1e-10 && clamped.jet(b)[1].abs() < 1e-10);
        let natural = Spline::new(&knots, &values, EndCondition::Natural).unwrap();
        if knots.len() > 2 {
            prop_assert!(natural.jet(a)[2].abs() < 1e-10 && natural.jet(b)[2].abs() < 1e-10);
        }
    }
}

#[test]
fn not_a_knot_reproduces_a_cubic() {
    let p = |s: f64| 0.3 - s + 0.5 * s * s - 0.25 * s * s * s;
    let knots = [0.0, 0.4, 1.1, 1.5, 2.3, 3.0];
    let values: Vec<f64> = knots.iter().map(|&s| p(s)).collect();
    let sp = Spline::new(&knots, &values, EndCondition::NotAKnot).unwrap();
    for s in [0.1, 0.77, 1.9, 2.95] {
        let [v, d1, d2, d3] = sp.jet(s);
        assert!((v - p(s)).abs() < 1e-12);
        assert!((d1 - (-1.0 + s - 0.75 * s * s)).abs() < 1e-11);
        assert!((d2 - (1.0 - 1.5 * s)).abs() < 1e-10);
        assert!((d3 + 1.5).abs() < 1e-9);
    }
}

#[test]
fn bad_tables_are_errors() {
    assert_eq!(
        Spline::new(&[0.0], &[1.0], EndCondition::Clamped),
        Err(SplineError::TooFewKnots(1))
    );
    assert_eq!(
        Spline::new(&[0.0, 1.0], &[1.0], EndCondition::Clamped),
        Err(SplineError::Lengths {
            knots: 2,
            values: 1
        })
    );
    assert_eq!(
        Spline::new(&[0.0, 1.0, 1.0], &[1.0, 2.0, 3.0], EndCondition::Natural),
        Err(SplineError::NotIncreasing {
            index: 2,
            value: 1.0
        })
    );
    assert_eq!(
        Spline::new(&[0.0, 1.0], &[f64::NAN, 2.0], EndCondition::Natural),
        Err(SplineError::NotFinite { index: 0 })
    );
}

#[test]
fn arc_length_of_a_circle_is_radius_times_angle() {
    let circle = BaseCurve::Ellipse { a: 1.7, b: 1.7 };
    let lambda = ArcLength::new(&circle, 0.0, std::f64::consts::PI, 512);
    for s in [0.0, 0.3, 1.234, 2.9, std::f64::consts::PI] {
        assert!(
            (lambda.value(s) - 1.7 * s).abs() < 1e-13,
            "{}",
            lambda.value(s)
        );
    }
}

#[test]
fn arc_length_of_an_ellipse_matches_fine_quadrature() {
    let ellipse = BaseCurve::Ellipse { a: 1.0, b: 1.5 };
    let lambda = ArcLength::new(&ellipse, 0.0, std::f64::consts::PI, 4096);
    // Composite Simpson with 200,000 panels as the reference.
    let reference = |s: f64| {
        let n = 200_000;
        let h = s / n as f64;
        let f = |u: f64| ellipse.speed(u);
        let mut sum = f(0.0) + f(s);
        for i in 1..n {
            sum += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    };
    for s in [0.5, 1.6, 3.0] {
        assert!((lambda.value(s) - reference(s)).abs() < 1e-11);
    }
}
