//! Each preset's surface measures fall in the ranges its file states (`# measures:` line), and
//! every preset runs: seeds, trajectories with no failure, a converged area.

use crate::support;

use peristome::loaded::Loaded;
use peristome_runtime::{
    area_converged, check_metric, measures, run_trajectories, seed_surface, Outcome,
    AREA_MAX_PANELS,
};

/// The ranges of a preset's `# measures: W2/L a..b, W2/W1 a..b, ...` line.
fn stated_ranges(text: &str) -> Vec<(String, f64, f64)> {
    let Some(line) = text.lines().find_map(|l| l.strip_prefix("# measures:")) else {
        return Vec::new();
    };
    line.split(',')
        .map(|item| {
            let (name, range) = item.trim().rsplit_once(' ').expect("`name a..b`");
            let (lo, hi) = range.split_once("..").expect("a..b");
            (name.to_string(), lo.parse().unwrap(), hi.parse().unwrap())
        })
        .collect()
}

#[test]
fn every_category_preset_has_the_measures_it_states() {
    let mut checked = 0;
    // The category presets state their measures; the example and the other models' presets
    // do not.
    for (name, path, text) in peristome::presets::ALL {
        let loaded = Loaded::from_text(text, path).unwrap();
        let h2 = loaded.config.parameters.table("h2").unwrap_or(&[0.0]);
        let rise = h2[h2.len() - 1] - h2[0];
        let (surface, _) = loaded.surface().unwrap();
        let m = measures(&surface, loaded.kernels(), 129);
        for (measure, lo, hi) in stated_ranges(text) {
            let value = match measure.as_str() {
                "W2/L" => m.relative_width,
                "W2/W1" => m.flaring,
                "H/W1" => m.rib_prominence,
                "phi" => m.tilt,
                // The rise of the proximal end above the distal one, from the h2 table.
                "rise/L" => rise / m.length,
                other => panic!("{path}: unknown measure {other}"),
            };
            assert!(
                (lo..=hi).contains(&value),
                "{name}: {measure} = {value} is outside {lo}..{hi}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 6 * 4, "{checked} measures checked");
}

#[test]
fn every_preset_runs_without_failures() {
    for (name, path, text) in peristome::presets::ALL {
        let loaded = Loaded::from_text(text, path).unwrap();
        let kernels = loaded.kernels();
        let (surface, settings) = loaded.surface().unwrap();
        check_metric(&surface, kernels).unwrap_or_else(|e| panic!("{name}: {e}"));
        let seeds = seed_surface(&surface, kernels, 0.2, 100_000).unwrap();
        assert!(seeds.len() > 10, "{name}: {} seeds", seeds.len());
        let runs = run_trajectories(&surface, kernels, &seeds, &settings).unwrap();
        let failed = runs
            .iter()
            .filter(|t| t.outcome() == Outcome::Failed)
            .count();
        assert_eq!(failed, 0, "{name}");
        let area = area_converged(&surface, kernels, 1e-6, AREA_MAX_PANELS);
        assert!(
            area.value > 0.0 && area.error < 1e-3 * area.value,
            "{name}: {area:?}"
        );
    }
}

#[test]
fn surface_prints_the_measures_of_a_preset_given_by_name() {
    let out = support::cli::peristome()
        .args(["surface", "cylindrical", "--grid", "3", "3", "--json"])
        .output()
        .unwrap();
    let report = support::cli::json_of(&out);
    assert_eq!(report["config"], "presets/cylindrical.toml");
    let (_, text) = peristome::presets::by_name("cylindrical").unwrap();
    for (measure, lo, hi) in stated_ranges(text) {
        let key = match measure.as_str() {
            "W2/L" => "relative_width",
            "W2/W1" => "flaring",
            "H/W1" => "rib_prominence",
            "phi" => "tilt",
            _ => continue,
        };
        let value = report["measures"][key].as_f64().unwrap();
        assert!((lo..=hi).contains(&value), "{measure} = {value}");
    }
}
