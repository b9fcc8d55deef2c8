//! Criterion benches of the dynamics on the example preset at rtol 1e-10: one trajectory (the
//! seed with the median work among a fixed set, with the spread of the set printed), and the
//! whole surface seeded at delta = 0.05 run in parallel.

mod common;

use std::time::Instant;

use common::example;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use peristome::kernels::Peristome;
use peristome_runtime::{capture, run_trajectory, seed_surface, Seed};

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn trajectories(c: &mut Criterion) {
    let (surface, settings) = example();
    let seeds = seed_surface(&surface, &Peristome, 0.05, 1_000_000).unwrap();
    // A fixed set: every 20th seed.
    let set: Vec<Seed> = seeds.iter().step_by(20).copied().collect();
    // Time each seed of the set (best of 5) and report the distribution.
    let mut costs: Vec<(f64, Seed, u64)> = set
        .iter()
        .map(|&seed| {
            let mut best = f64::INFINITY;
            let mut rhs = 0;
            for _ in 0..5 {
                let start = Instant::now();
                let t = black_box(run_trajectory(&surface, &Peristome, seed, &settings));
                best = best.min(start.elapsed().as_secs_f64() * 1e6);
                rhs = t.rhs_evaluations;
            }
            (best, seed, rhs)
        })
        .collect();
    costs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let times: Vec<f64> = costs.iter().map(|c| c.0).collect();
    let mut evaluations: Vec<f64> = costs.iter().map(|c| c.2 as f64).collect();
    evaluations.sort_by(f64::total_cmp);
    eprintln!(
        "{} seeds of {}: trajectory us p10 {:.1} median {:.1} p90 {:.1} max {:.1}; \
         RHS evaluations p10 {} median {} p90 {} max {}",
        set.len(),
        seeds.len(),
        percentile(&times, 0.1),
        percentile(&times, 0.5),
        percentile(&times, 0.9),
        times[times.len() - 1],
        percentile(&evaluations, 0.1),
        percentile(&evaluations, 0.5),
        percentile(&evaluations, 0.9),
        evaluations[evaluations.len() - 1],
    );
    // The seed with the median number of RHS evaluations (deterministic, unlike timings).
    let mut by_work = costs.clone();
    by_work.sort_by_key(|c| c.2);
    let median = by_work[by_work.len() / 2].1;
    c.bench_function("trajectory (median seed of the example)", |b| {
        b.iter(|| run_trajectory(&surface, &Peristome, black_box(median), &settings))
    });
    c.bench_function("trajectories of the fixed set, one after another", |b| {
        b.iter(|| {
            for seed in &set {
                black_box(run_trajectory(&surface, &Peristome, *seed, &settings));
            }
        })
    });
}

fn whole_surface(c: &mut Criterion) {
    let (surface, settings) = example();
    let seeds = seed_surface(&surface, &Peristome, 0.05, 1_000_000).unwrap();
    let result = capture(&surface, &Peristome, &seeds, &settings).unwrap();
    let rhs: u64 = result.trajectories.iter().map(|t| t.rhs_evaluations).sum();
    eprintln!(
        "whole surface: {} seeds on {} threads, {:?}, {rhs} RHS evaluations",
        seeds.len(),
        rayon::current_num_threads(),
        result.counts
    );
    let mut group = c.benchmark_group("surface");
    group.sample_size(20);
    group.bench_function("capture, example, delta 0.05", |b| {
        b.iter(|| capture(&surface, &Peristome, black_box(&seeds), &settings).unwrap())
    });
    group.finish();
}

criterion_group!(benches, trajectories, whole_surface);
criterion_main!(benches);
