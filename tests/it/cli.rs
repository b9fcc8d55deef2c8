//! Runs the `peristome` binary as a user would.

use crate::support;

use support::cli::{assert_success, check_png, json_of, peristome, scratch};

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
    let dir = scratch("cli");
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
    // A model without P: the missing name first, the way out for non-surfaces after it.
    let no_p = dir.join("no_p.model");
    let frame = "let [T, N, B] = frame(s, [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);";
    let text = format!("let s = variable();\nlet theta = variable();\n{frame}\n");
    std::fs::write(&no_p, text).unwrap();
    let out = peristome().arg("codegen").arg(&no_p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    let (missing, hint) = (err.find("`P`"), err.find("--bindings"));
    assert!(
        missing.is_some() && hint.is_some() && missing < hint,
        "the missing `P` before the --bindings hint: {err}"
    );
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
    assert_success(&out);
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
    let dir = scratch("probe");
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
    let dir = scratch("capture");
    let out = peristome()
        .args(["capture", "--delta", "0.1", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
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
    // Each fraction's error is the binomial standard error of its own count, by hand here:
    // sqrt(p (1 - p) / n) in percentage points, and A times that of the fall-in fraction.
    let n = seeds as f64;
    for (count_key, key) in [
        ("fell_in", "percent_in_error"),
        ("fell_out", "percent_out_error"),
        ("retained", "percent_retained_error"),
        ("failed", "percent_failed_error"),
    ] {
        let p = count(count_key) as f64 / n;
        let by_hand = 100.0 * (p * (1.0 - p) / n).sqrt();
        let got = summary[key].as_f64().unwrap();
        assert!(
            (got - by_hand).abs() <= 1e-12 * (1.0 + by_hand),
            "{key}: {got} vs {by_hand}"
        );
    }
    let p_in = count("fell_in") as f64 / n;
    let area_in_by_hand = area * (p_in * (1.0 - p_in) / n).sqrt();
    let area_in_error = summary["area_in_error"].as_f64().unwrap();
    assert!(area_in_error > 0.0);
    assert!(
        (area_in_error - area_in_by_hand).abs() < 1e-12,
        "{area_in_error} vs {area_in_by_hand}"
    );
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("capture.json")).unwrap()).unwrap();
    assert_eq!(on_disk["fell_in"], summary["fell_in"]);
    let csv = std::fs::read_to_string(dir.join("capture.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len() as u64, seeds);
    let fell_in = rows
        .iter()
        .filter(|r| r.split(',').nth(3) == Some("in"))
        .count();
    assert_eq!(fell_in as u64, count("fell_in"));
    // Rows in seed order, numbered from 0.
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.split(',').next(), Some(i.to_string().as_str()));
    }
    check_png(&dir.join("capture-s-theta.png"));
    check_png(&dir.join("capture-top.png"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn capture_reads_seeds_from_a_csv_and_names_a_bad_line() {
    let dir = scratch("seeds");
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
    assert_success(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["seeds"], 2);
    // As a table with --out, it says what it wrote and where; every file it names is there.
    let written = dir.join("written");
    let out = peristome()
        .arg("capture")
        .arg("--seeds")
        .arg(&good)
        .arg("--out")
        .arg(&written)
        .output()
        .unwrap();
    assert_success(&out);
    let stdout = String::from_utf8(out.stdout).unwrap();
    let named: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("wrote"))
        .map(str::trim)
        .collect();
    let want: Vec<String> = [
        "capture.csv",
        "capture.json",
        "capture-s-theta.png",
        "capture-s-theta.svg",
        "capture-top.png",
        "capture-top.svg",
    ]
    .iter()
    .map(|f| written.join(f).display().to_string())
    .collect();
    assert_eq!(named, want, "{stdout}");
    for file in &want {
        assert!(std::path::Path::new(file).is_file(), "{file} written");
    }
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

#[test]
fn surface_meshes_have_both_halves_and_their_fields() {
    let dir = scratch("surface");
    let out = peristome()
        .args([
            "surface",
            "--grid",
            "11",
            "7",
            "--capture",
            "--json",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let report = json_of(&out);
    // The 2 x 7 vertices at the ends s1 and sn lie on x = 0: shared by both halves.
    let (vertices, triangles) = (2 * 11 * 7 - 2 * 7, 4 * 10 * 6);
    assert_eq!(report["vertices"], vertices);
    assert_eq!(report["triangles"], triangles);
    let m = &report["measures"];
    assert!((m["length"].as_f64().unwrap() - 3.0).abs() < 1e-12, "{m}");
    assert!(m["max_width"].as_f64().unwrap() >= m["min_width"].as_f64().unwrap());
    let fraction = report["stable_fraction"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&fraction));
    // OBJ: vertex and face lines.
    let obj = std::fs::read_to_string(dir.join("surface.obj")).unwrap();
    assert_eq!(
        obj.lines().filter(|l| l.starts_with("v ")).count(),
        vertices
    );
    assert_eq!(
        obj.lines().filter(|l| l.starts_with("f ")).count(),
        triangles
    );
    // PLY: the header's counts and properties, then that many rows.
    let ply = std::fs::read_to_string(dir.join("surface.ply")).unwrap();
    assert!(ply.contains(&format!("element vertex {vertices}")));
    assert!(ply.contains(&format!("element face {triangles}")));
    assert!(ply.contains("property double friction_ratio"));
    for field in ["stable", "outcome"] {
        assert!(ply.contains(&format!("property uchar {field}")), "{field}");
    }
    let body: Vec<&str> = ply.split("end_header\n").nth(1).unwrap().lines().collect();
    assert_eq!(body.len(), vertices + triangles);
    // x y z, the normal, three fields.
    assert_eq!(body[0].split_whitespace().count(), 9);
    // VTK: points, polygons and three scalar fields.
    let vtk = std::fs::read_to_string(dir.join("surface.vtk")).unwrap();
    assert!(vtk.contains(&format!("POINTS {vertices} double")));
    assert!(vtk.contains(&format!("POLYGONS {triangles} {}", 4 * triangles)));
    assert_eq!(vtk.matches("SCALARS").count(), 3);
    // The two halves mirror each other across x = 0.
    let points: Vec<Vec<f64>> = obj
        .lines()
        .filter(|l| l.starts_with("v "))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .take(3)
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect();
    // The right half's 11 x 7 first, then the mirror images of its rows 1 to 9.
    let half = 11 * 7;
    for k in 7..half - 7 {
        let mirror = half + k - 7;
        assert_eq!(points[k][0], -points[mirror][0]);
        assert_eq!(points[k][1..], points[mirror][1..]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn stability_maps_decode_and_the_fraction_grows_with_mu() {
    let dir = scratch("stability");
    let low = json_of(
        &peristome()
            .args(["stability", "--mu", "0.2", "--json"])
            .output()
            .unwrap(),
    );
    let high = json_of(
        &peristome()
            .args([
                "stability",
                "--mu",
                "1.0",
                "--grid",
                "31",
                "11",
                "--json",
                "--out",
            ])
            .arg(&dir)
            .output()
            .unwrap(),
    );
    let (a, b) = (
        low["stable_fraction"].as_f64().unwrap(),
        high["stable_fraction"].as_f64().unwrap(),
    );
    assert!(0.0 <= a && a < b && b <= 1.0, "{a} {b}");
    let csv = std::fs::read_to_string(dir.join("stability.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 31 * 11);
    let stable = csv.lines().skip(1).filter(|l| l.ends_with(",1")).count();
    assert_eq!(stable as u64, high["grid_stable"].as_u64().unwrap());
    check_png(&dir.join("stability-s-theta.png"));
    check_png(&dir.join("stability-top.png"));
    assert!(std::fs::read_to_string(dir.join("stability-top.svg"))
        .unwrap()
        .contains("<svg"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_trajectory_keeps_its_energy_and_ends_on_an_edge() {
    let dir = scratch("trajectory");
    let out = peristome()
        .args([
            "trajectory",
            "--s",
            "1.2",
            "--theta",
            "0.5",
            "--json",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let report = json_of(&out);
    assert_eq!(report["outcome"], "in");
    let (e0, e1) = (
        report["energy_start"].as_f64().unwrap(),
        report["energy_end"].as_f64().unwrap(),
    );
    assert!((e0 - e1).abs() < 1e-8 * e0.abs());
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, report["samples"].as_u64().unwrap());
    for r in &rows {
        assert!((r[8] - e0).abs() < 1e-8, "energy {} at t = {}", r[8], r[0]);
    }
    assert_eq!(rows.last().unwrap()[0], report["time"].as_f64().unwrap());
    check_png(&dir.join("trajectory-s-theta.png"));
    // Off the surface is an error that says where the surface is.
    let out = peristome()
        .args(["trajectory", "--s", "1.2", "--theta", "3.0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("--theta 3 is outside the surface"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn verify_passes_on_the_generated_kernels_and_fails_at_an_impossible_tolerance() {
    let out = peristome()
        .args(["verify", "--points", "50", "--json"])
        .output()
        .unwrap();
    let worst = json_of(&out);
    let kernels: Vec<&str> = worst
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kernel"].as_str().unwrap())
        .collect();
    assert_eq!(
        kernels,
        ["axes", "tangents", "metric", "normal", "accel", "energy"]
    );
    let out = peristome()
        .args(["verify", "--points", "50", "--tolerance", "1e-20"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("disagree with finite differences"));
}

#[test]
fn verify_passes_on_ribbed_and_toothed_surfaces() {
    // The step in s shrinks with the rib rate m omega alpha, so that steep ribs (m = 40) are
    // resolved; with one fixed step the toothed preset's accelerations missed by 1e-4.
    for preset in ["ribbed", "toothed"] {
        let out = peristome()
            .args([
                "verify",
                preset,
                "--points",
                "100",
                "--tolerance",
                "1e-7",
                "--json",
            ])
            .output()
            .unwrap();
        let worst = json_of(&out);
        for w in worst.as_array().unwrap() {
            assert!(
                w["relative_error"].as_f64().unwrap() < 1e-7,
                "{preset}: {w}"
            );
        }
    }
}

#[test]
fn a_mu_sweep_runs_the_dynamics_once_and_the_stable_share_rises() {
    let dir = scratch("sweep");
    let out = peristome()
        .args([
            "sweep", "--param", "mu", "--from", "0.1", "--to", "0.9", "--steps", "3", "--delta",
            "0.15", "--json", "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let rows = json_of(&out);
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let stable: Vec<f64> = rows
        .iter()
        .map(|r| r["stable_fraction"].as_f64().unwrap())
        .collect();
    assert!(stable[0] < stable[1] && stable[1] < stable[2], "{stable:?}");
    for r in rows {
        assert_eq!(
            r["percent_in"], rows[0]["percent_in"],
            "friction does not enter the dynamics"
        );
        let total: f64 = [
            "percent_in",
            "percent_out",
            "percent_retained",
            "percent_failed",
        ]
        .iter()
        .map(|k| r[k].as_f64().unwrap())
        .sum();
        assert!((total - 100.0).abs() < 1e-9);
        // The fall-in error from the step's own count, by hand.
        let n = r["seeds"].as_f64().unwrap();
        let p = (r["percent_in"].as_f64().unwrap() * n / 100.0).round() / n;
        let by_hand = 100.0 * (p * (1.0 - p) / n).sqrt();
        assert!((r["percent_in_error"].as_f64().unwrap() - by_hand).abs() < 1e-12);
        let area_in_by_hand = r["area"].as_f64().unwrap() * by_hand / 100.0;
        assert!((r["area_in_error"].as_f64().unwrap() - area_in_by_hand).abs() < 1e-12);
    }
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = header
        .iter()
        .position(|h| *h == "percent_in_error")
        .unwrap();
    let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(
        first[column].parse::<f64>().unwrap(),
        rows[0]["percent_in_error"].as_f64().unwrap()
    );
    check_png(&dir.join("sweep.png"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn prey_prints_the_headline_figures_and_draws_the_panels() {
    let dir = scratch("prey");
    let out = peristome()
        .args(["prey", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let r = json_of(&out);
    let value = |k: &str| r[k].as_f64().unwrap();
    // alpha = pi/4 at the optimal size rho* = sqrt(1 - 1/sqrt(2)), gain 3 - 2 sqrt(2).
    assert!((value("rho") - (1.0 - 1.0 / 2f64.sqrt()).sqrt()).abs() < 1e-12);
    assert!((value("gain") - (3.0 - 2.0 * 2f64.sqrt())).abs() < 1e-12);
    assert!((value("theta_c") - value("theta_c_direct")).abs() < 1e-8);
    for panel in ["prey-theta-c", "prey-efficiency", "prey-gain"] {
        check_png(&dir.join(format!("{panel}.png")));
        assert!(dir.join(format!("{panel}.csv")).exists());
    }
    let out = peristome()
        .args(["prey", "--alpha", "0.8", "--rho", "5"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("rho tan(alpha) <= 1"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn reproduce_writes_every_figure_with_a_caption_and_an_index() {
    let dir = scratch("reproduce");
    let out = peristome()
        .args([
            "reproduce",
            "--flaring-steps",
            "3",
            "--ribs-steps",
            "2",
            "--delta",
            "0.15",
            "--json",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    // --json prints the index: every figure with its image, caption and data, as index.md has.
    let index = json_of(&out);
    let figures = index["figures"].as_array().unwrap();
    assert_eq!(figures.len(), 7, "{index}");
    for figure in figures {
        let image = figure["image"].as_str().unwrap();
        assert!(
            md.contains(&format!("]({image})")),
            "{image} is not in index.md"
        );
        assert!(md.contains(figure["caption"].as_str().unwrap()));
        // Every figure but the picture of the surface comes with its data.
        let picture = image == "surface/surface.png";
        assert_eq!(
            figure["data"].as_array().unwrap().is_empty(),
            picture,
            "{image}"
        );
    }
    assert_eq!(index["model"], "peristome");
    // Every image the index shows exists and is a picture; every data link is a file.
    let images: Vec<&str> = md
        .split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .collect();
    let pngs: Vec<&&str> = images.iter().filter(|p| p.ends_with(".png")).collect();
    assert_eq!(pngs.len(), 7, "{md}");
    for link in &images {
        let path = dir.join(link);
        assert!(path.is_file(), "{link} is linked but missing");
        if link.ends_with(".png") {
            check_png(&path);
        }
    }
    // The captions carry this run's numbers: the three-step flaring sweep's first and last
    // W2/W1, and the energy verdict of all nine panels.
    let sweep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("flaring/sweep.json")).unwrap())
            .unwrap();
    let rows = sweep["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for row in [&rows[0], &rows[2]] {
        let w = format!("{:.3}", row["flaring"].as_f64().unwrap());
        assert!(md.contains(&w), "caption lacks W2/W1 = {w}");
    }
    assert_eq!(md.matches("(beta_g = ").count(), 9);
    assert!(md.contains("rho*(pi/4) = 0.5412"));
    // The ribs caption names the valley rule that ran (the true valleys by default).
    assert!(md.contains("(2n + 1) pi for m = 1, where it is -1"));
    assert!(md.contains("17.16% at alpha = pi/4"));
    // Each output names the reference's figure it corresponds to, and the error bars.
    for figure in [
        "The reference's Fig. S5",
        "Panel (a) of the reference's Fig. S7",
        "Panel (b) of the reference's Fig. S7",
        "Panel (c) of the reference's Fig. S7",
        "the main text's Fig. 3",
        "the main text's Fig. 5",
    ] {
        assert!(md.contains(figure), "no caption says {figure}");
    }
    assert_eq!(md.matches("binomial standard error").count(), 2, "{md}");
    // No tick of any figure reads "-0" (or "-0.0", "-0.00"...).
    let mut svgs = 0;
    for sub in ["flaring", "energy", "ribs", "prey"] {
        for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "svg") {
                svgs += 1;
                let svg = std::fs::read_to_string(&path).unwrap();
                for text in svg.split('>').filter_map(|t| t.split('<').next()) {
                    let t = text.trim();
                    let negative_zero =
                        t.starts_with("-0") && t[1..].chars().all(|c| c == '0' || c == '.');
                    assert!(!negative_zero, "{} has a tick {t:?}", path.display());
                }
            }
        }
    }
    assert_eq!(svgs, 6);
    // The provenance of every study: the build and the tolerances.
    let commit = sweep["commit"].as_str().unwrap();
    assert!(md.contains(&format!("(commit `{commit}`)")), "{md}");
    assert!(md.contains("rtol 1e-10"), "{md}");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert_eq!(html.matches("<figure ").count(), 7);
    assert_eq!(html.matches("<figcaption>").count(), 7);
    assert!(!html.contains("rho tan(alpha) <= 1"), "caption not escaped");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn output_into_a_closed_pipe_ends_quietly_instead_of_panicking() {
    // The generated Rust is larger than a pipe's buffer, so the writer meets the closed pipe.
    let bin = assert_cmd::cargo::cargo_bin("peristome");
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("'{}' codegen | head -c 10", bin.display()))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.stdout.len(), 10);
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
}

#[test]
fn small_mistakes_get_plain_answers() {
    // A misspelled preset lists the presets.
    let out = peristome().args(["capture", "flaredd"]).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!out.status.success());
    assert!(
        err.contains("flaredd") && err.contains("flared, ribbed"),
        "{err}"
    );
    // A negative value reaches the range check instead of clap's tip about `--`.
    for args in [
        ["capture", "--delta", "-0.1"],
        ["prey", "--alpha", "-1"],
        ["surface", "--mu", "-1"],
    ] {
        let out = peristome().args(args).output().unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(!out.status.success(), "{args:?}");
        assert!(!err.contains("tip:"), "{args:?}: {err}");
        assert!(err.contains("must"), "{args:?}: {err}");
    }
    // One seed is one seed.
    let dir = scratch("one-seed");
    std::fs::create_dir_all(&dir).unwrap();
    let seeds = dir.join("one.csv");
    std::fs::write(&seeds, "1.0,0.2\n").unwrap();
    let out = peristome()
        .args(["capture", "--seeds"])
        .arg(&seeds)
        .output()
        .unwrap();
    assert_success(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("model peristome: 1 seed\n"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn codegen_counts_only_prints_the_counts_on_stdout() {
    let out = peristome()
        .args(["codegen", "--counts-only"])
        .output()
        .unwrap();
    assert_success(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("target") && text.contains("ops:"), "{text}");
    assert!(!text.contains("pub fn"), "no code with --counts-only");
}

/// Every file under `dir`, as the paths a command prints.
fn files_under(dir: &std::path::Path) -> Vec<String> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path.display().to_string());
        }
    }
    files.sort();
    files
}

#[test]
fn every_command_with_out_names_each_file_it_writes_and_no_other() {
    let dir = scratch("wrote");
    let d = |name: &str| dir.join(name).display().to_string();
    let small = ["--delta", "0.3"];
    let runs: Vec<(String, Vec<&str>)> = vec![
        (d("capture"), [&["capture"][..], &small].concat()),
        (
            d("stability"),
            vec!["stability", "--mu", "0.3", "--grid", "5", "3"],
        ),
        (
            d("trajectory"),
            vec!["trajectory", "--s", "0.4", "--theta", "1"],
        ),
        (d("surface"), vec!["surface", "--grid", "5", "3"]),
        (
            d("sweep"),
            [
                &["sweep", "--param", "flaring", "--from", "0", "--to", "1"][..],
                &["--steps", "2"],
                &small,
            ]
            .concat(),
        ),
        (d("energy"), vec!["energy", "--sweep"]),
        (
            d("ribs"),
            [&["ribs", "--to", "0.01", "--steps", "2"][..], &small].concat(),
        ),
        (d("prey"), vec!["prey"]),
        (d("verify"), vec!["verify", "--points", "3"]),
        (d("probe"), vec!["probe", "--s", "1.2", "--theta", "0.5"]),
        (
            d("shard1"),
            [&["capture", "--shard", "1/2"][..], &small].concat(),
        ),
        (
            d("shard2"),
            [&["capture", "--shard", "2/2"][..], &small].concat(),
        ),
        (d("merge"), vec!["merge"]),
        (
            d("reproduce"),
            [
                &["reproduce", "--flaring-steps", "2", "--ribs-steps", "2"][..],
                &small,
            ]
            .concat(),
        ),
    ];
    let (sweep, shards) = (d("sweep"), [d("shard1"), d("shard2")]);
    for (out_dir, args) in &runs {
        let mut command = peristome();
        command.args(args);
        // The commands that read the folders of the runs before them.
        match args[0] {
            "energy" => command.arg(&sweep),
            "merge" => command.args(&shards),
            _ => &mut command,
        };
        let out = command.arg("--out").arg(out_dir).output().unwrap();
        assert_success(&out);
        let stdout = String::from_utf8(out.stdout).unwrap();
        let mut named: Vec<String> = stdout
            .lines()
            .filter_map(|l| l.trim_start().strip_prefix("wrote "))
            .map(|path| path.trim().to_string())
            .collect();
        named.sort();
        let found = files_under(std::path::Path::new(out_dir));
        assert!(!found.is_empty(), "{args:?} wrote nothing");
        assert_eq!(
            named, found,
            "{args:?}: the wrote lines against the files\n{stdout}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
