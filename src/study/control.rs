//! How a caller watches and stops a long computation: told how much work there is, a tick per
//! finished piece, and asked before each new one whether to stop. A stopped run keeps no
//! partial result.

use peristome_runtime::{
    run_trajectories_with, Seed, Settings, Surface, SurfaceKernels, Trajectory,
};

/// Progress and cancellation for a study. Every method has a do-nothing default.
pub trait Watch: Sync {
    /// The study will run `n` more pieces of work (trajectories, or sweep steps).
    fn more(&self, n: u64) {
        let _ = n;
    }
    /// One piece finished (called from any thread).
    fn tick(&self) {}
    /// Asked before each piece starts; once it says true no more start and the study fails
    /// with [`Stopped`].
    fn stop(&self) -> bool {
        false
    }
}

/// No progress to show, never stopped.
pub struct Unwatched;

impl Watch for Unwatched {}

/// A study that its caller stopped before it finished.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("stopped before the study finished: nothing was kept")]
pub struct Stopped;

/// A trajectory from every seed in parallel, in seed order, unless `watch` stops the run.
pub fn run_trajectories(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
    watch: &dyn Watch,
) -> anyhow::Result<Vec<Trajectory>> {
    watch.more(seeds.len() as u64);
    let runs = run_trajectories_with(surface, kernels, seeds, settings, &|| watch.tick(), &|| {
        watch.stop()
    })?;
    if watch.stop() {
        return Err(Stopped.into());
    }
    Ok(runs)
}
