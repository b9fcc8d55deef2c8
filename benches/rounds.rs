//! The hot paths timed as the minimum and median over many short interleaved rounds: on a
//! shared machine whose other tenants slow a run by up to 2x, the minimum is the cost of the code
//! and the median what a user sees. One acceleration evaluation given its jets (the baseline
//! version and the one dispatched to this CPU, as the integrator calls them), the jets of one
//! point, the base curve's sine and cosine inside them (the kernels' `sincos`, as the ellipse
//! calls it), the jets of `LANES` (8) points at once as the lane-batched integrator fills them
//! (per lane), one right-hand side (the jets then the accel, `SurfaceKernels::rhs`, as the
//! integrator's right-hand side runs them), and the example preset's median trajectory at rtol
//! 1e-10. And the accel at `LANES` points at once (the batched integrator's `accel_lanes`,
//! dispatched), per point. The rows marked "chained" make each call wait for the one before,
//! as the integrator's stages do (the others let the processor overlap consecutive calls).

mod common;

use std::hint::black_box;
use std::time::Instant;

use common::example;
use peristome::generated::peristome as k;
use peristome::kernels::{InstructionSet, Peristome};
use peristome_runtime::{
    run_trajectory, seed_surface, Lanes, Seed, Settings, Surface, SurfaceKernels, LANES,
};

/// The seed with the median number of RHS evaluations among every 20th seed (the
/// `trajectory` bench's choice).
fn median_seed(surface: &Surface, settings: &Settings) -> (Seed, u64) {
    let seeds = seed_surface(surface, &Peristome, 0.05, 1_000_000).unwrap();
    let mut work: Vec<(u64, Seed)> = seeds
        .iter()
        .step_by(20)
        .map(|&seed| {
            (
                run_trajectory(surface, &Peristome, seed, settings).rhs_evaluations,
                seed,
            )
        })
        .collect();
    work.sort_by_key(|w| w.0);
    let (rhs, seed) = work[work.len() / 2];
    (seed, rhs)
}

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
        "  {what:<36} min {:>8.2}  p25 {:>8.2}  median {:>8.2} {unit_name}",
        times[0] / unit,
        at(0.25),
        at(0.5)
    );
}

