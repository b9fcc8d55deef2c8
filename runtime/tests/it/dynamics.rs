//! Trajectories on the hand-written torus, where the motion is known: a pendulum's fall-in time
//! against an independent quadrature, energy through reflections, reflection against the
//! unfolded full ring, limits and failures, and thread-count independence.

use crate::support;

use std::f64::consts::{FRAC_PI_2, PI};

use peristome_runtime::{
    capture, run_from, run_trajectories, run_trajectory, Ending, Interface, Lcg, Metric, Normal,
    Outcome, Position, Seed, Settings, State, Surface, SurfaceKernels, Tangents, Trajectory,
};
use support::torus::{config_with, Torus};

const BIG: f64 = 3.0;
const TUBE: f64 = 1.0;

fn torus(knots: &[f64], edges: (f64, f64), extra: &str) -> (Surface, Settings) {
    let config = config_with(BIG, TUBE, knots, edges, extra);
    let settings = Settings::from_dynamics(&config.dynamics);
    let surface = Surface::new(config, "torus.toml", &Torus).unwrap();
    (surface, settings)
}

fn half_ring(edges: (f64, f64)) -> (Surface, Settings) {
    torus(&[0.0, 1.5, PI], edges, "")
}

/// Relative energy drift, on the scale of the energy and the kinetic energy at the end.
fn drift(t: &Trajectory) -> f64 {
    let [s, theta, sd, td] = t.end;
    let kinetic = 0.5 * ((BIG - TUBE * theta.cos()).powi(2) * sd * sd + TUBE * TUBE * td * td);
    let _ = s;
    (t.energy_end - t.energy_start).abs() / t.energy_start.abs().max(kinetic).max(1e-3)
}

