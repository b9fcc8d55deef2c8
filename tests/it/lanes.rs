//! The lane-batched integrator against the scalar one: every preset's trajectories, run by
//! `run_trajectories` (eight at a time in lanes, refilled per seed, in rayon chunks) and one by
//! one by `run_trajectory`, agree in every field to the bit, RHS counts included; a batch
//! stopped part way ends its unstarted seeds as interrupted and keeps the finished ones.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use peristome::loaded::Loaded;
use peristome_runtime::{
    run_trajectories, run_trajectories_with, run_trajectory, seed_surface, Ending, Trajectory,
    CHUNK,
};

/// Every field of a trajectory with its floats as bits (so NaN equals NaN of the same bits).
fn bits(t: &Trajectory) -> String {
    let f = |v: f64| v.to_bits();
    format!(
        "{:?} {:?} {} {:?} {:?} {} {} {} {} {} {}",
        t.seed,
        t.ending,
        f(t.time),
        t.end.map(f),
        t.end_point.map(f),
        f(t.energy_start),
        f(t.energy_end),
        t.reflections,
        t.accepted_steps,
        t.rejected_steps,
        t.rhs_evaluations
    )
}

#[test]
fn lanes_equal_the_scalar_integrator_to_the_bit_on_every_preset() {
    let presets = [
        ("example", 0.05),
        ("cylindrical", 0.05),
        ("flared", 0.05),
        ("ribbed", 0.1),
        ("toothed", 0.1),
        ("steep", 0.05),
        ("raised", 0.05),
        ("elliptic", 0.05),
        ("torus", 0.05),
    ];
    for (preset, delta) in presets {
        let loaded = Loaded::from_path(Some(Path::new(preset))).unwrap();
        let (surface, settings) = loaded.surface().unwrap();
        let kernels = loaded.kernels();
        let seeds = seed_surface(&surface, kernels, delta, 1_000_000).unwrap();
        assert!(seeds.len() > 2 * CHUNK, "{preset}: {} seeds", seeds.len());
        let lanes = run_trajectories(&surface, kernels, &seeds, &settings).unwrap();
        assert_eq!(lanes.len(), seeds.len(), "{preset}");
        let mut reflected = 0;
        for (seed, batched) in seeds.iter().zip(&lanes) {
            let scalar = run_trajectory(&surface, kernels, *seed, &settings);
            assert_eq!(bits(batched), bits(&scalar), "{preset}, seed {seed:?}");
            reflected += usize::from(scalar.reflections > 0);
        }
        // Not trivially equal: the trajectories run long enough to differ if a lane strayed.
        let rhs: u64 = lanes.iter().map(|t| t.rhs_evaluations).sum();
        assert!(rhs > 20 * seeds.len() as u64, "{preset}: {rhs} RHS");
        if preset == "example" {
            assert!(reflected > 0, "the example has reflected trajectories");
        }
    }
}

#[test]
fn a_stopped_batch_keeps_what_finished_and_interrupts_the_rest() {
    let loaded = Loaded::from_path(None).unwrap();
    let (surface, settings) = loaded.surface().unwrap();
    let kernels = loaded.kernels();
    let seeds = seed_surface(&surface, kernels, 0.05, 1_000_000).unwrap();
    let finished = AtomicUsize::new(0);
    let stop_after = 40;
    let runs = run_trajectories_with(
        &surface,
        kernels,
        &seeds,
        &settings,
        &|| {
            finished.fetch_add(1, Ordering::SeqCst);
        },
        &|| finished.load(Ordering::SeqCst) >= stop_after,
    )
    .unwrap();
    assert_eq!(runs.len(), seeds.len());
    assert_eq!(
        finished.load(Ordering::SeqCst),
        seeds.len(),
        "done once per seed"
    );
    let interrupted = runs
        .iter()
        .filter(|t| t.ending == Ending::Interrupted)
        .count();
    assert!(interrupted > seeds.len() / 2, "{interrupted} interrupted");
    for (seed, run) in seeds.iter().zip(&runs) {
        assert_eq!(run.seed, *seed, "results in seed order");
        if run.ending != Ending::Interrupted {
            let scalar = run_trajectory(&surface, kernels, *seed, &settings);
            assert_eq!(bits(run), bits(&scalar), "seed {seed:?}");
        }
    }
}
