//! Capture statistics (SI 2C): every seed's trajectory, run in parallel with rayon, and the
//! counts, percentages, surface area A and capture area A_in. Each trajectory depends only on
//! its seed, and results are kept in seed order, so they do not depend on the thread count.

use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;

use crate::motion::lanes::run_in_lanes;
use crate::motion::trajectory::{
    check_inputs, run_trajectory, Ending, Outcome, Settings, TooManyInputs, Trajectory,
};
use crate::statistics::area::{area_converged, Estimate};
use crate::statistics::seeding::Seed;
use crate::statistics::uncertainty::{area_in_standard_error, fraction_standard_error};
use crate::surface::jets::Surface;
use crate::surface::kernel::SurfaceKernels;

/// Gauss-Legendre panels per direction for the stable area (its integrand jumps, so it
/// converges slowly whatever the panels).
pub const AREA_PANELS: usize = 16;

/// The most panels per direction [`area_converged`] may use.
pub const AREA_MAX_PANELS: usize = 256;

/// How many seeds ended each way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub fell_in: usize,
    pub fell_out: usize,
    pub retained: usize,
    pub failed: usize,
}

impl Counts {
    pub fn of(trajectories: &[Trajectory]) -> Counts {
        let mut counts = Counts::default();
        for t in trajectories {
            *counts.slot(t.outcome()) += 1;
        }
        counts
    }

    fn slot(&mut self, outcome: Outcome) -> &mut usize {
        match outcome {
            Outcome::In => &mut self.fell_in,
            Outcome::Out => &mut self.fell_out,
            Outcome::Retained => &mut self.retained,
            Outcome::Failed => &mut self.failed,
        }
    }

    pub fn get(&self, outcome: Outcome) -> usize {
        match outcome {
            Outcome::In => self.fell_in,
            Outcome::Out => self.fell_out,
            Outcome::Retained => self.retained,
            Outcome::Failed => self.failed,
        }
    }

    pub fn total(&self) -> usize {
        self.fell_in + self.fell_out + self.retained + self.failed
    }

    /// The percentage of all seeds with `outcome` (0 when there are no seeds).
    pub fn percent(&self, outcome: Outcome) -> f64 {
        if self.total() == 0 {
            return 0.0;
        }
        100.0 * self.get(outcome) as f64 / self.total() as f64
    }

    /// The binomial standard error of [`Counts::percent`], in percentage points, from these
    /// counts alone (0 when there are no seeds, as the percentage is).
    pub fn percent_error(&self, outcome: Outcome) -> f64 {
        if self.total() == 0 {
            return 0.0;
        }
        100.0 * fraction_standard_error(self.get(outcome), self.total())
    }
}

/// The result of a capture run.
#[derive(Clone, Debug, PartialEq)]
pub struct Capture {
    /// One per seed, in seed order.
    pub trajectories: Vec<Trajectory>,
    pub counts: Counts,
    /// A of the surface without ribs (SI eq. 17), the area A_in is measured on.
    pub area: Estimate,
    /// A_in = fall-in fraction x A; its error is the binomial standard error of the fraction
    /// times A with A's own error in quadrature ([`area_in_standard_error`]).
    pub area_in: Estimate,
}

/// Runs every seed, in parallel on the current rayon pool.
pub fn run_trajectories(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
) -> Result<Vec<Trajectory>, TooManyInputs> {
    run_trajectories_with(surface, kernels, seeds, settings, &|| {}, &|| false)
}

