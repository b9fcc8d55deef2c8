//! Trajectories on generated peristome kernels: energy conservation on smooth and ribbed
//! models, and a tilted torus where symmetry fixes the answer.

use std::f64::consts::PI;

use peristome::kernels::Peristome;
use peristome_runtime::{
    run_trajectory, seed_surface, ModelConfig, Outcome, Seed, Settings, Surface, SurfaceKernels,
    Trajectory,
};

fn example(extra: &str) -> (Surface, Settings) {
    let (file, text) = peristome::presets::DEFAULT;
    let config = ModelConfig::parse(&format!("{text}\n{extra}"), file).unwrap();
    let settings = Settings::from_dynamics(&config.dynamics);
    (Surface::new(config, file, &Peristome).unwrap(), settings)
}

/// Relative energy drift on the scale of the larger of |E| and the kinetic energy at the end.
fn drift(surface: &Surface, t: &Trajectory) -> f64 {
    let mut jets = vec![0.0; surface.len()];
    surface.fill(t.end[0], &mut jets);
    let z = Peristome.position(&jets, t.end[0], t.end[1]).cartesian[2];
    let kinetic = t.energy_end - surface.config.dynamics.gravity * z;
    (t.energy_end - t.energy_start).abs() / t.energy_start.abs().max(kinetic).max(1e-6)
}

fn check_energy(surface: &Surface, settings: &Settings, stride: usize) -> (usize, u32) {
    let seeds = seed_surface(surface, &Peristome, 0.05, 100_000).unwrap();
    let mut checked = 0;
    let mut reflections = 0;
    for seed in seeds.iter().step_by(stride) {
        let t = run_trajectory(surface, &Peristome, *seed, settings);
        assert_ne!(t.outcome(), Outcome::Failed, "{seed:?}: {:?}", t.ending);
        let d = drift(surface, &t);
        assert!(d < 1e-8, "{seed:?}: relative drift {d:e}, {t:?}");
        checked += 1;
        reflections += t.reflections;
    }
    (checked, reflections)
}

#[test]
fn energy_is_conserved_on_the_smooth_example() {
    let (surface, settings) = example("");
    let (checked, reflections) = check_energy(&surface, &settings, 29);
    assert!(checked >= 20, "{checked}");
    eprintln!("smooth: {checked} seeds, {reflections} reflections");
}

#[test]
fn energy_is_conserved_on_a_ribbed_example() {
    let (surface, settings) = example("[ribs]\nheight = 0.01\nwavenumber = 40.0\nsharpness = 4");
    let (checked, reflections) = check_energy(&surface, &settings, 7);
    assert!(checked >= 20, "{checked}");
    eprintln!("ribbed: {checked} seeds, {reflections} reflections");
}

/// A tilted torus: circular base curve, constant tube radius, no flare, rotation or shift.
fn tilted_torus(knots: &[f64]) -> (Surface, Settings) {
    let list = |v: f64| {
        let items: Vec<String> = knots.iter().map(|_| format!("{v:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let s: Vec<String> = knots.iter().map(|k| format!("{k:?}")).collect();
    let text = format!(
        "name = \"tilted torus\"\n[base_curve]\nkind = \"ellipse\"\na = 1.0\nb = 1.0\n\
         [orientation]\ntilt = 0.6\n[parameters]\ns = [{}]\nh2 = {}\nr0 = {}\nf = {}\n\
         varphi = {}\nTheta = {}\ntheta1 = {}\ntheta2 = {}\n",
        s.join(", "),
        list(0.0),
        list(0.25),
        list(0.0),
        list(0.0),
        list(0.0),
        list(-1.4),
        list(2.6),
    );
    let config = ModelConfig::parse(&text, "tilted-torus.toml").unwrap();
    let settings = Settings::from_dynamics(&config.dynamics);
    (
        Surface::new(config, "tilted-torus.toml", &Peristome).unwrap(),
        settings,
    )
}

#[test]
fn a_seed_a_rounding_error_off_a_zero_state_runs_like_the_zero_state() {
    // Seeding along s = 0 can land on theta = 1.4e-16 instead of 0: the state is then zero on
    // the scale of atol but not exactly. It used to fail with "step size underflow" at t = 0.
    let (surface, settings) = example("");
    let exact = run_trajectory(&surface, &Peristome, Seed { s: 0.0, theta: 0.0 }, &settings);
    let off = Seed {
        s: 0.0,
        theta: 1.3877787807814457e-16,
    };
    let near = run_trajectory(&surface, &Peristome, off, &settings);
    assert_eq!(near.outcome(), exact.outcome(), "{:?}", near.ending);
    assert_ne!(near.outcome(), Outcome::Failed);
    assert!(
        (near.time - exact.time).abs() < 1e-8 * exact.time,
        "{near:?}"
    );
}

#[test]
fn seeds_on_the_symmetry_plane_stay_on_it() {
    // By symmetry a mass released on the plane slides within it. At the back (s = pi) the
    // plane is a ridge in s, an unstable equilibrium that amplifies rounding (x(pi) = sin(pi)
    // is 1.2e-16, not 0) by about e per time unit: a seed retained in the valley there leaves
    // the plane after some 30 time units and is mirrored back, as the other half would be.
    // Seeds that leave the surface before that stay on the plane.
    let (surface, settings) = tilted_torus(&[0.0, PI / 2.0, PI]);
    for s in [0.0, PI] {
        for theta in [-1.0, 0.0, 1.0, 2.0] {
            let t = run_trajectory(&surface, &Peristome, Seed { s, theta }, &settings);
            assert_ne!(
                t.outcome(),
                Outcome::Failed,
                "({s}, {theta}): {:?}",
                t.ending
            );
            assert!(drift(&surface, &t) < 1e-8, "({s}, {theta}): {t:?}");
            if t.time < 10.0 {
                assert!(
                    (t.end[0] - s).abs() < 1e-9,
                    "({s}, {theta}) drifted to s = {} by t = {}",
                    t.end[0],
                    t.time
                );
                assert_eq!(t.reflections, 0, "({s}, {theta})");
            }
        }
    }
}

#[test]
fn the_half_surface_with_reflections_matches_the_whole_ring() {
    // The whole ring runs from the back midline round the front and back again (s in
    // [-pi, pi]); folding it at the front midline s = 0 gives the half-surface [0, pi].
    let (half, settings) = tilted_torus(&[0.0, PI / 2.0, PI]);
    let (whole, _) = tilted_torus(&[-PI, 0.0, PI]);
    let seeds = seed_surface(&half, &Peristome, 0.1, 100_000).unwrap();
    let mut reflected = 0;
    for seed in seeds.iter().step_by(2) {
        if seed.s == 0.0 || seed.s == PI {
            continue;
        }
        let a = run_trajectory(&half, &Peristome, *seed, &settings);
        let b = run_trajectory(&whole, &Peristome, *seed, &settings);
        assert_eq!(a.outcome(), b.outcome(), "{seed:?}: {a:?} {b:?}");
        assert!(
            (a.time - b.time).abs() < 1e-6 * a.time.max(1.0),
            "{seed:?}: {} vs {}",
            a.time,
            b.time
        );
        assert!(
            (a.end[0] - b.end[0].abs()).abs() < 1e-6,
            "{seed:?}: s {} vs {}",
            a.end[0],
            b.end[0]
        );
        assert!((a.end[1] - b.end[1]).abs() < 1e-6, "{seed:?}");
        if a.reflections > b.reflections {
            reflected += 1;
        }
    }
    assert!(
        reflected >= 5,
        "only {reflected} trajectories reached the front midline"
    );
}
