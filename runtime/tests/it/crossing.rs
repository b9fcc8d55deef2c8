//! The crossing search alone: dips narrower than the sample spacing, gaps whose Hermite model
//! is nearly a parabola, and starts already past an edge.

use peristome_runtime::{first_crossing, Lcg, StepEnds};

fn ends_of(t0: f64, t1: f64, g: impl Fn(f64) -> f64, dg: impl Fn(f64) -> f64) -> StepEnds {
    StepEnds {
        t0,
        t1,
        g0: g(t0),
        rate0: dg(t0),
        g1: g(t1),
        rate1: dg(t1),
    }
}

#[test]
fn a_dip_between_two_samples_is_found() {
    // Below zero only on (0.52, 0.54): both neighbouring samples (0.5, 0.5625) are positive.
    let g = |t: f64| (t - 0.53f64).powi(2) - 1e-4;
    let ends = ends_of(0.0, 1.0, g, |t| 2.0 * (t - 0.53));
    let hit = first_crossing(&ends, g).expect("the dip is found");
    assert!((hit - 0.52).abs() < 1e-12, "{hit}");
}

#[test]
fn nearly_parabolic_gaps_keep_their_minimum() {
    // Quadratic dips on shifted intervals: the Hermite model's cubic coefficient is rounding
    // noise, and a textbook quadratic formula loses the stationary point.
    let mut rng = Lcg(5);
    for _ in 0..20_000 {
        let t0 = 10.0 * rng.next_f64();
        let h = 0.01 + rng.next_f64();
        let tm = t0 + h * (0.2 + 0.6 * rng.next_f64());
        let depth = 0.02 * h * h;
        let g = move |t: f64| (t - tm) * (t - tm) - depth;
        let ends = ends_of(t0, t0 + h, g, move |t| 2.0 * (t - tm));
        let hit = first_crossing(&ends, g).unwrap_or_else(|| panic!("missed {ends:?}"));
        assert!(
            (hit - (tm - depth.sqrt())).abs() < 1e-9 * (1.0 + t0),
            "{ends:?}: {hit}"
        );
    }
}

#[test]
fn a_start_past_the_edge_crosses_at_once_and_a_clear_step_not_at_all() {
    let g = |t: f64| t - 2.0;
    assert_eq!(first_crossing(&ends_of(0.0, 1.0, g, |_| 1.0), g), Some(0.0));
    let g = |t: f64| 1.0 + t;
    assert_eq!(first_crossing(&ends_of(0.0, 1.0, g, |_| 1.0), g), None);
}

#[test]
fn a_step_with_two_interior_stationary_points_and_no_crossing_is_sampled_whole() {
    // g = 1 + 14 tau (tau - 1/2)(tau - 1): a cubic (the Hermite model is exact) with a maximum
    // of 1.67 and a minimum of 0.33 inside the step, never below zero. Every sample is taken
    // (15 uniform, 2 stationary, the end); an array one short of that panicked here.
    let g = |t: f64| 1.0 + 14.0 * t * (t - 0.5) * (t - 1.0);
    let dg = |t: f64| 14.0 * (3.0 * t * t - 3.0 * t + 0.5);
    let ends = ends_of(0.0, 1.0, g, dg);
    assert_eq!(first_crossing(&ends, g), None);
    // Lowered by 0.4, the minimum dips below zero and is found.
    let low = |t: f64| g(t) - 0.4;
    let ends = ends_of(0.0, 1.0, low, dg);
    let t = first_crossing(&ends, low).expect("the dip crosses");
    assert!(low(t).abs() < 1e-9 && t > 0.5 && t < 0.79, "{t}");
}
