//! The lane-batched integrator against the scalar one in the same build, as minimum and median
//! over interleaved rounds (on a shared machine the minimum is the code's cost, the median what
//! a user sees):
//! - one right-hand side (the jets, then the accel) at eight points of the example, on the scalar
//!   path (one point per call, as `run_trajectory` calls it) and in lanes (the eight points in one
//!   call, per point);
//! - the whole example surface (1,020 seeds at delta 0.05, rtol 1e-10) on one thread, its
//!   trajectories only: seed after seed on the scalar path, and in lanes as `capture` runs them.

mod common;

use std::hint::black_box;
use std::time::Instant;

use common::example;
use peristome::kernels::Peristome;
use peristome_runtime::{
    run_trajectories, run_trajectory, seed_surface, Lanes, SurfaceKernels, LANES,
};

/// Nanoseconds per call of `f`, over `calls` calls.
fn round(calls: u32, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    for _ in 0..calls {
        f();
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(calls)
}

fn report(what: &str, unit: f64, unit_name: &str, times: &mut [f64]) {
    times.sort_by(f64::total_cmp);
    let at = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize] / unit;
    println!(
        "  {what:<44} min {:>9.2}  median {:>9.2} {unit_name}",
        times[0] / unit,
        at(0.5)
    );
}

fn main() {
    // `cargo test --benches` runs this without `--bench`: a quick pass only.
    let rounds = if std::env::args().any(|a| a == "--bench") {
        200
    } else {
        2
    };
    let (surface, settings) = example();
    let kernels = &Peristome;
    // Points of the example's trajectories: different pieces of the splines, moving (four, and
    // the same four shifted along s).
    let four: [[f64; 4]; 4] = [
        [0.3, -0.9, 0.05, 0.8],
        [1.1, 0.4, 0.2, -0.3],
        [2.0, -0.2, -0.4, 1.1],
        [2.9, 0.7, 0.1, -0.6],
    ];
    let points: [[f64; 4]; LANES] = std::array::from_fn(|l| {
        let [s, t, sd, td] = four[l % 4];
        [s + 0.07 * (l / 4) as f64, t, sd, td]
    });
    let lane = |i: usize| -> Lanes { std::array::from_fn(|l| points[l][i]) };
    let (s, theta, sdot, thetadot) = (lane(0), lane(1), lane(2), lane(3));
    let mut jets = vec![0.0; surface.len()];
    surface.fill_constants(&mut jets);
    let mut jets_lanes = vec![[0.0; LANES]; surface.len()];
    surface.fill_constants_lanes(&mut jets_lanes);
    let seeds = seed_surface(&surface, kernels, 0.05, 1_000_000).unwrap();
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let rhs: u64 = seeds
        .iter()
        .map(|&seed| run_trajectory(&surface, kernels, seed, &settings).rhs_evaluations)
        .sum();
    let in_lanes: u64 = one_thread
        .install(|| run_trajectories(&surface, kernels, &seeds, &settings))
        .unwrap()
        .iter()
        .map(|t| t.rhs_evaluations)
        .sum();
    assert_eq!(in_lanes, rhs, "the lanes take the scalar path's steps");
    let (mut scalar_rhs, mut lanes_rhs) = (Vec::new(), Vec::new());
    let (mut scalar_surface, mut lanes_surface) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        scalar_rhs.push(round(2000, || {
            for p in &points {
                let (s, theta) = (black_box(p[0]), black_box(p[1]));
                black_box(kernels.rhs(&surface, &mut jets, s, theta, p[2], p[3]));
            }
        }));
        lanes_rhs.push(round(2000, || {
            surface.fill_varying_lanes(black_box(s), &mut jets_lanes);
            black_box(kernels.accel_lanes(&jets_lanes, s, black_box(theta), sdot, thetadot));
        }));
        scalar_surface.push(round(1, || {
            for &seed in &seeds {
                black_box(run_trajectory(&surface, kernels, seed, &settings));
            }
        }));
        lanes_surface.push(round(1, || {
            one_thread.install(|| {
                black_box(run_trajectories(&surface, kernels, &seeds, &settings).unwrap());
            })
        }));
    }
    let per_point = LANES as f64;
    println!("{rounds} interleaved rounds:");
    report("one RHS, scalar path", per_point, "ns", &mut scalar_rhs);
    report(
        &format!("one RHS in lanes ({LANES} points per call), per point"),
        per_point,
        "ns",
        &mut lanes_rhs,
    );
    let label = |how: &str| format!("example surface, 1 thread, {how} ({} seeds)", seeds.len());
    report(&label("scalar"), 1e6, "ms", &mut scalar_surface);
    report(&label("lanes"), 1e6, "ms", &mut lanes_surface);
    println!("  ({rhs} RHS evaluations on the surface, the same on both paths)");
}
