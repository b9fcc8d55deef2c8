//! Provenance: every summary records the hashes, the build, delta and the tolerances; merge
//! refuses shards that differ in any of them, naming the field and both values; `energy
//! --sweep` refuses what is not a flaring sweep; `--resume` into a fresh or a finished folder
//! does the obvious thing.

use std::path::Path;

use crate::support;

use support::cli::{assert_success, peristome, scratch};

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// FNV-1a, 64 bits, written here again from its definition (the test's own route to the hash
/// the summaries record).
fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut hash: u64 = 14_695_981_039_346_656_037;
    for b in bytes {
        hash ^= u64::from(*b);
        hash = hash.wrapping_mul(1_099_511_628_211);
    }
    format!("{hash:016x}")
}

/// The commit git names for this checkout, or "unknown" where git or the checkout is missing.
fn git_head() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map_or("unknown".into(), |o| {
            String::from_utf8_lossy(&o.stdout).trim().to_string()
        })
}

/// The keys every summary carries, with what they must hold for a run of the example preset.
fn assert_provenance(summary: &serde_json::Value, delta: f64, what: &str) {
    let example = peristome::presets::by_name("example").unwrap().1;
    assert_eq!(
        summary["config_hash"],
        fnv1a_hex(example.as_bytes()),
        "{what}"
    );
    let model = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/peristome.model"))
        .unwrap();
    assert_eq!(summary["model_hash"], fnv1a_hex(&model), "{what}");
    assert_eq!(summary["version"], env!("CARGO_PKG_VERSION"), "{what}");
    // The build's commit; a test built from a commit that has since moved would differ, but
    // cargo rebuilds when HEAD moves.
    assert_eq!(summary["commit"], git_head(), "{what}");
    assert_eq!(summary["delta"].as_f64(), Some(delta), "{what}");
    // The defaults of [dynamics] (docs/configs.md), which the example keeps.
    assert_eq!(summary["rtol"].as_f64(), Some(1e-10), "{what}");
    assert_eq!(summary["t_max"].as_f64(), Some(200.0), "{what}");
    assert!(summary["atol"].as_f64().is_some(), "{what}");
    assert!(summary["max_steps"].as_u64().is_some(), "{what}");
    assert!(summary["max_reflections"].as_u64().is_some(), "{what}");
    assert!(summary.get("seeds_hash").is_some(), "{what}");
}

