//! The ribs and teeth study (SI 1A, 2C): the rib height eps steps from 0 for sinusoidal ridges
//! (m = 1), ridges (m = 4) and teeth (m = 40), seeding in the valleys; each step gives the
//! fall-in fraction, the surface area A(eps) and dE = c_g A_in - A(eps).

use std::path::{Path, PathBuf};

use anyhow::Context;
use peristome_runtime::{
    run_trajectory, seed_surface_in, Ending, Ribs, Valleys, DEFAULT_SEED_LIMIT,
};
use serde::Serialize;

use super::control::Watch;
use super::provenance::Provenance;
use super::sweep::{sweep, values, Param, Row, Spec};
use crate::energy::{net_energy, GAINS};
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{panel_grid, Panel, Series};

/// The rib sharpness of each family.
pub const FAMILIES: [(&str, u32); 3] = [
    ("sinusoidal, m = 1", 1),
    ("ridges, m = 4", 4),
    ("teeth, m = 40", 40),
];

/// One rib height of one family.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    pub family: &'static str,
    pub sharpness: u32,
    pub row: Row,
}

/// What the study varies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RibsPlan {
    /// The largest rib height, and the number of heights from 0.
    pub to: f64,
    pub steps: usize,
    pub wavenumber: f64,
    pub delta: f64,
    pub valleys: Valleys,
}

/// The most work a ribs study may take unless told otherwise: 1e10 right-hand-side
/// evaluations, about an hour of one core of the development machine.
pub const DEFAULT_MAX_WORK: f64 = 1e10;

/// Trajectories sampled per family to estimate the cost of one.
const WORK_SAMPLES: usize = 16;

/// What a ribs study would cost, estimated before it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Work {
    /// Trajectories in the whole study (every family, every height).
    pub trajectories: usize,
    /// Right-hand-side evaluations: each family's seeds times its heights times the mean cost
    /// of sample trajectories at the largest height.
    pub rhs_evaluations: f64,
    /// True when a sample trajectory was cut off, so that `rhs_evaluations` is a lower bound.
    pub lower_bound: bool,
}

/// Estimates the work of the study of `loaded` as `plan` says: seeds each family's surface
/// (the valleys do not move with the height) and runs a few of its trajectories at the
/// largest height; the count of trajectories is an upper bound (exact for even m). A sample
/// trajectory is cut off at a hundred times the share of `max_work` a
/// trajectory may take, so an estimate far over the limit stays cheap (it is then a lower
/// bound, still over the limit).
pub fn ribs_work(loaded: &Loaded, plan: &RibsPlan, max_work: f64) -> anyhow::Result<Work> {
    check_plan(plan)?;
    let kernels = loaded.kernels();
    anyhow::ensure!(
        kernels.interface().has_ribs(),
        "the model `{}` has no ribs to study",
        loaded.model.name
    );
    let mut work = Work {
        trajectories: 0,
        rhs_evaluations: 0.0,
        lower_bound: false,
    };
    for (_, sharpness) in FAMILIES {
        let ribbed = |height| {
            let mut config = loaded.config.clone();
            config.ribs = Some(Ribs {
                height,
                wavenumber: plan.wavenumber,
                sharpness,
            });
            loaded.surface_of(config)
        };
        // The seeds at height 0, the most any height has (odd m's valleys shorten as they
        // deepen), and the trajectories from them at the largest height.
        let (flat, _) = ribbed(0.0)?;
        let (surface, settings) = ribbed(plan.to)?;
        let seeds = seed_surface_in(&flat, kernels, plan.delta, DEFAULT_SEED_LIMIT, plan.valleys)?;
        // A step costs 12 evaluations (DOP853); a hundred times a trajectory's share of the
        // limit (the costs of trajectories spread widely).
        let share = 100.0 * max_work / (seeds.len() * plan.steps * FAMILIES.len()).max(1) as f64;
        let mut settings = settings;
        settings.max_steps = settings
            .max_steps
            .min((share / 12.0).clamp(100.0, 4e9) as u32);
        let sample: Vec<_> = (0..WORK_SAMPLES.min(seeds.len()))
            .map(|i| seeds[i * seeds.len() / WORK_SAMPLES.min(seeds.len())])
            .collect();
        let mut rhs = 0;
        for seed in &sample {
            let t = run_trajectory(&surface, kernels, *seed, &settings);
            rhs += t.rhs_evaluations;
            work.lower_bound |= t.ending == Ending::StepLimit;
        }
        let mean = rhs as f64 / sample.len().max(1) as f64;
        work.trajectories += seeds.len() * plan.steps;
        work.rhs_evaluations += mean * (seeds.len() * plan.steps) as f64;
    }
    Ok(work)
}

