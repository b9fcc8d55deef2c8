//! The ribs and teeth study (SI 1A, 2C): the rib height eps steps from 0 for sinusoidal ridges
//! (m = 1), ridges (m = 4) and teeth (m = 40), seeding in the valleys; each step gives the
//! fall-in fraction, the surface area A(eps) and dE = c_g A_in - A(eps).

use std::path::Path;

use anyhow::Context;
use peristome_runtime::Valleys;
use serde::Serialize;

use super::control::Watch;
use super::provenance::Provenance;
use super::sweep::{sweep, values, Param, Row, Spec};
use crate::energy::{net_energy, GAINS};
use crate::loaded::Loaded;
use crate::output::write_atomically;
use crate::plot::{panel_grid, Panel};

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

/// Runs the study on `loaded`, whose own `[ribs]` are replaced by the study's.
pub fn ribs_study(
    loaded: &Loaded,
    plan: &RibsPlan,
    watch: &dyn Watch,
) -> anyhow::Result<Vec<Step>> {
    anyhow::ensure!(
        (2..=100).contains(&plan.steps),
        "the ribs study needs between 2 and 100 heights, got {}",
        plan.steps
    );
    anyhow::ensure!(
        plan.to > 0.0 && plan.to.is_finite(),
        "the largest rib height must be positive, got {}",
        plan.to
    );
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
/// `dir`.
pub fn write_files(
    dir: &Path,
    loaded: &Loaded,
    plan: &RibsPlan,
    steps: &[Step],
) -> anyhow::Result<()> {
    let mut table = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "sharpness",
        "eps",
        "percent_in",
        "percent_out",
        "area_smooth",
        "area_in",
        "surface_area",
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
        ];
        record.extend(numbers.iter().map(|x| format!("{x:?}")));
        record.extend(GAINS.iter().map(|&g| format!("{:?}", net_energy_of(r, g))));
        table.write_record(&record)?;
    }
    let csv = table.into_inner().context("the ribs table")?;
    write_atomically(&dir.join("ribs.csv"), &csv)?;
    let file = RibsFile {
        config: &loaded.file,
        provenance: &Provenance::of(loaded, Some(plan.delta), None),
        to: plan.to,
        wavenumber: plan.wavenumber,
        valleys: plan.valleys.name(),
        steps,
    };
    write_atomically(
        &dir.join("ribs.json"),
        (serde_json::to_string_pretty(&file)? + "\n").as_bytes(),
    )?;
    let per_family = |f: &dyn Fn(&Row) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
        FAMILIES
            .iter()
            .map(|(name, m)| {
                let points = steps
                    .iter()
                    .filter(|s| s.sharpness == *m)
                    .map(|s| (s.row.value, f(&s.row)))
                    .collect();
                (name.to_string(), points)
            })
            .collect()
    };
    let panels = [
        Panel {
            title: "fall-in fraction".into(),
            series: per_family(&|r| r.percent_in),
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
    panel_grid(
        &dir.join("ribs"),
        "ribs and teeth: valley seeding, wavenumber as given",
        (1, 3),
        &panels,
    )?;
    Ok(())
}