#[test]
fn every_summary_records_hashes_build_delta_and_tolerances() {
    let dir = scratch("provenance-all");
    let run = |args: &[&str], out: &Path| {
        let o = peristome()
            .args(args)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        assert_success(&o);
    };
    run(&["capture", "--delta", "0.2"], &dir.join("capture"));
    let capture = json(&dir.join("capture/capture.json"));
    assert_provenance(&capture, 0.2, "capture.json");
    assert!(capture["seeds_hash"].is_null());
    run(
        &[
            "sweep", "--param", "flaring", "--from", "0", "--to", "1", "--steps", "2", "--delta",
            "0.2",
        ],
        &dir.join("sweep"),
    );
    let sweep = json(&dir.join("sweep/sweep.json"));
    assert_provenance(&sweep, 0.2, "sweep.json");
    assert_eq!(sweep["param"], "flaring");
    assert_eq!(sweep["rows"].as_array().unwrap().len(), 2);
    // energy --sweep records the provenance of the sweep it read, and the folder.
    let o = peristome()
        .args(["energy", "--json", "--sweep"])
        .arg(dir.join("sweep"))
        .arg("--out")
        .arg(dir.join("energy"))
        .output()
        .unwrap();
    assert_success(&o);
    let energy = json(&dir.join("energy/energy.json"));
    assert_provenance(&energy, 0.2, "energy.json");
    assert_eq!(energy["sweep"], dir.join("sweep").display().to_string());
    assert_eq!(energy["curves"].as_array().unwrap().len(), 9 * 6);
    assert_eq!(energy["flaring_values"], serde_json::json!([0.0, 1.0]));
    run(
        &["ribs", "--to", "0.01", "--steps", "2", "--delta", "0.3"],
        &dir.join("ribs"),
    );
    let ribs = json(&dir.join("ribs/ribs.json"));
    assert_provenance(&ribs, 0.3, "ribs.json");
    assert_eq!(ribs["steps"].as_array().unwrap().len(), 3 * 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_seeds_file_is_hashed_into_the_summary() {
    let dir = scratch("provenance-seeds");
    std::fs::create_dir_all(&dir).unwrap();
    let seeds = dir.join("seeds.csv");
    let text = "s,theta\n0.4,1.0\n1.2,0.5\n";
    std::fs::write(&seeds, text).unwrap();
    let out = peristome()
        .args(["capture", "--json", "--seeds"])
        .arg(&seeds)
        .output()
        .unwrap();
    assert_success(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["seeds_hash"], fnv1a_hex(text.as_bytes()));
    assert!(summary["delta"].is_null());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Two shards of one run with one field of the second's summary changed: merge names the
/// field and both values.
#[test]
fn merge_refuses_shards_that_differ_in_any_provenance_field() {
    let dir = scratch("provenance-merge");
    let (s1, s2) = (dir.join("s1"), dir.join("s2"));
    for (k, out) in [(1, &s1), (2, &s2)] {
        let o = peristome()
            .args([
                "capture",
                "--delta",
                "0.2",
                "--shard",
                &format!("{k}/2"),
                "--out",
            ])
            .arg(out)
            .output()
            .unwrap();
        assert_success(&o);
    }
    let original = std::fs::read_to_string(s2.join("capture.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&original).unwrap();
    for (field, value) in [
        ("commit", serde_json::json!("0123abc")),
        ("config_hash", serde_json::json!("ffffffffffffffff")),
        ("model_hash", serde_json::json!("0000000000000000")),
        ("seeds_hash", serde_json::json!("1234567890abcdef")),
        ("version", serde_json::json!("0.0.1")),
        ("delta", serde_json::json!(0.25)),
        ("rtol", serde_json::json!(1e-9)),
        ("atol", serde_json::json!(1e-13)),
        ("t_max", serde_json::json!(100.0)),
        ("max_steps", serde_json::json!(7)),
        ("max_reflections", serde_json::json!(3)),
    ] {
        let mut changed = summary.clone();
        let was = changed[field].clone();
        changed[field] = value.clone();
        std::fs::write(
            s2.join("capture.json"),
            serde_json::to_string_pretty(&changed).unwrap(),
        )
        .unwrap();
        let out = peristome()
            .arg("merge")
            .args([&s1, &s2])
            .arg("--out")
            .arg(dir.join("merged"))
            .output()
            .unwrap();
        assert!(!out.status.success(), "{field}");
        let err = stderr_of(&out);
        let show = |v: &serde_json::Value| match v {
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        assert!(err.contains(&format!("`{field}` is ")), "{field}: {err}");
        for v in [&was, &value] {
            // JSON prints 1e-9 as 1e-9; the message shows floats in Rust's shortest form.
            let text = match v.as_f64() {
                Some(x) if v.is_f64() => format!("{x:?}"),
                _ => show(v),
            };
            assert!(err.contains(&text), "{field}: {text} not in {err}");
        }
        assert!(!dir.join("merged/capture.json").exists(), "{field}");
    }
    // Restored, the shards merge.
    std::fs::write(s2.join("capture.json"), original).unwrap();
    let out = peristome()
        .arg("merge")
        .args([&s1, &s2])
        .arg("--out")
        .arg(dir.join("merged"))
        .output()
        .unwrap();
    assert_success(&out);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn sweep(args: &[&str], out: &Path) -> std::process::Output {
    peristome()
        .args(["sweep", "--steps", "2", "--delta", "0.25", "--quiet"])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn energy_refuses_a_folder_that_is_not_a_flaring_sweep() {
    let dir = scratch("provenance-energy");
    let refused = |folder: &Path, expected: &[&str]| {
        let out = peristome()
            .args(["energy", "--sweep"])
            .arg(folder)
            .output()
            .unwrap();
        assert!(!out.status.success());
        let err = stderr_of(&out);
        assert!(err.contains(&folder.display().to_string()), "{err}");
        for e in expected {
            assert!(err.contains(e), "`{e}` not in {err}");
        }
    };
    let ribs = dir.join("ribs");
    assert_success(&sweep(
        &["--param", "ribs", "--from", "0", "--to", "0.01"],
        &ribs,
    ));
    refused(&ribs, &["is not a flaring sweep", "rib height eps"]);
    let capture = dir.join("capture");
    let o = peristome()
        .args(["capture", "--delta", "0.3", "--out"])
        .arg(&capture)
        .output()
        .unwrap();
    assert_success(&o);
    refused(&capture, &["is not a flaring sweep", "a capture run"]);
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    refused(&empty, &["is not a flaring sweep", "holds nothing"]);
    refused(&dir.join("absent"), &["is not a folder"]);
    // An unfinished sweep: its checkpoint alone.
    let unfinished = dir.join("unfinished");
    std::fs::create_dir_all(&unfinished).unwrap();
    std::fs::write(unfinished.join("sweep.checkpoint.jsonl"), "{}\n").unwrap();
    refused(&unfinished, &["an unfinished sweep", "--resume"]);
    // A sweep.json of the builds before provenance: a bare list of steps.
    let old = dir.join("old");
    std::fs::create_dir_all(&old).unwrap();
    std::fs::write(old.join("sweep.json"), "[]").unwrap();
    refused(&old, &["bare list of steps", "run the sweep again"]);
    std::fs::write(old.join("sweep.json"), "{\"rows\": 3}").unwrap();
    refused(&old, &["is not the output of a sweep"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_starts_a_fresh_folder_and_leaves_a_finished_one_alone() {
    let dir = scratch("provenance-resume");
    let flaring = ["--param", "flaring", "--from", "0", "--to", "1"];
    let fresh = dir.join("fresh");
    let mut args = flaring.to_vec();
    args.push("--resume");
    let out = sweep(&args, &fresh);
    assert_success(&out);
    assert!(stderr_of(&out).contains("starting it from the first step"));
    let clean = dir.join("clean");
    assert_success(&sweep(&flaring, &clean));
    for file in ["sweep.csv", "sweep.json"] {
        assert_eq!(
            std::fs::read(fresh.join(file)).unwrap(),
            std::fs::read(clean.join(file)).unwrap(),
            "{file}"
        );
    }
    // Finished: reported, nothing rewritten (not a byte, not a timestamp), the rows shown.
    let stamps = |d: &Path| -> Vec<(String, std::time::SystemTime)> {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.metadata().unwrap().modified().unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = stamps(&fresh);
    std::thread::sleep(std::time::Duration::from_millis(20));
    let again = sweep(&args, &fresh);
    assert_success(&again);
    assert!(
        stderr_of(&again)
            .contains("holds this sweep finished: nothing to resume, nothing rewritten"),
        "{}",
        stderr_of(&again)
    );
    assert!(String::from_utf8_lossy(&again.stdout).contains("1.0000"));
    assert_eq!(stamps(&fresh), before);
    // Finished with other arguments: refused, naming the field.
    let mut other = args.clone();
    other[5] = "1.5";
    let out = sweep(&other, &fresh);
    assert!(!out.status.success());
    let err = stderr_of(&out);
    assert!(
        err.contains("holds a finished sweep of other arguments") && err.contains("`values`"),
        "{err}"
    );
    assert_eq!(stamps(&fresh), before);
    std::fs::remove_dir_all(&dir).unwrap();
}