/// Composite Simpson on [a, b] with n (even) intervals.
fn simpson(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for k in 1..n {
        sum += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn a_mass_at_rest_swings_down_the_tube_like_a_pendulum() {
    // With s' = 0 the torus equations reduce to r theta'' = -g cos(theta): released at theta0
    // the mass reaches theta1 = -1 at t = integral of dtheta / sqrt((2g/r)(sin theta0 - sin theta)).
    let (surface, settings) = half_ring((-1.0, 2.0));
    for theta0 in [0.3, 1.0, 1.5] {
        let t = run_trajectory(
            &surface,
            &Torus,
            Seed {
                s: 1.0,
                theta: theta0,
            },
            &settings,
        );
        assert_eq!(t.ending, Ending::FellIn, "theta0 = {theta0}");
        // theta = theta0 - u^2 removes the inverse square root at the release point.
        let upper = (theta0 + 1.0).sqrt();
        let expected = simpson(0.0, upper, 20_000, |u| {
            let gap = theta0.sin() - (theta0 - u * u).sin();
            if u == 0.0 {
                2.0 / (2.0 * theta0.cos() / TUBE).sqrt()
            } else {
                2.0 * u / (2.0 * gap / TUBE).sqrt()
            }
        });
        assert!(
            (t.time - expected).abs() < 1e-8 * expected,
            "theta0 = {theta0}: fell in at {} expected {expected}",
            t.time
        );
        assert!((t.end[1] + 1.0).abs() < 1e-9, "end theta {}", t.end[1]);
        assert_eq!(t.end[0], 1.0, "s' stays zero, so s does not move");
        assert_eq!(t.reflections, 0);
    }
}

/// Random states near the bottom of the tube (theta = -pi/2), moving round the ring.
fn random_states(count: usize, seed: u64) -> Vec<State> {
    let mut rng = Lcg(seed);
    (0..count)
        .map(|_| {
            [
                0.05 + 3.0 * rng.next_f64(),
                -2.2 + 1.3 * rng.next_f64(),
                1.2 * rng.next_f64() - 0.6,
                0.6 * rng.next_f64() - 0.3,
            ]
        })
        .collect()
}

#[test]
fn energy_is_conserved_through_reflections() {
    let (surface, settings) = half_ring((-2.5, 2.0));
    let mut reflected = 0;
    let mut worst: f64 = 0.0;
    for y0 in random_states(40, 7) {
        let t = run_from(&surface, &Torus, y0, &settings);
        assert_ne!(t.outcome(), Outcome::Failed, "{y0:?}: {:?}", t.ending);
        reflected += t.reflections;
        worst = worst.max(drift(&t));
        assert!(
            drift(&t) < 1e-8,
            "{y0:?}: drift {} after {} reflections",
            drift(&t),
            t.reflections
        );
    }
    assert!(
        reflected > 40,
        "the test should exercise reflections, saw {reflected}"
    );
    eprintln!("worst relative energy drift {worst:.2e} over {reflected} reflections");
}

/// Folds an angle on the full ring into the half-ring [0, pi].
fn fold(s: f64) -> f64 {
    let r = s.rem_euclid(2.0 * PI);
    if r > PI {
        2.0 * PI - r
    } else {
        r
    }
}

#[test]
fn reflecting_at_the_ends_is_the_same_as_running_on_the_whole_ring() {
    let edges = (-2.5, 2.0);
    let (half, mut settings) = half_ring(edges);
    let (full, _) = torus(&[-40.0 * PI, 0.0, 40.0 * PI], edges, "");
    settings.t_max = 30.0;
    let mut compared = 0;
    for y0 in random_states(30, 11) {
        let a = run_from(&half, &Torus, y0, &settings);
        let b = run_from(&full, &Torus, y0, &settings);
        assert_eq!(b.reflections, 0, "the full ring is long enough");
        assert_eq!(a.outcome(), b.outcome(), "{y0:?}");
        assert!(
            (a.time - b.time).abs() < 1e-6,
            "{y0:?}: {} vs {}",
            a.time,
            b.time
        );
        assert!(
            (a.end[0] - fold(b.end[0])).abs() < 1e-6,
            "{y0:?}: s {} vs {}",
            a.end[0],
            b.end[0]
        );
        assert!((a.end[1] - b.end[1]).abs() < 1e-6, "{y0:?}");
        assert!((a.end[3] - b.end[3]).abs() < 1e-6, "{y0:?}");
        if a.reflections > 0 {
            compared += 1;
        }
    }
    assert!(compared > 10, "only {compared} trajectories reflected");
}

#[test]
fn a_start_on_the_plane_is_not_reflected_again_and_again() {
    let (surface, settings) = half_ring((-1.0, 2.0));
    for s in [0.0, PI] {
        // At rest on the plane: it never leaves it.
        let t = run_trajectory(&surface, &Torus, Seed { s, theta: 1.2 }, &settings);
        assert_eq!(t.ending, Ending::FellIn);
        assert_eq!(t.reflections, 0);
        assert_eq!(t.end[0], s);
        // Moving away from the plane: no reflection.
        let inward = if s == 0.0 { 0.3 } else { -0.3 };
        let t = run_from(&surface, &Torus, [s, 1.2, inward, 0.0], &settings);
        assert_eq!(t.reflections, 0, "s = {s}: {:?}", t.ending);
        // Moving out through the plane: reflected once at the start.
        let t = run_from(&surface, &Torus, [s, 1.2, -inward, 0.0], &settings);
        assert!(t.reflections >= 1, "s = {s}");
        assert!(
            t.end[0] >= 0.0 && t.end[0] <= PI,
            "s = {s}: ended at {}",
            t.end[0]
        );
    }
}

#[test]
fn a_pendulum_between_the_edges_is_retained_at_t_max() {
    // Released at theta = -1, it swings to -pi + 1 ~ -2.14 and back, never reaching -2.5 or 2.
    let (surface, mut settings) = half_ring((-2.5, 2.0));
    settings.t_max = 50.0;
    let t = run_trajectory(
        &surface,
        &Torus,
        Seed {
            s: 1.0,
            theta: -1.0,
        },
        &settings,
    );
    assert_eq!(t.ending, Ending::TimeLimit);
    assert_eq!(t.outcome(), Outcome::Retained);
    assert_eq!(t.time, 50.0);
    assert!(drift(&t) < 1e-8);
}

#[test]
fn too_many_reflections_count_as_retained() {
    let (surface, mut settings) = half_ring((-2.5, 2.0));
    settings.max_reflections = 3;
    let t = run_from(&surface, &Torus, [1.0, -FRAC_PI_2, 0.3, 0.0], &settings);
    assert_eq!(t.ending, Ending::ReflectionLimit);
    assert_eq!(t.outcome(), Outcome::Retained);
    assert_eq!(t.reflections, 4);
}

#[test]
fn a_crossing_out_and_back_inside_one_step_is_caught() {
    // Released at rest at theta0 the pendulum turns at -pi - theta0 on the far side of the
    // bottom. With the inside edge 0.001 short of that turning point, the mass dips past the
    // edge for about 0.12 time units and comes back: it has fallen in.
    let edge = -2.2;
    let theta0 = -PI - edge + 0.001;
    let (surface, mut settings) = half_ring((edge, 2.0));
    let seed = Seed {
        s: 1.0,
        theta: theta0,
    };
    let tight = run_trajectory(&surface, &Torus, seed, &settings);
    assert_eq!(tight.ending, Ending::FellIn);
    // With a loose tolerance the steps are longer than the excursion, so one step starts and
    // ends on the surface with the crossing inside it.
    settings.rtol = 1e-4;
    settings.atol = 1e-4;
    let loose = run_trajectory(&surface, &Torus, seed, &settings);
    assert_eq!(loose.ending, Ending::FellIn, "{loose:?}");
    // Loose steps place the crossing less precisely, but well before a second swing.
    assert!(
        (loose.time - tight.time).abs() < 0.05,
        "{} vs {}",
        loose.time,
        tight.time
    );
}

/// A torus kernel whose acceleration turns to NaN or panics past a given theta.
struct Broken {
    at: f64,
    panics: bool,
}

impl SurfaceKernels for Broken {
    fn interface(&self) -> &'static Interface {
        Torus.interface()
    }
    fn axes(&self, jets: &[f64], s: f64, theta: f64) -> [[f64; 3]; 3] {
        Torus.axes(jets, s, theta)
    }
    fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position {
        Torus.position(jets, s, theta)
    }
    fn tangents(&self, jets: &[f64], s: f64, theta: f64) -> Tangents {
        Torus.tangents(jets, s, theta)
    }
    fn metric(&self, jets: &[f64], s: f64, theta: f64) -> Metric {
        Torus.metric(jets, s, theta)
    }
    fn normal(&self, jets: &[f64], s: f64, theta: f64) -> Normal {
        Torus.normal(jets, s, theta)
    }
    fn accel(&self, jets: &[f64], s: f64, theta: f64, sd: f64, td: f64) -> [f64; 2] {
        if theta < self.at {
            assert!(!self.panics, "kernel blew up at theta = {theta}");
            return [f64::NAN, f64::NAN];
        }
        Torus.accel(jets, s, theta, sd, td)
    }
    fn energy(&self, jets: &[f64], s: f64, theta: f64, sd: f64, td: f64) -> f64 {
        Torus.energy(jets, s, theta, sd, td)
    }
}

#[test]
fn failures_are_recorded_with_their_reason_and_do_not_stop_the_batch() {
    let (surface, settings) = half_ring((-1.0, 2.0));
    // The first seed slides down into the broken region; the second slides up and off the
    // outside edge without touching it.
    let seeds = [Seed { s: 1.0, theta: 1.0 }, Seed { s: 1.0, theta: 1.9 }];
    let nan = Broken {
        at: 0.9,
        panics: false,
    };
    let runs = run_trajectories(&surface, &nan, &seeds, &settings).unwrap();
    assert_eq!(runs[0].ending, Ending::NonFinite);
    assert_eq!(runs[0].outcome(), Outcome::Failed);
    assert!(runs[0].ending.reason().contains("non-finite"));
    assert_eq!(runs[1].ending, Ending::FellOut);
    let panics = Broken {
        at: 0.9,
        panics: true,
    };
    let runs = run_trajectories(&surface, &panics, &seeds, &settings).unwrap();
    assert!(
        matches!(&runs[0].ending, Ending::Panic(m) if m.contains("blew up")),
        "{:?}",
        runs[0].ending
    );
    assert_eq!(runs[0].outcome(), Outcome::Failed);
    assert_eq!(runs[1].ending, Ending::FellOut);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let (surface, settings) = half_ring((-1.2, 2.0));
    let seeds: Vec<Seed> = random_states(24, 3)
        .iter()
        .map(|y| Seed {
            s: y[0],
            theta: y[1],
        })
        .collect();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| capture(&surface, &Torus, &seeds, &settings).unwrap())
    };
    let (one, three) = (run(1), run(3));
    assert_eq!(one, three);
    assert_eq!(one.counts.total(), seeds.len());
    let percent: f64 = Outcome::ALL.iter().map(|o| one.counts.percent(*o)).sum();
    assert!((percent - 100.0).abs() < 1e-12);
    // A of the strip theta in [-1.2, 2], s in [0, pi]: r (R (theta2 - theta1) - r (sin theta2 -
    // sin theta1)) pi.
    let area = TUBE * (BIG * 3.2 - TUBE * (2.0f64.sin() - (-1.2f64).sin())) * PI;
    assert!((one.area.value - area).abs() < 1e-10 * area);
    let fraction = one.counts.fell_in as f64 / seeds.len() as f64;
    assert!((one.area_in.value - fraction * area).abs() < 1e-10 * area);
    // Its error: the binomial standard error of the fraction, by hand, times A, with A's own
    // quadrature error in quadrature (all that is left when every seed falls in, as here).
    let by_hand = (area * (fraction * (1.0 - fraction) / seeds.len() as f64).sqrt())
        .hypot(fraction * one.area.error);
    assert!(
        (one.area_in.error - by_hand).abs() < 1e-6 * by_hand + 1e-15,
        "{} vs {by_hand} ({:?})",
        one.area_in.error,
        one.counts
    );
    let p_out = one.counts.fell_out as f64 / seeds.len() as f64;
    let out_by_hand = 100.0 * (p_out * (1.0 - p_out) / seeds.len() as f64).sqrt();
    assert!((one.counts.percent_error(Outcome::Out) - out_by_hand).abs() < 1e-12);
}

