//! Limits before work: requests that cannot finish or fit are refused before the work, with
//! advice that works (the advised values are run here), and surfaces that overlap themselves
//! are refused before integration.

use std::path::Path;

use crate::support;

use support::cli::{assert_success, peristome, scratch};

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn refused(args: &[&str]) -> String {
    let out = peristome().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} was not refused");
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    stderr_of(&out)
}

#[test]
fn a_trajectory_sampled_too_finely_is_refused_with_a_dt_that_fits() {
    let started = std::time::Instant::now();
    let err = refused(&["trajectory", "--s", "0.4", "--theta", "1.0", "--dt", "1e-9"]);
    // Refused before any memory is spent (the run that took 21.5 GB took 67 s).
    assert!(started.elapsed().as_secs() < 30);
    assert!(err.contains("more than the 1000000 that fit"), "{err}");
    let advised = err
        .split("use --dt ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("{err}"));
    let out = peristome()
        .args([
            "trajectory",
            "--s",
            "0.4",
            "--theta",
            "1.0",
            "--json",
            "--dt",
            advised,
        ])
        .output()
        .unwrap();
    assert_success(&out);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let samples = report["samples"].as_u64().unwrap();
    assert!((900_000..=1_000_000).contains(&samples), "{samples}");
}

#[test]
fn a_ribs_study_past_its_work_limit_is_refused_up_front() {
    // Wavenumber 1e4 on the example: about 144,000 seeds per height and family.
    let started = std::time::Instant::now();
    let err = refused(&["ribs", "--wavenumber", "1e4", "--quiet"]);
    assert!(started.elapsed().as_secs() < 60);
    assert!(
        err.contains("the ribs study would run")
            && err.contains("trajectories")
            && err.contains("--max-work"),
        "{err}"
    );
    let trajectories: usize = err
        .split("would run ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    // 3 families x 6 heights x the seeds of `capture --check` at this wavenumber (even
    // sharpness m = 4 and 40 share the valleys; m = 1 has half as many, where cos = -1).
    assert!(trajectories > 3 * 6 * 100_000, "{trajectories}");
    // The default study fits, and its estimate is within reach of what it then runs.
    use peristome::study::ribs::{check_work, ribs_work, RibsPlan, DEFAULT_MAX_WORK};
    let loaded = peristome::loaded::Loaded::from_path(None).unwrap();
    let plan = RibsPlan {
        to: 0.02,
        steps: 2,
        wavenumber: 40.0,
        delta: 0.2,
        valleys: peristome_runtime::Valleys::True,
    };
    let work = ribs_work(&loaded, &plan, DEFAULT_MAX_WORK).unwrap();
    assert!(!work.lower_bound);
    check_work(&work, &plan, DEFAULT_MAX_WORK).unwrap();
    let steps =
        peristome::study::ribs::ribs_study(&loaded, &plan, &peristome::study::control::Unwatched)
            .unwrap();
    assert_eq!(steps.len(), 3 * 2);
    // The count is the seeds at height 0: exact for even m, an upper bound for m = 1.
    let seeds: usize = steps.iter().map(|s| s.row.seeds).sum();
    assert!(seeds <= work.trajectories && seeds * 20 >= work.trajectories * 19);
    let even: usize = steps
        .iter()
        .filter(|s| s.sharpness % 2 == 0)
        .map(|s| s.row.seeds)
        .sum();
    assert_eq!(even, 2 * 2 * steps[2].row.seeds.max(steps[3].row.seeds));
    // With a limit below the estimate: refused, and the advised number of heights fits.
    // (The estimate is proportional to the heights: 4 of them are twice the 2 above.)
    let tight = work.rhs_evaluations * 2.0 * 0.8;
    let mut many = plan;
    many.steps = 4;
    let four = ribs_work(&loaded, &many, tight).unwrap();
    assert_eq!(four.rhs_evaluations, 2.0 * work.rhs_evaluations);
    let e = check_work(&four, &many, tight).unwrap_err().to_string();
    assert!(e.contains("--steps 3 (or fewer) fits"), "{e}");
    many.steps = 3;
    let three = ribs_work(&loaded, &many, tight).unwrap();
    check_work(&three, &many, tight).unwrap();
    // Where only the fewest heights (2) fit, the advice says so without "or fewer".
    let two_fit = work.rhs_evaluations * 1.2;
    many.steps = 4;
    let e = check_work(&four, &many, two_fit).unwrap_err().to_string();
    assert!(e.contains("--steps 2 fits;"), "{e}");
    assert!(!e.contains("or fewer"), "{e}");
}

#[test]
fn too_many_valleys_are_refused_whatever_delta_with_a_wavenumber_that_fits() {
    let dir = scratch("limits-valleys");
    std::fs::create_dir_all(&dir).unwrap();
    let ribbed = peristome::presets::by_name("ribbed").unwrap().1;
    let config = |w: &str| {
        let path = dir.join(format!("w{w}.toml"));
        std::fs::write(
            &path,
            ribbed.replace("wavenumber = 60.0", &format!("wavenumber = {w}")),
        )
        .unwrap();
        path
    };
    let huge = config("1e7");
    let err = refused(&["capture", "--check", "--delta", "5", huge.to_str().unwrap()]);
    assert!(err.contains("a larger delta does not help"), "{err}");
    let most = err.rsplit("at most ").next().unwrap().trim();
    most.parse::<f64>().unwrap_or_else(|e| panic!("{err}: {e}"));
    let fits = config(most);
    let out = peristome()
        .args(["capture", "--check", "--delta", "5"])
        .arg(&fits)
        .output()
        .unwrap();
    assert_success(&out);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_empty_or_header_only_seeds_file_is_an_error() {
    let dir = scratch("limits-seeds");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in [("empty.csv", ""), ("header.csv", "s,theta\n")] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let err = refused(&["capture", "--seeds", path.to_str().unwrap()]);
        assert!(
            err.contains(&format!(
                "{}: no seeds: expected lines `s,theta`",
                path.display()
            )),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn surfaces_that_overlap_themselves_are_refused_before_integration() {
    let dir = scratch("limits-overlap");
    std::fs::create_dir_all(&dir).unwrap();
    let example = peristome::presets::DEFAULT.1;
    let edges = |t1: &str, t2: &str| {
        let mut lines: Vec<String> = example.lines().map(str::to_string).collect();
        for line in &mut lines {
            if line.starts_with("theta1") {
                *line = format!("theta1 = [{t1}, {t1}, {t1}, {t1}, {t1}]");
            } else if line.starts_with("theta2") {
                *line = format!("theta2 = [{t2}, {t2}, {t2}, {t2}, {t2}]");
            }
        }
        lines.join("\n")
    };
    let wound = dir.join("wound.toml");
    std::fs::write(&wound, edges("-6.0", "6.0")).unwrap();
    let out_dir = dir.join("out");
    let out = peristome()
        .args(["capture", "--out"])
        .arg(&out_dir)
        .arg(&wound)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = stderr_of(&out);
    assert!(
        err.contains("more than a full turn, so the surface overlaps itself")
            && err.contains("narrow the edges theta1, theta2"),
        "{err}"
    );
    assert!(!Path::new(&out_dir).join("capture.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
