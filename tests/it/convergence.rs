//! `capture --discretisation` and `capture --converge TOL`: the runs they make are the runs
//! `capture --delta` makes at those spacings, the refinement stops within TOL, and what cannot
//! finish is refused before any trajectory.

use crate::support;
use support::cli::{assert_success, json_of, peristome, scratch};

fn capture_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["capture", "torus", "--json", "--quiet"];
    all.extend_from_slice(args);
    json_of(&peristome().args(&all).output().unwrap())
}

#[test]
fn discretisation_is_the_run_at_half_the_spacing() {
    let coarse = capture_json(&["--delta", "0.2", "--discretisation"]);
    let finer = capture_json(&["--delta", "0.1"]);
    let d = &coarse["discretisation"];
    assert_eq!(d["delta"].as_f64(), Some(0.1));
    for key in ["seeds", "percent_in", "area_in", "area_in_error"] {
        assert_eq!(d[key], finer[key], "{key}");
    }
    let change = d["area_in_change"].as_f64().unwrap();
    let by_hand = finer["area_in"].as_f64().unwrap() - coarse["area_in"].as_f64().unwrap();
    assert_eq!(change, by_hand);
    // A plain run has no such key.
    assert!(finer.get("discretisation").is_none());
}

#[test]
fn converge_stops_within_the_tolerance_and_its_last_run_is_a_plain_run() {
    // On the torus from delta 0.2: A_in changes by about 0.37 and then 0.036.
    let tolerance = 0.1;
    let out = peristome()
        .args(["capture", "torus", "--json", "--quiet", "--delta", "0.2"])
        .args(["--converge", &tolerance.to_string()])
        .output()
        .unwrap();
    let summary = json_of(&out);
    let steps = summary["convergence"].as_array().unwrap();
    assert!(steps.len() >= 2, "{steps:?}");
    let change = |s: &serde_json::Value| s["area_in_change"].as_f64().unwrap().abs();
    assert!(steps[0]["area_in_change"].is_null());
    assert!(change(steps.last().unwrap()) < tolerance);
    for step in &steps[1..steps.len() - 1] {
        assert!(change(step) >= tolerance, "stopped late: {steps:?}");
    }
    for (k, step) in steps.iter().enumerate() {
        assert_eq!(step["delta"].as_f64(), Some(0.2 / f64::from(1 << k)));
    }
    // Each run printed as it finished (on stderr with --json).
    let printed = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        printed
            .lines()
            .filter(|l| l.contains(" seeds  in "))
            .count(),
        steps.len()
    );
    // The result is the run `capture --delta` makes at the last spacing.
    let last = steps.last().unwrap()["delta"].as_f64().unwrap();
    let plain = capture_json(&["--delta", &last.to_string()]);
    for key in [
        "seeds",
        "fell_in",
        "area_in",
        "area_in_error",
        "percent_in_error",
    ] {
        assert_eq!(summary[key], plain[key], "{key}");
    }
}

#[test]
fn converge_refuses_up_front_what_cannot_finish_and_keeps_what_did_not_settle() {
    let dir = scratch("converge");
    // delta 0.05 then 0.025 (about 4000 seeds): two spacings do not fit under 2000.
    let refused = peristome()
        .args([
            "capture",
            "--converge",
            "1e-3",
            "--max-seeds",
            "2000",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8(refused.stderr).unwrap();
    assert!(
        err.contains("--converge cannot finish") && err.contains("2000"),
        "{err}"
    );
    assert!(!dir.join("capture.csv").exists(), "nothing runs");
    for bad in [["--converge", "0"], ["--converge", "-1"]] {
        let run = peristome().args(["capture"]).args(bad).output().unwrap();
        assert_eq!(run.status.code(), Some(2));
        assert!(String::from_utf8(run.stderr)
            .unwrap()
            .contains("positive tolerance"));
    }
    let run = peristome()
        .args(["capture", "--converge", "0.1", "--seeds", "x.csv"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    // A tolerance out of reach under the cap: every run is printed, the finest is written,
    // and the command fails saying so.
    let out = peristome()
        .args([
            "capture",
            "torus",
            "--quiet",
            "--delta",
            "0.2",
            "--converge",
            "1e-12",
        ])
        .args(["--max-seeds", "500", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("A_in did not settle"), "{err}");
    let printed = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        printed
            .lines()
            .filter(|l| l.contains(" seeds  in "))
            .count(),
        2,
        "{printed}"
    );
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("capture.json")).unwrap()).unwrap();
    assert_eq!(written["delta"].as_f64(), Some(0.1));
    assert_eq!(written["convergence"].as_array().unwrap().len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_success(
        &peristome()
            .args(["capture", "--check", "--converge", "0.01"])
            .output()
            .unwrap(),
    );
    // No seeds at all is refused by the parser, naming the flag (it had reached the advice's
    // rounding of 0, which overflowed in a debug build).
    let none = peristome()
        .args([
            "capture",
            "ribbed",
            "--converge",
            "0.01",
            "--max-seeds",
            "0",
        ])
        .output()
        .unwrap();
    assert!(!none.status.success());
    let err = String::from_utf8_lossy(&none.stderr);
    assert!(
        err.contains("--max-seeds") && err.contains("at least 1 seed"),
        "{err}"
    );
}