#[test]
fn a_recorded_path_is_sampled_evenly_and_keeps_the_energy() {
    let (surface, settings) = half_ring((-2.5, 2.0));
    let y0 = [1.0, -1.2, 0.5, 0.1];
    let (t, path) = peristome_runtime::run_recorded(&surface, &Torus, y0, &settings, 0.05);
    // Recording evaluates the dense output of every step, and changes nothing else.
    let plain = run_from(&surface, &Torus, y0, &settings);
    assert!(t.rhs_evaluations > plain.rhs_evaluations);
    assert_eq!(
        Trajectory {
            rhs_evaluations: plain.rhs_evaluations,
            ..t.clone()
        },
        plain
    );
    assert_eq!(path[0], (0.0, y0));
    assert_eq!(*path.last().unwrap(), (t.time, t.end));
    for w in path.windows(2) {
        assert!(
            w[1].0 >= w[0].0 && w[1].0 - w[0].0 <= 0.05 + 1e-12,
            "{:?}",
            (w[0].0, w[1].0)
        );
    }
    assert!(path.len() as f64 >= t.time / 0.05);
    for (_, y) in &path {
        let jets = [TUBE, 0.0, -BIG];
        let e = Torus.energy(&jets, y[0], y[1], y[2], y[3]);
        assert!(
            (e - t.energy_start).abs() < 1e-8,
            "energy {e} vs {}",
            t.energy_start
        );
        assert!(
            y[0] >= -1e-9 && y[0] <= PI + 1e-9,
            "s = {} left the half-ring",
            y[0]
        );
    }
}