/// [`run_trajectories`], calling `done` after each trajectory (for progress bars). Once
/// `stop()` is true, the seeds not yet started end as [`Ending::Interrupted`] at once.
///
/// The seeds go to the rayon pool in chunks of [`CHUNK`], and each chunk runs
/// [`LANES`](crate::LANES) trajectories at a time in the lane-batched integrator, whose
/// trajectories equal the scalar [`run_trajectory`]'s to the bit. If anything in a chunk panics, its seeds without a result
/// are run again one by one on the scalar path, where the panic becomes that seed's
/// [`Ending::Panic`].
pub fn run_trajectories_with(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
    done: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Trajectory>, TooManyInputs> {
    check_inputs(surface)?;
    let chunks: Vec<Vec<Trajectory>> = seeds
        .par_chunks(CHUNK)
        .map(|chunk| run_chunk(surface, kernels, chunk, settings, done, stop))
        .collect();
    Ok(chunks.into_iter().flatten().collect())
}

/// Seeds per task of the rayon pool: enough to keep the lanes full most of the time, few
/// enough that the tasks balance over the threads.
pub const CHUNK: usize = 64;

/// The trajectories of `seeds`, in their order, in lanes.
fn run_chunk(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
    done: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Vec<Trajectory> {
    let mut results: Vec<Option<Trajectory>> = vec![None; seeds.len()];
    // A panic leaves the seeds it interrupted without a result: they run again below.
    let _panicked = catch_unwind(AssertUnwindSafe(|| {
        run_in_lanes(
            surface,
            kernels,
            seeds,
            settings,
            &mut |index| stop().then(|| not_run(seeds[index], Ending::Interrupted)),
            &mut |index, trajectory| {
                results[index] = Some(trajectory);
                done();
            },
        )
    }));
    seeds
        .iter()
        .zip(results)
        .map(|(&seed, result)| {
            result.unwrap_or_else(|| {
                let t = if stop() {
                    not_run(seed, Ending::Interrupted)
                } else {
                    guarded(surface, kernels, seed, settings)
                };
                done();
                t
            })
        })
        .collect()
}

/// A trajectory that did not run.
fn not_run(seed: Seed, ending: Ending) -> Trajectory {
    Trajectory {
        seed,
        ending,
        time: f64::NAN,
        end: [seed.s, seed.theta, f64::NAN, f64::NAN],
        end_point: [f64::NAN; 3],
        energy_start: f64::NAN,
        energy_end: f64::NAN,
        reflections: 0,
        accepted_steps: 0,
        rejected_steps: 0,
        rhs_evaluations: 0,
    }
}

/// One trajectory; a panic inside it becomes a failed trajectory instead of ending the batch.
pub fn guarded(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seed: Seed,
    settings: &Settings,
) -> Trajectory {
    catch_unwind(AssertUnwindSafe(|| {
        run_trajectory(surface, kernels, seed, settings)
    }))
    .unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        not_run(seed, Ending::Panic(message))
    })
}

/// Runs every seed and gathers the statistics; the area is computed beside the trajectories
/// (on another thread of the pool when it has one).
pub fn capture(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
) -> Result<Capture, TooManyInputs> {
    let (trajectories, area) = rayon::join(
        || run_trajectories(surface, kernels, seeds, settings),
        || capture_area(surface, kernels),
    );
    Ok(summarise_with(trajectories?, area))
}

/// A of the surface without ribs (SI eq. 17), the area A_in is measured on, to 1e-9.
pub fn capture_area(surface: &Surface, kernels: &dyn SurfaceKernels) -> Estimate {
    area_converged(&surface.without_ribs(), kernels, 1e-9, AREA_MAX_PANELS)
}

/// The statistics of finished trajectories.
pub fn summarise(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    trajectories: Vec<Trajectory>,
) -> Capture {
    summarise_with(trajectories, capture_area(surface, kernels))
}

/// The statistics of finished trajectories on a surface whose [`capture_area`] is `area`.
pub fn summarise_with(trajectories: Vec<Trajectory>, area: Estimate) -> Capture {
    let counts = Counts::of(&trajectories);
    let fraction = counts.percent(Outcome::In) / 100.0;
    Capture {
        trajectories,
        counts,
        area,
        area_in: Estimate {
            value: fraction * area.value,
            error: if counts.total() == 0 {
                0.0
            } else {
                area_in_standard_error(counts.fell_in, counts.total(), area.value, area.error)
            },
        },
    }
}
