//! The discretisation error of a capture run: how its numbers move when the seed spacing
//! delta is halved (`capture --discretisation`), and refining delta until A_in settles
//! (`capture --converge TOL`). The binomial standard errors of the summary cost nothing; these
//! cost further runs, each about four times the seeds of the one before.

use peristome_runtime::{seed_surface_in, SeedingError, Valleys};
use serde::{Deserialize, Serialize};

use super::capture::{capture, CaptureOptions, CaptureRun, Seeding, Summary};
use super::control::Watch;
use crate::loaded::Loaded;

/// The default cap on the seeds of the finest run of `--converge`.
pub const DEFAULT_CONVERGE_SEEDS: usize = 500_000;

/// One run of a refinement: its spacing, seeds, fall-in percentage and A_in with their
/// standard errors, and the changes from the run before (absent for the first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Refinement {
    pub delta: f64,
    pub seeds: usize,
    pub percent_in: f64,
    pub percent_in_error: f64,
    pub area_in: f64,
    pub area_in_error: f64,
    pub percent_in_change: Option<f64>,
    pub area_in_change: Option<f64>,
}

impl Refinement {
    fn of(summary: &Summary, before: Option<&Refinement>) -> Refinement {
        // Runs here are spread over the surface (`spread` refuses others), so A_in exists.
        let area_in = summary.area_in.unwrap_or(f64::NAN);
        Refinement {
            delta: summary.delta.unwrap_or(f64::NAN),
            seeds: summary.seeds,
            percent_in: summary.percent_in,
            percent_in_error: summary.percent_in_error,
            area_in,
            area_in_error: summary.area_in_error.unwrap_or(f64::NAN),
            percent_in_change: before.map(|b| summary.percent_in - b.percent_in),
            area_in_change: before.map(|b| area_in - b.area_in),
        }
    }
}

/// The spacing and valley rule of a run spread over the surface; other runs are refused.
fn spread(options: &CaptureOptions, what: &str) -> anyhow::Result<(f64, Valleys)> {
    anyhow::ensure!(
        options.shard.is_none(),
        "{what} needs the whole run, not a shard (it compares whole runs at two spacings)"
    );
    match &options.seeding {
        Seeding::Spread { delta, valleys } => Ok((*delta, *valleys)),
        Seeding::Csv { file, .. } => anyhow::bail!(
            "{what} refines the spacing delta of spread seeds; the seeds of {file} have none"
        ),
    }
}

/// The capture at half the spacing of `coarse` and the changes of the fall-in percentage and
/// A_in from `coarse` to it: the discretisation error of the seed lattice, estimated.
pub fn discretisation(
    loaded: &Loaded,
    options: &CaptureOptions,
    coarse: &Summary,
    watch: &dyn Watch,
) -> anyhow::Result<Refinement> {
    let (delta, valleys) = spread(options, "--discretisation")?;
    let finer = CaptureOptions {
        seeding: Seeding::Spread {
            delta: delta / 2.0,
            valleys,
        },
        shard: None,
    };
    let run = capture(loaded, &finer, watch)?;
    Ok(Refinement::of(
        &run.summary,
        Some(&Refinement::of(coarse, None)),
    ))
}

/// What `--converge` does: halve delta until A_in changes by less than `tolerance`, never
/// running more than `max_seeds` seeds at once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvergePlan {
    pub tolerance: f64,
    pub max_seeds: usize,
}

/// The spacings delta, delta / 2, delta / 4, ... whose runs have at most `max_seeds` seeds,
/// with their seed counts (no trajectory is run). Refused when fewer than two fit, since then
/// no change can be measured.
pub fn ladder(
    loaded: &Loaded,
    options: &CaptureOptions,
    plan: &ConvergePlan,
) -> anyhow::Result<Vec<(f64, usize)>> {
    let (delta, valleys) = spread(options, "--converge")?;
    anyhow::ensure!(
        plan.tolerance > 0.0 && plan.tolerance.is_finite(),
        "--converge wants a positive tolerance on A_in, got {}",
        plan.tolerance
    );
    let (surface, _) = loaded.surface()?;
    let mut rungs = Vec::new();
    let mut d = delta;
    loop {
        match seed_surface_in(&surface, loaded.kernels(), d, plan.max_seeds, valleys) {
            Ok(seeds) => rungs.push((d, seeds.len())),
            Err(SeedingError::TooMany { .. }) => break,
            Err(e) => return Err(e.into()),
        }
        d /= 2.0;
    }
    anyhow::ensure!(
        rungs.len() >= 2,
        "--converge cannot finish: it compares runs at delta and delta / 2, but {} ({}) \
         already places more than the {} seeds --max-seeds allows; start from a larger \
         --delta or allow more seeds",
        if rungs.is_empty() { delta } else { delta / 2.0 },
        if rungs.is_empty() {
            "the first spacing"
        } else {
            "the second spacing"
        },
        plan.max_seeds
    );
    Ok(rungs)
}

/// The outcome of `--converge`: every run's numbers, the finest run, and whether A_in changed
/// by less than the tolerance at the end.
#[derive(Clone, Debug)]
pub struct Converged {
    pub steps: Vec<Refinement>,
    pub run: CaptureRun,
    pub converged: bool,
}

/// Runs the [`ladder`] from its first spacing, telling `on_step` each run's numbers as it
/// finishes, until A_in changes by less than `plan.tolerance` or the ladder ends.
pub fn converge(
    loaded: &Loaded,
    options: &CaptureOptions,
    plan: &ConvergePlan,
    watch: &dyn Watch,
    on_step: &mut dyn FnMut(&Refinement),
) -> anyhow::Result<Converged> {
    let rungs = ladder(loaded, options, plan)?;
    let (_, valleys) = spread(options, "--converge")?;
    let mut steps: Vec<Refinement> = Vec::new();
    let mut last = None;
    for (delta, _) in rungs {
        let rung = CaptureOptions {
            seeding: Seeding::Spread { delta, valleys },
            shard: None,
        };
        let run = capture(loaded, &rung, watch)?;
        let step = Refinement::of(&run.summary, steps.last());
        on_step(&step);
        let settled = step
            .area_in_change
            .is_some_and(|c| c.abs() < plan.tolerance);
        steps.push(step);
        last = Some(run);
        if settled {
            break;
        }
    }
    let converged = steps
        .last()
        .and_then(|s| s.area_in_change)
        .is_some_and(|c| c.abs() < plan.tolerance);
    Ok(Converged {
        steps,
        run: last.expect("the ladder has at least two spacings"),
        converged,
    })
}