#[test]
fn grazing_turns_past_an_edge_are_caught_at_every_margin() {
    // The pendulum turns at -pi - theta0, past the inside edge by `margin`: it has fallen in,
    // however thin the excursion, at tight and loose tolerances.
    let edge = -2.2;
    let (surface, base) = half_ring((edge, 2.0));
    for tol in [1e-10, 1e-6] {
        for margin in [1e-8, 2e-8, 1e-7, 1e-6, 5e-6, 1e-4] {
            let mut settings = base;
            settings.rtol = tol;
            settings.atol = tol;
            let seed = Seed {
                s: 1.0,
                theta: -PI - edge + margin,
            };
            let t = run_trajectory(&surface, &Torus, seed, &settings);
            assert_eq!(
                t.ending,
                Ending::FellIn,
                "tol {tol:e}, margin {margin:e}: {t:?}"
            );
        }
    }
}

#[test]
fn a_start_just_past_the_inside_edge_falls_in_at_once() {
    let (surface, settings) = half_ring((-1.0, 2.0));
    let t = run_from(&surface, &Torus, [1.0, -1.0 - 1e-12, 0.0, 0.0], &settings);
    assert_eq!(t.ending, Ending::FellIn);
    assert_eq!(t.time, 0.0);
}

/// Torus geometry with a constant push towards the plane s = 0 and a slow fall in theta:
/// s'' = -1, theta'' = -0.1, so a mass bounces on the plane like a ball on the floor.
struct Push;