fn main() {
    // `cargo test --benches` runs this without `--bench`: a quick pass only.
    let rounds = if std::env::args().any(|a| a == "--bench") {
        1000
    } else {
        3
    };
    let (surface, settings) = example();
    let (seed, rhs) = median_seed(&surface, &settings);
    let mut jets = vec![0.0; surface.len()];
    surface.fill(1.1, &mut jets);
    let fields: [f64; k::INPUT_FIELDS.len()] = jets.as_slice().try_into().unwrap();
    // The kernels bench's point: ribbed (eps = 0.01, omega = 60, m = 4), tilt 0.5.
    let mut ribbed_fields = fields;
    for (name, value) in [("eps", 0.01), ("omega", 60.0), ("m", 4.0), ("lambda", 0.8)] {
        let i = k::INPUT_FIELDS.iter().position(|f| *f == name).unwrap();
        ribbed_fields[i] = value;
    }
    // The accel rows: at each point, the baseline version and the dispatched one, as the
    // integrator calls them.
    let rows = [
        (
            "accel, ribbed point, baseline",
            Some(InstructionSet::Baseline),
            &ribbed_fields,
        ),
        ("accel, ribbed point, dispatched", None, &ribbed_fields),
        (
            "accel, smooth point, baseline",
            Some(InstructionSet::Baseline),
            &fields,
        ),
        ("accel, smooth point, dispatched", None, &fields),
    ];
    let mut accel_times: [Vec<f64>; 4] = Default::default();
    // The chained rows: each call at a point that waits for the last call's result (theta
    // plus 1e-30 times it, which leaves theta's bits as they are), as the integrator's stages
    // wait for each other, so that a call's latency counts and not only its throughput.
    let (mut accel_chained, mut rhs_chained) = (Vec::new(), Vec::new());
    // The lanes rows: each point's jets in every lane, theta different in each lane.
    let in_lanes = |f: &[f64; k::INPUT_FIELDS.len()]| -> [Lanes; k::INPUT_FIELDS.len()] {
        f.map(|v| [v; LANES])
    };
    let lane_rows = [
        (
            format!("accel in {LANES} lanes, ribbed, per lane"),
            in_lanes(&ribbed_fields),
        ),
        (
            format!("accel in {LANES} lanes, smooth, per lane"),
            in_lanes(&fields),
        ),
    ];
    let lane_theta: Lanes = std::array::from_fn(|l| 0.4 + 0.1 * l as f64);
    let mut lane_times: [Vec<f64>; 2] = Default::default();
    let (mut fill, mut trajectory) = (Vec::new(), Vec::new());
    let (mut sin_cos, mut rhs_times) = (Vec::new(), Vec::new());
    let mut fill_lanes = Vec::new();
    let mut lanes = vec![[0.0; LANES]; surface.len()];
    surface.fill_constants_lanes(&mut lanes);
    // Points on different pieces of the knots, as independent trajectories are.
    let lane_s: Lanes = std::array::from_fn(|l| 0.6 + 0.33 * l as f64);
    for _ in 0..rounds {
        for ((_, set, point), times) in rows.iter().zip(&mut accel_times) {
            times.push(match set {
                Some(set) => round(2000, || {
                    black_box(Peristome::accel_with(
                        *set,
                        black_box(point),
                        1.1,
                        black_box(0.4),
                        0.2,
                        -0.3,
                    ));
                }),
                None => round(2000, || {
                    black_box(Peristome::dispatched_accel(
                        black_box(point),
                        1.1,
                        black_box(0.4),
                        0.2,
                        -0.3,
                    ));
                }),
            });
        }
        let mut theta = 0.4;
        accel_chained.push(round(2000, || {
            let a = Peristome::dispatched_accel(black_box(&fields), 1.1, theta, 0.2, -0.3);
            theta = 0.4 + 1e-30 * a.thetadd;
        }));
        black_box(theta);
        for ((_, point), times) in lane_rows.iter().zip(&mut lane_times) {
            times.push(round(2000, || {
                black_box(Peristome::dispatched_accel_lanes(
                    black_box(point),
                    [1.1; LANES],
                    black_box(lane_theta),
                    [0.2; LANES],
                    [-0.3; LANES],
                ));
            }));
        }
        fill.push(round(2000, || {
            surface.fill_varying(black_box(1.1), black_box(&mut jets))
        }));
        fill_lanes.push(round(2000, || {
            surface.fill_varying_lanes(black_box(lane_s), black_box(&mut lanes))
        }));
        sin_cos.push(round(2000, || {
            black_box(k::sincos::sin_cos([black_box(1.1f64)]));
        }));
        // As the integrator calls it: the jets at s, then the accel, in one dispatched function.
        rhs_times.push(round(2000, || {
            black_box(Peristome.rhs(
                &surface,
                &mut jets,
                black_box(1.1),
                black_box(0.4),
                0.2,
                -0.3,
            ));
        }));
        let mut s = 1.1;
        rhs_chained.push(round(2000, || {
            let [_, thetadd] = Peristome.rhs(&surface, &mut jets, s, 0.4, 0.2, -0.3);
            s = 1.1 + 1e-30 * thetadd;
        }));
        black_box(s);
        trajectory.push(round(10, || {
            black_box(run_trajectory(
                &surface,
                &Peristome,
                black_box(seed),
                &settings,
            ));
        }));
    }
    println!(
        "{rounds} interleaved rounds (dispatched: {}):",
        InstructionSet::of_this_cpu().name()
    );
    for ((what, _, _), times) in rows.iter().zip(&mut accel_times) {
        report(what, 1.0, "ns", times);
    }
    report(
        "accel, smooth point, dispatched, chained",
        1.0,
        "ns",
        &mut accel_chained,
    );
    for ((what, _), times) in lane_rows.iter().zip(&mut lane_times) {
        report(what, LANES as f64, "ns", times);
    }
    report("jets of one point (fill_varying)", 1.0, "ns", &mut fill);
    report("  of which sin_cos of s", 1.0, "ns", &mut sin_cos);
    report(
        &format!("jets of {LANES} points (fill_varying_lanes), per lane"),
        LANES as f64,
        "ns",
        &mut fill_lanes,
    );
    report("one RHS (jets, then accel: rhs)", 1.0, "ns", &mut rhs_times);
    report("one RHS, chained", 1.0, "ns", &mut rhs_chained);
    report(
        &format!("median trajectory ({rhs} RHS)"),
        1000.0,
        "us",
        &mut trajectory,
    );
}
