//! DOP853 against a linear system with a known solution: global accuracy, the 7th-order dense
//! output everywhere inside a step (not only at its midpoint), and the 8th order of the method.

use peristome_runtime::{Dop853, State, Step};

/// y0'' = -y0, y1'' = -4 y1 as a first-order system.
fn rhs(y: &State) -> State {
    [y[2], y[3], -y[0], -4.0 * y[1]]
}

fn exact(t: f64) -> State {
    [t.cos(), (2.0 * t).sin(), -t.sin(), 2.0 * (2.0 * t).cos()]
}

fn max_error(a: &State, b: &State) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn adaptive_steps_and_dense_output_match_the_exact_solution() {
    let mut f = rhs;
    let mut solver = Dop853::new(&mut f, 0.0, exact(0.0), 10.0, 1e-10, 1e-12);
    let mut worst_dense: f64 = 0.0;
    let mut steps = 0;
    while solver.t() < 10.0 {
        let t = solver.t();
        if t + solver.h() > 10.0 {
            solver.set_h(10.0 - t);
        }
        match solver.step(&mut f) {
            Step::Accepted => steps += 1,
            Step::Rejected => continue,
            Step::NonFinite => panic!("non-finite at t = {t}"),
        }
        let (t0, t1) = (solver.t_prev(), solver.t());
        for k in 1..10 {
            let tau = k as f64 / 10.0;
            let tm = t0 + tau * (t1 - t0);
            let y = solver.interpolate(&mut f, tm);
            worst_dense = worst_dense.max(max_error(&y, &exact(tm)));
        }
    }
    let end = max_error(solver.y(), &exact(10.0));
    assert!(end < 1e-8, "error at t = 10: {end:e}");
    assert!(
        worst_dense < 1e-8,
        "worst dense-output error {worst_dense:e}"
    );
    assert!(steps > 10 && steps < 400, "{steps} steps");
}

/// The error at t = 1 after n equal steps.
fn fixed_step_error(n: usize) -> f64 {
    let mut f = rhs;
    // Tolerances so loose that every step is accepted.
    let mut solver = Dop853::new(&mut f, 0.0, exact(0.0), 1.0, 1e3, 1e3);
    let h = 1.0 / n as f64;
    for _ in 0..n {
        solver.set_h(h);
        assert_eq!(solver.step(&mut f), Step::Accepted);
    }
    max_error(solver.y(), &exact(1.0))
}

#[test]
fn the_method_is_of_eighth_order() {
    let (coarse, fine) = (fixed_step_error(4), fixed_step_error(8));
    let order = (coarse / fine).log2();
    assert!(
        order > 7.5 && order < 9.0,
        "observed order {order} ({coarse:e} -> {fine:e})"
    );
}

#[test]
fn a_non_finite_right_hand_side_is_reported() {
    let mut f = |y: &State| if y[0] < 0.5 { [f64::NAN; 4] } else { rhs(y) };
    let mut solver = Dop853::new(&mut f, 0.0, exact(0.0), 10.0, 1e-10, 1e-12);
    let mut last = Step::Accepted;
    for _ in 0..10_000 {
        last = solver.step(&mut f);
        if last == Step::NonFinite {
            break;
        }
    }
    assert_eq!(last, Step::NonFinite);
    assert!(solver.t() < 1.1, "y0 = cos t falls below 0.5 at t = 1.047");
}

#[test]
fn a_trial_step_that_strays_into_nan_is_retried_shorter() {
    // Finite only near the solution (|y| < 3): a first step of 50 time units strays out of it,
    // and must be retried shorter rather than end the integration.
    let mut f = |y: &State| {
        if y.iter().any(|v| v.abs() > 3.0) {
            [f64::NAN; 4]
        } else {
            rhs(y)
        }
    };
    let mut solver = Dop853::new(&mut f, 0.0, exact(0.0), 100.0, 1e-10, 1e-12);
    solver.set_h(50.0);
    let mut rejected = 0;
    while solver.t() < 1.0 {
        if solver.t() + solver.h() > 1.0 {
            solver.set_h(1.0 - solver.t());
        }
        match solver.step(&mut f) {
            Step::Accepted => {}
            Step::Rejected => rejected += 1,
            Step::NonFinite => panic!("gave up at t = {}", solver.t()),
        }
    }
    assert!(rejected >= 1);
    assert!(max_error(solver.y(), &exact(1.0)) < 1e-8);
}
