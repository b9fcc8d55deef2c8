//! No silently wrong or meaningless answer (issue 21): the prey figures follow the given prey,
//! A_in of seeds from a file is marked not applicable, few seeds warn with their uncertainty,
//! one rule for step counts, probes off the edges refused, numbers at every magnitude, and flags
//! that would be ignored refused.

use crate::support;

use support::cli::{assert_success, json_of, peristome, scratch};

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `args`, expects exit status 2 and returns stderr.
fn refused(args: &[&str]) -> String {
    let out = peristome().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?} was not refused");
    stderr_of(&out)
}

#[test]
fn prey_figures_are_of_the_given_alpha_and_rho() {
    let dir = scratch("prey-given");
    let (default, given) = (dir.join("default"), dir.join("given"));
    assert_success(
        &peristome()
            .arg("prey")
            .arg("--out")
            .arg(&default)
            .output()
            .unwrap(),
    );
    let args = ["prey", "--alpha", "0.6", "--rho", "0.8"];
    assert_success(
        &peristome()
            .args(args)
            .arg("--out")
            .arg(&given)
            .output()
            .unwrap(),
    );
    let table = |d: &std::path::Path| std::fs::read_to_string(d.join("prey-theta-c.csv")).unwrap();
    assert_ne!(
        table(&default),
        table(&given),
        "the panel ignores alpha and rho"
    );
    // The table's theta_c at mu = 0.3 is the report's for the same prey, and the direct
    // two-contact solve (an independent route) agrees with it.
    let report = json_of(
        &peristome()
            .args(args)
            .args(["--mu", "0.3", "--json"])
            .output()
            .unwrap(),
    );
    let row = table(&given)
        .lines()
        .find(|l| l.starts_with("0.3,"))
        .expect("a row at mu = 0.3")
        .to_string();
    let theta_c: f64 = row.split(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(theta_c, report["theta_c"].as_f64().unwrap());
    assert!((theta_c - report["theta_c_direct"].as_f64().unwrap()).abs() < 1e-9);
    // Each figure says which prey it shows.
    for figure in ["prey-theta-c.svg", "prey-efficiency.svg", "prey-gain.svg"] {
        let svg = std::fs::read_to_string(given.join(figure)).unwrap();
        assert!(svg.contains("0.6"), "{figure} does not name alpha = 0.6");
    }
    let svg = std::fs::read_to_string(given.join("prey-theta-c.svg")).unwrap();
    assert!(
        svg.contains("rho = 0.8"),
        "the theta_c panel does not name rho"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_capture_from_a_seeds_file_marks_a_in_not_applicable() {
    let dir = scratch("seeds-a-in");
    std::fs::create_dir_all(&dir).unwrap();
    let seeds = dir.join("seeds.csv");
    std::fs::write(&seeds, "s,theta\n0.5,0.0\n1.0,1.0\n1.5,0.2\n").unwrap();
    let run = |json: bool| {
        let mut command = peristome();
        command.arg("capture").arg("--seeds").arg(&seeds);
        if json {
            command.arg("--json");
        }
        command.output().unwrap()
    };
    let summary = json_of(&run(true));
    assert!(summary["area_in"].is_null(), "{summary}");
    assert!(summary["area"].as_f64().unwrap() > 0.0);
    let table = run(false);
    assert_success(&table);
    assert!(stdout_of(&table).contains("area A_in  n/a: seeds from a file"));
    // Spread seeds keep their A_in.
    let spread = json_of(
        &peristome()
            .args(["capture", "--delta", "0.1", "--json"])
            .output()
            .unwrap(),
    );
    let expected =
        spread["percent_in"].as_f64().unwrap() / 100.0 * spread["area"].as_f64().unwrap();
    assert!((spread["area_in"].as_f64().unwrap() - expected).abs() < 1e-12);
    // The valley rule does not apply to seeds from a file: refused, not ignored.
    let err = refused(&[
        "capture",
        "--seeds",
        seeds.to_str().unwrap(),
        "--valleys",
        "reference",
    ]);
    assert!(err.contains("--valleys"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn few_seeds_warn_with_the_standard_error() {
    // One seed: 100 % fell in, which means nothing; the warning gives the worst-case error.
    let out = peristome()
        .args(["capture", "--delta", "10"])
        .output()
        .unwrap();
    assert_success(&out);
    let err = stderr_of(&out);
    assert!(
        err.contains("warning: only 1 seed (fewer than 100)"),
        "{err}"
    );
    assert!(
        err.contains("0.0 percentage points here and up to 50.0"),
        "{err}"
    );
    // A few dozen seeds: the binomial standard error of this run's fraction, by hand.
    let out = peristome()
        .args(["capture", "--delta", "0.2", "--json"])
        .output()
        .unwrap();
    let summary = json_of(&out);
    let (n, k) = (
        summary["seeds"].as_f64().unwrap(),
        summary["fell_in"].as_f64().unwrap(),
    );
    assert!(n < 100.0);
    let p = k / n;
    let error = format!(
        "{:.1} percentage points here",
        100.0 * (p * (1.0 - p) / n).sqrt()
    );
    assert!(stderr_of(&out).contains(&error), "{}", stderr_of(&out));
    // From 100 seeds up, no warning.
    let out = peristome()
        .args(["capture", "--delta", "0.1"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(!stderr_of(&out).contains("warning"), "{}", stderr_of(&out));
}

#[test]
fn every_study_counts_steps_by_one_rule() {
    for (command, flag) in [
        (
            &["sweep", "--param", "flaring", "--from", "0", "--to", "1"][..],
            "--steps",
        ),
        (&["energy"][..], "--steps"),
        (&["ribs"][..], "--steps"),
        (
            &["reproduce", "--out", "/nonexistent/never"][..],
            "--flaring-steps",
        ),
        (
            &["reproduce", "--out", "/nonexistent/never"][..],
            "--ribs-steps",
        ),
    ] {
        for steps in ["1", "1001"] {
            let mut args = command.to_vec();
            args.extend([flag, steps]);
            let err = refused(&args);
            assert!(
                err.contains(&format!("{flag} must be between 2 and 1000")),
                "{args:?}: {err}"
            );
        }
        // The rule is stated in --help.
        let help = peristome().args([command[0], "--help"]).output().unwrap();
        let help = stdout_of(&help);
        assert!(help.contains("2 to 1000"), "{} --help: {help}", command[0]);
    }
}

#[test]
fn a_probe_off_the_edges_is_refused_like_a_trajectory() {
    let point = ["--s", "1", "--theta", "3"];
    let probe = refused(&[&["probe"][..], &point].concat());
    let trajectory = refused(&[&["trajectory"][..], &point].concat());
    assert!(
        probe.contains("--theta 3 is outside the surface: at s = 1"),
        "{probe}"
    );
    assert_eq!(probe, trajectory);
}

#[test]
fn numbers_print_sensibly_at_every_magnitude() {
    let out = peristome()
        .args(["surface", "--mu", "1e308", "--grid", "11", "5"])
        .output()
        .unwrap();
    assert_success(&out);
    let text = stdout_of(&out);
    assert!(text.contains("stable at mu = 1e308  "), "{text}");
    assert!(text.lines().all(|l| l.len() < 120), "{text}");
    let out = peristome()
        .args(["stability", "--mu", "1e-300", "--grid", "11", "5"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(
        stdout_of(&out).contains("stable at mu = 1e-300 "),
        "{}",
        stdout_of(&out)
    );
    let out = peristome()
        .args(["probe", "--s", "1e-300", "--theta", "0"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(
        stdout_of(&out).contains("at s = 1e-300, theta = 0 "),
        "{}",
        stdout_of(&out)
    );
    let out = peristome()
        .args(["prey", "--mu", "1e300"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(
        stdout_of(&out).lines().all(|l| l.len() < 120),
        "{}",
        stdout_of(&out)
    );
}

#[test]
fn flags_that_would_be_ignored_are_refused() {
    // A study read from a folder cannot also be run with other settings.
    for extra in [&["--to", "3"][..], &["--steps", "5"], &["--delta", "0.1"]] {
        let err = refused(&[&["energy", "--sweep", "somewhere"][..], extra].concat());
        assert!(err.contains("cannot be used with"), "{err}");
    }
    // Rib settings outside a rib sweep, or beside a config's own [ribs].
    let err = refused(&[
        "sweep",
        "--param",
        "mu",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "2",
        "--sharpness",
        "40",
    ]);
    assert!(err.contains("does not use them"), "{err}");
    let err = refused(&[
        "sweep",
        "ribbed",
        "--param",
        "ribs",
        "--from",
        "0",
        "--to",
        "0.01",
        "--steps",
        "2",
        "--wavenumber",
        "60",
    ]);
    assert!(err.contains("has a [ribs] table"), "{err}");
    // No error passes a NaN tolerance.
    let err = refused(&["verify", "--points", "3", "--tolerance", "NaN"]);
    assert!(
        err.contains("--tolerance must be a positive number"),
        "{err}"
    );
}

#[test]
fn energy_refuses_a_sweep_of_another_parameter_and_prints_de() {
    let dir = scratch("energy-de");
    let mu = dir.join("mu");
    let out = peristome()
        .args([
            "sweep", "--param", "mu", "--from", "0.2", "--to", "0.4", "--steps", "2", "--delta",
            "0.3", "--out",
        ])
        .arg(&mu)
        .output()
        .unwrap();
    assert_success(&out);
    let out = peristome()
        .arg("energy")
        .arg("--sweep")
        .arg(&mu)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("is not a flaring sweep"),
        "{}",
        stderr_of(&out)
    );
    // energy --json carries W2/W1 and dE of every step: dE = c_g A_in^beta_g - A^beta_c from
    // the sweep's own A and A_in.
    let flaring = dir.join("flaring");
    let out = peristome()
        .args([
            "sweep", "--param", "flaring", "--from", "0", "--to", "1", "--steps", "2", "--delta",
            "0.3", "--json", "--out",
        ])
        .arg(&flaring)
        .output()
        .unwrap();
    let rows = json_of(&out);
    let curves = json_of(
        &peristome()
            .arg("energy")
            .arg("--sweep")
            .arg(&flaring)
            .arg("--json")
            .output()
            .unwrap(),
    );
    let curves = curves.as_array().unwrap();
    assert_eq!(curves.len(), 54);
    for curve in curves {
        let f = |k: &str| curve[k].as_f64().unwrap();
        for (i, row) in rows.as_array().unwrap().iter().enumerate() {
            let g = |k: &str| row[k].as_f64().unwrap();
            let de = f("c_g") * g("area_in").powf(f("beta_g")) - g("area").powf(f("beta_c"));
            assert!((curve["dE"][i].as_f64().unwrap() - de).abs() < 1e-12 * (1.0 + de.abs()));
            assert_eq!(curve["flaring"][i], row["flaring"]);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn probe_and_verify_write_what_they_print_as_json() {
    let dir = scratch("probe-verify-out");
    for (args, file) in [
        (
            &["probe", "--s", "1.2", "--theta", "0.5", "--json"][..],
            "probe.json",
        ),
        (&["verify", "--points", "5", "--json"][..], "verify.json"),
    ] {
        let out = peristome()
            .args(args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert_success(&out);
        let written = std::fs::read_to_string(dir.join(file)).unwrap();
        assert_eq!(written.trim_end(), stdout_of(&out).trim_end(), "{file}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn options_whose_output_would_mislead_are_refused() {
    // Outcomes of the mesh's vertices with no mesh written.
    let err = refused(&["surface", "--capture", "--grid", "5", "3"]);
    assert!(err.contains("--out"), "{err}");
    // A sweep of one value repeated, and a friction coefficient that the sweep overrides.
    let err = refused(&[
        "sweep", "--param", "flaring", "--from", "1", "--to", "1", "--steps", "3",
    ]);
    assert!(
        err.contains("every step would repeat that one value"),
        "{err}"
    );
    let err = refused(&[
        "sweep", "--param", "mu", "--from", "0.1", "--to", "0.2", "--steps", "2", "--mu", "0.3",
    ]);
    assert!(err.contains("which --param mu steps"), "{err}");
    // Ribs without a wavenumber are a uniform thickening, not ribs.
    let err = refused(&["ribs", "--wavenumber", "0", "--steps", "2"]);
    assert!(
        err.contains("--wavenumber must be a positive number"),
        "{err}"
    );
    let err = refused(&[
        "sweep",
        "--param",
        "ribs",
        "--from",
        "0",
        "--to",
        "0.01",
        "--steps",
        "2",
        "--wavenumber",
        "0",
    ]);
    assert!(
        err.contains("--wavenumber must be a positive number"),
        "{err}"
    );
    // A seeds file with no seeds is not a capture of 0 %.
    let dir = scratch("no-seeds");
    std::fs::create_dir_all(&dir).unwrap();
    let empty = dir.join("empty.csv");
    std::fs::write(&empty, "s,theta\n").unwrap();
    let err = refused(&["capture", "--seeds", empty.to_str().unwrap()]);
    assert!(err.contains("empty.csv: no seeds"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn negative_numbers_get_a_range_error_not_a_parsing_tip() {
    for args in [
        &["fit", "example", "--target", "W2/W1=2", "--tolerance", "-1"][..],
        &["ribs", "--to", "-0.01"],
        &["ribs", "--wavenumber", "-5"],
        &["energy", "--to", "-1"],
        &["trajectory", "--s", "0.4", "--theta", "1", "--dt", "-0.1"],
        &["verify", "--tolerance", "-1"],
        &[
            "reproduce",
            "--flaring-to",
            "-1",
            "--out",
            "/nonexistent/never",
        ],
    ] {
        let err = refused(args);
        assert!(!err.contains("tip: to pass"), "{args:?}: {err}");
        assert!(err.contains("must be"), "{args:?}: {err}");
    }
}

#[test]
fn a_valley_rule_without_ribs_is_refused() {
    for args in [
        &["capture", "--valleys", "reference"][..],
        &["energy", "--valleys", "reference"],
        &[
            "sweep",
            "--param",
            "flaring",
            "--from",
            "0",
            "--to",
            "1",
            "--steps",
            "2",
            "--valleys",
            "reference",
        ],
    ] {
        let err = refused(args);
        assert!(
            err.contains("--valleys chooses where a ribbed surface is seeded"),
            "{args:?}: {err}"
        );
    }
    // On a ribbed config, and in a rib sweep, it applies.
    let out = peristome()
        .args([
            "capture",
            "ribbed",
            "--delta",
            "0.3",
            "--valleys",
            "reference",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(json_of(&out)["valleys"], "reference");
}