/// Refuses `work` above `max_work` evaluations, with the number of heights that fits.
pub fn check_work(work: &Work, plan: &RibsPlan, max_work: f64) -> anyhow::Result<()> {
    if work.rhs_evaluations <= max_work {
        return Ok(());
    }
    // The work is proportional to the number of heights.
    let per_height = work.rhs_evaluations / plan.steps as f64;
    let steps = (max_work / per_height).floor() as usize;
    let fewer = if steps >= 2 && !work.lower_bound {
        if steps == 2 {
            // 2 is the fewest heights a study takes.
            "--steps 2 fits; ".to_string()
        } else {
            format!("--steps {steps} (or fewer) fits; ")
        }
    } else {
        format!(
            "{} heights need {:.1e}; a smaller --wavenumber (fewer valleys, shorter \
             trajectories) or a larger --delta lowers it; ",
            if steps >= 2 { "these" } else { "even 2" },
            if steps >= 2 {
                work.rhs_evaluations
            } else {
                2.0 * per_height
            }
        )
    };
    anyhow::bail!(
        "the ribs study would run {} trajectories, {} {:.1e} right-hand-side evaluations \
         (estimated from {WORK_SAMPLES} sample trajectories per family), more than the limit of \
         {max_work:.1e} (about an hour of one core per 1e10): {fewer}or raise the limit with \
         --max-work",
        work.trajectories,
        if work.lower_bound {
            "at least"
        } else {
            "about"
        },
        work.rhs_evaluations
    )
}

fn check_plan(plan: &RibsPlan) -> anyhow::Result<()> {
    super::sweep::check_steps("--steps", plan.steps)?;
    anyhow::ensure!(
        plan.to > 0.0 && plan.to.is_finite(),
        "the largest rib height must be positive, got {}",
        plan.to
    );
    // Without a wavenumber, eps cos(0)^m = eps is a uniform thickening, not ribs.
    anyhow::ensure!(
        plan.wavenumber > 0.0 && plan.wavenumber.is_finite(),
        "--wavenumber must be a positive number (at 0 the ribs are a uniform thickening), got {}",
        plan.wavenumber
    );
    Ok(())
}

/// Runs the study on `loaded`, whose own `[ribs]` are replaced by the study's.
pub fn ribs_study(
    loaded: &Loaded,
    plan: &RibsPlan,
    watch: &dyn Watch,
) -> anyhow::Result<Vec<Step>> {
    check_plan(plan)?;
    let mut loaded = loaded.clone();
    loaded.config.ribs = None;
    let heights = values(0.0, plan.to, plan.steps);
    let mut steps = Vec::new();
    for (family, sharpness) in FAMILIES {
        let spec = Spec {
            param: Param::Ribs,
            delta: plan.delta,
            valleys: plan.valleys,
            mu: None,
            wavenumber: plan.wavenumber,
            sharpness,
        };
        for row in sweep(&loaded, &spec, &heights, None, false, watch)? {
            steps.push(Step {
                family,
                sharpness,
                row,
            });
        }
    }
    Ok(steps)
}

/// dE = c_g A_in - A(eps) of one step (beta_g = beta_c = c_c = 1).
pub fn net_energy_of(row: &Row, c_g: f64) -> f64 {
    net_energy(row.area_in, row.surface_area, c_g, 1.0, 1.0, 1.0)
}

