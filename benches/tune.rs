//! `peristome tune` through its HTTP API, as the page uses it, on the example preset: a control
//! change (an edit of f at the middle knot) to the mesh and measures, then the capture at delta
//! 0.05 of the changed config; beside them, what the same numbers cost before the tuner: a run
//! of `peristome surface --json` and of `peristome capture --json` (a process each). Interleaved
//! rounds; minimum (the code's cost) and median (what a user sees on a shared machine).
//!
//!   cargo bench --bench tune            # 40 rounds
//!   cargo bench --bench tune -- 100     # 100 rounds

#[allow(dead_code)]
#[path = "../tests/it/support/tune.rs"]
mod tune_support;

use std::process::Command;
use std::time::Instant;

use serde_json::json;
use tune_support::Tuner;

const EXAMPLE: &str = include_str!("../presets/example.toml");

fn report(what: &str, times: &mut [f64]) {
    times.sort_by(f64::total_cmp);
    println!(
        "  {what:<44} min {:>8.1} ms  median {:>8.1} ms",
        times[0],
        times[times.len() / 2]
    );
}

fn main() {
    let bench = std::env::args().any(|a| a == "--bench");
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(if bench { 40 } else { 2 });
    let tuner = Tuner::start(&["example"]);
    let bin = env!("CARGO_BIN_EXE_peristome");
    let mut mesh = Vec::new();
    let mut capture = Vec::new();
    let mut both = Vec::new();
    let mut surface_cli = Vec::new();
    let mut capture_cli = Vec::new();
    let mut bytes = (0, 0);
    for round in 0..rounds {
        // Alternate the value so each request is a change.
        let f = if round % 2 == 0 { 0.32 } else { 0.28 };
        let start = Instant::now();
        let (status, answer) = tuner.post(
            "/api/evaluate",
            &json!({ "config": EXAMPLE, "mesh": true, "capture": false,
                     "edits": [{ "op": "set", "key": "parameters.f.2", "value": f }] }),
        );
        let t_mesh = start.elapsed().as_secs_f64() * 1e3;
        assert_eq!(status, 200, "{answer}");
        let edited = answer["config"].as_str().unwrap().to_string();
        let start = Instant::now();
        let (status, captured) = tuner.post(
            "/api/evaluate",
            &json!({ "config": edited, "mesh": true, "capture": true, "delta": 0.05 }),
        );
        let t_capture = start.elapsed().as_secs_f64() * 1e3;
        assert_eq!(status, 200, "{captured}");
        bytes = (answer.to_string().len(), captured.to_string().len());
        mesh.push(t_mesh);
        capture.push(t_capture);
        both.push(t_mesh + t_capture);
        for (args, times) in [
            (&["surface", "example", "--json"][..], &mut surface_cli),
            (
                &["capture", "example", "--json", "--delta", "0.05"][..],
                &mut capture_cli,
            ),
        ] {
            let start = Instant::now();
            let out = Command::new(bin).args(args).output().unwrap();
            times.push(start.elapsed().as_secs_f64() * 1e3);
            assert!(out.status.success());
        }
    }
    println!(
        "tune on the example preset, {rounds} interleaved rounds, {} threads (answers {} and {} \
         bytes of JSON)",
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        bytes.0,
        bytes.1
    );
    report("change -> mesh + measures (HTTP)", &mut mesh);
    report("then capture at delta 0.05 + mesh (HTTP)", &mut capture);
    report("change -> capture drawn (both requests)", &mut both);
    report(
        "before: `peristome surface --json` process",
        &mut surface_cli,
    );
    report(
        "before: `peristome capture --json` process",
        &mut capture_cli,
    );
}
