//! Runs the `peristome` binary as a user would.

use assert_cmd::Command;

fn peristome() -> Command {
    Command::cargo_bin("peristome").expect("binary is built")
}

#[test]
fn codegen_prints_parsable_rust_and_op_counts_for_the_default_model() {
    let out = peristome().arg("codegen").output().unwrap();
    assert!(out.status.success());
    let code = String::from_utf8(out.stdout).unwrap();
    syn::parse_file(&code).expect("stdout is Rust");
    assert!(code.starts_with("// Generated from models/peristome.model"));
    for kernel in [
        "fn position",
        "fn metric",
        "fn normal",
        "fn accel",
        "fn energy",
    ] {
        assert!(code.contains(kernel), "missing {kernel}");
    }
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("target") && err.contains("ops:"), "{err}");
}

#[test]
fn codegen_of_a_file_matches_the_library() {
    let out = peristome()
        .args(["codegen", "models/torus.model"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let src = std::fs::read_to_string("models/torus.model").unwrap();
    let lib = peristome_codegen::surface_module(&src, "models/torus.model").unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), lib.emitted.code);
}

#[test]
fn codegen_reports_bad_models_with_position_and_exit_code() {
    let dir = std::env::temp_dir().join(format!("peristome-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.model");
    std::fs::write(
        &bad,
        "let s = variable();\nlet theta = variable();\nlet P = sin(s, theta);\n",
    )
    .unwrap();
    let out = peristome().arg("codegen").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.model:3:9: `sin` takes 1 argument, found 2"),
        "{err}"
    );
    let missing = peristome()
        .args(["codegen", "no/such.model"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8(missing.stderr)
        .unwrap()
        .contains("cannot read model file no/such.model"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn probe_prints_consistent_json_for_the_default_config() {
    let out = peristome()
        .args([
            "probe",
            "--s",
            "1.2",
            "--theta",
            "-0.5",
            "--sdot",
            "0.1",
            "--thetadot",
            "0.2",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} missing"));
    let det = f("g11") * f("g22") - f("g12") * f("g12");
    assert!((f("sqrt_det_g").powi(2) - det).abs() < 1e-12 * det.max(1.0));
    let n: Vec<f64> = v["normal"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!((n.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
    let kinetic = 0.5 * (f("g11") * 0.01 + 2.0 * f("g12") * 0.02 + f("g22") * 0.04);
    let z = v["p_cartesian"][2].as_f64().unwrap();
    assert!(
        (f("energy") - (kinetic + z)).abs() < 1e-12,
        "E = T + g z with g = 1"
    );
    assert!(f("theta1") < f("theta") && f("theta") < f("theta2"));
}

#[test]
fn probe_rejects_points_off_the_surface_and_bad_configs() {
    let out = peristome()
        .args(["probe", "--s", "5", "--theta", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("outside the surface"));
    let dir = std::env::temp_dir().join(format!("peristome-probe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string("presets/example.toml")
        .unwrap()
        .replace("tilt = 0.5", "tilt = 0.5\nspin = 1");
    std::fs::write(&bad, text).unwrap();
    let out = peristome()
        .arg("probe")
        .arg(&bad)
        .args(["--s", "1", "--theta", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.toml") && err.contains("spin") && err.contains("line 13"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn capture_writes_a_csv_row_per_seed_and_a_summary_that_adds_up() {
    let dir = std::env::temp_dir().join(format!("peristome-capture-{}", std::process::id()));
    let out = peristome()
        .args(["capture", "--delta", "0.1", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let count = |key: &str| summary[key].as_u64().unwrap();
    let seeds = count("seeds");
    assert!(seeds > 100, "{summary}");
    assert_eq!(
        count("fell_in") + count("fell_out") + count("retained") + count("failed"),
        seeds
    );
    let percent: f64 = [
        "percent_in",
        "percent_out",
        "percent_retained",
        "percent_failed",
    ]
    .iter()
    .map(|k| summary[k].as_f64().unwrap())
    .sum();
    assert!((percent - 100.0).abs() < 1e-9);
    let (area, area_in) = (
        summary["area"].as_f64().unwrap(),
        summary["area_in"].as_f64().unwrap(),
    );
    assert!(area > 0.0 && area_in > 0.0 && area_in <= area);
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("capture.json")).unwrap()).unwrap();
    assert_eq!(on_disk["fell_in"], summary["fell_in"]);
    let csv = std::fs::read_to_string(dir.join("capture.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len() as u64, seeds);
    let fell_in = rows
        .iter()
        .filter(|r| r.split(',').nth(2) == Some("in"))
        .count();
    assert_eq!(fell_in as u64, count("fell_in"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn capture_reads_seeds_from_a_csv_and_names_a_bad_line() {
    let dir = std::env::temp_dir().join(format!("peristome-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("seeds.csv");
    std::fs::write(&good, "s,theta\n0.5,0.0\n1.0,1.0\n").unwrap();
    let out = peristome()
        .arg("capture")
        .arg("--seeds")
        .arg(&good)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["seeds"], 2);
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "s,theta\n0.5,0.0\n1.0;1.0\n").unwrap();
    let out = peristome()
        .arg("capture")
        .arg("--seeds")
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("bad.csv:3"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