/// What ribs.json holds: the config, the provenance of the numbers, the plan and the steps.
#[derive(Serialize)]
struct RibsFile<'a> {
    config: &'a str,
    #[serde(flatten)]
    provenance: &'a Provenance,
    to: f64,
    wavenumber: f64,
    valleys: &'static str,
    steps: &'a [Step],
}

/// Writes ribs.csv, ribs.json and the figure of the study of `loaded` as `plan` says into
/// `dir`; returns the paths written.
pub fn write_files(
    dir: &Path,
    loaded: &Loaded,
    plan: &RibsPlan,
    steps: &[Step],
) -> anyhow::Result<Vec<PathBuf>> {
    let mut table = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "sharpness",
        "rib_height",
        "percent_in",
        "percent_out",
        "area",
        "area_in",
        "surface_area",
        "percent_in_error",
        "percent_out_error",
        "area_in_error",
    ]
    .map(String::from)
    .to_vec();
    header.extend(GAINS.iter().map(|g| format!("dE_cg_{g}")));
    table.write_record(&header)?;
    for s in steps {
        let r = &s.row;
        // A record of text, as its length depends on GAINS; numbers in their shortest form
        // that reads back to the same bits.
        let mut record = vec![s.sharpness.to_string()];
        let numbers = [
            r.value,
            r.percent_in,
            r.percent_out,
            r.area,
            r.area_in,
            r.surface_area,
            r.percent_in_error,
            r.percent_out_error,
            r.area_in_error,
        ];
        record.extend(numbers.iter().map(|x| format!("{x:?}")));
        record.extend(GAINS.iter().map(|&g| format!("{:?}", net_energy_of(r, g))));
        table.write_record(&record)?;
    }
    let csv = table.into_inner().context("the ribs table")?;
    let mut written = vec![dir.join("ribs.csv"), dir.join("ribs.json")];
    write_atomically(&written[0], &csv)?;
    let file = RibsFile {
        config: &loaded.file,
        provenance: &Provenance::of(loaded, Some(plan.delta), None),
        to: plan.to,
        wavenumber: plan.wavenumber,
        valleys: plan.valleys.name(),
        steps,
    };
    write_atomically(
        &written[1],
        (serde_json::to_string_pretty(&file)? + "\n").as_bytes(),
    )?;
    let per_family = |f: &dyn Fn(&Row) -> f64| -> Vec<Series> {
        FAMILIES
            .iter()
            .map(|(name, m)| {
                let points = steps
                    .iter()
                    .filter(|s| s.sharpness == *m)
                    .map(|s| (s.row.value, f(&s.row)))
                    .collect();
                Series::new(*name, points)
            })
            .collect()
    };
    // The fall-in fraction with one binomial standard error from each step's seeds.
    let fall_in: Vec<Series> = per_family(&|r| r.percent_in)
        .into_iter()
        .zip(FAMILIES)
        .map(|(series, (_, m))| {
            let errors = steps
                .iter()
                .filter(|s| s.sharpness == m)
                .map(|s| s.row.percent_in_error)
                .collect();
            series.with_errors(errors)
        })
        .collect();
    let panels = [
        Panel {
            title: "fall-in fraction (bars: +- 1 standard error)".into(),
            series: fall_in,
            x: "rib height eps",
            y: "falls in (% of seeds)",
        },
        Panel {
            title: "surface area A(eps)".into(),
            series: per_family(&|r| r.surface_area),
            x: "rib height eps",
            y: "A",
        },
        Panel {
            title: "dE = 1.5 A_in - A(eps)".into(),
            series: per_family(&|r| net_energy_of(r, 1.5)),
            x: "rib height eps",
            y: "dE",
        },
    ];
    written.extend(panel_grid(
        &dir.join("ribs"),
        "ribs and teeth: valley seeding, wavenumber as given",
        (1, 3),
        &panels,
    )?);
    Ok(written)
}