impl SurfaceKernels for Push {
    fn interface(&self) -> &'static Interface {
        Torus.interface()
    }
    fn axes(&self, jets: &[f64], s: f64, theta: f64) -> [[f64; 3]; 3] {
        Torus.axes(jets, s, theta)
    }
    fn position(&self, j: &[f64], s: f64, t: f64) -> Position {
        Torus.position(j, s, t)
    }
    fn tangents(&self, j: &[f64], s: f64, t: f64) -> Tangents {
        Torus.tangents(j, s, t)
    }
    fn metric(&self, j: &[f64], s: f64, t: f64) -> Metric {
        Torus.metric(j, s, t)
    }
    fn normal(&self, j: &[f64], s: f64, t: f64) -> Normal {
        Torus.normal(j, s, t)
    }
    fn accel(&self, _: &[f64], _: f64, _: f64, _: f64, _: f64) -> [f64; 2] {
        [-1.0, -0.1]
    }
    fn energy(&self, j: &[f64], s: f64, t: f64, sd: f64, td: f64) -> f64 {
        Torus.energy(j, s, t, sd, td)
    }
}

#[test]
fn a_mass_bouncing_on_the_plane_is_reflected_every_time() {
    // From s0 at rest: theta = -0.05 t^2 reaches -1 at t = sqrt(20); each bounce takes
    // 2 sqrt(2 s0), and s never exceeds s0 (the reflections are elastic in s).
    let (surface, mut settings) = half_ring((-1.0, 2.0));
    settings.max_reflections = 100_000;
    for s0 in [1e-3f64, 0.05, 0.5] {
        let (t, path) =
            peristome_runtime::run_recorded(&surface, &Push, [s0, 0.0, 0.0, 0.0], &settings, 1e-3);
        assert_eq!(t.ending, Ending::FellIn, "s0 = {s0}: {t:?}");
        assert!(
            (t.time - 20f64.sqrt()).abs() < 1e-8,
            "s0 = {s0}: t = {}",
            t.time
        );
        let bounces = (20f64.sqrt() / (2.0 * (2.0 * s0).sqrt()) + 0.5).floor() as u32;
        assert!(
            t.reflections.abs_diff(bounces) <= 1,
            "s0 = {s0}: {} reflections, expected {bounces}",
            t.reflections
        );
        for (time, y) in &path {
            assert!(
                y[0] >= -1e-8 && y[0] <= s0 + 1e-8,
                "s0 = {s0}: s = {} at t = {time}",
                y[0]
            );
        }
    }
}

#[test]
fn a_panic_in_one_lane_leaves_the_trajectories_beside_it_as_the_scalar_path_runs_them() {
    let (surface, settings) = half_ring((-1.0, 2.0));
    // Seeds below theta = 1.05 slide into the broken region; those above slide off the
    // outside edge: the lanes hold both kinds at once.
    let seeds: Vec<Seed> = (0..12)
        .map(|i| Seed {
            s: 0.5 + 0.1 * f64::from(i),
            theta: if i % 3 == 0 { 1.0 } else { 1.9 },
        })
        .collect();
    let panics = Broken {
        at: 0.9,
        panics: true,
    };
    let runs = run_trajectories(&surface, &panics, &seeds, &settings).unwrap();
    for (i, (seed, run)) in seeds.iter().zip(&runs).enumerate() {
        assert_eq!(run.seed, *seed);
        if i % 3 == 0 {
            assert!(matches!(&run.ending, Ending::Panic(m) if m.contains("blew up")));
        } else {
            let scalar = run_trajectory(&surface, &panics, *seed, &settings);
            assert_eq!(run.ending, Ending::FellOut, "seed {i}");
            assert_eq!(run.time.to_bits(), scalar.time.to_bits(), "seed {i}");
            assert_eq!(run.end.map(f64::to_bits), scalar.end.map(f64::to_bits));
            assert_eq!(run.rhs_evaluations, scalar.rhs_evaluations, "seed {i}");
        }
    }
}
