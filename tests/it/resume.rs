//! A sweep killed mid-way keeps its finished steps, and `--resume` completes it with the same
//! result as an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_peristome"))
}

const SWEEP: [&str; 11] = [
    "sweep", "--param", "flaring", "--from", "0", "--to", "1.5", "--steps", "6", "--delta", "0.08",
];

fn sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(binary())
        .args(SWEEP)
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn a_killed_sweep_resumes_to_the_result_of_a_clean_run() {
    let dir = std::env::temp_dir().join(format!("peristome-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (clean, killed) = (dir.join("clean"), dir.join("killed"));
    let run = sweep(&clean, &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );

    // Kill the second run once two of its six steps are in the checkpoint.
    let mut child = Command::new(binary())
        .args(SWEEP)
        .arg("--out")
        .arg(&killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = killed.join("sweep.checkpoint.jsonl");
    let start = Instant::now();
    loop {
        let steps =
            std::fs::read_to_string(&checkpoint).map_or(0, |t| t.lines().count().saturating_sub(1));
        if steps >= 2 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be killed"
        );
        assert!(start.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the sweep ended before it could be killed"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !killed.join("sweep.csv").exists(),
        "no final output from a killed run"
    );
    let kept = std::fs::read_to_string(&checkpoint)
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!((2..6).contains(&kept), "{kept} steps kept");

    // Without --resume the checkpoint is not overwritten.
    let refused = sweep(&killed, &[]);
    assert!(!refused.status.success());
    assert!(String::from_utf8(refused.stderr)
        .unwrap()
        .contains("--resume"));
    // With other values it is not resumed.
    let other = Command::new(binary())
        .args([
            "sweep", "--param", "flaring", "--from", "0", "--to", "1.0", "--steps", "6", "--delta",
            "0.08", "--resume", "--out",
        ])
        .arg(&killed)
        .output()
        .unwrap();
    assert!(!other.status.success());
    assert!(String::from_utf8(other.stderr)
        .unwrap()
        .contains("another sweep"));

    let resumed = sweep(&killed, &["--resume"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    for file in ["sweep.csv", "sweep.json"] {
        assert!(
            std::fs::read(clean.join(file)).unwrap() == std::fs::read(killed.join(file)).unwrap(),
            "{file} differs after resuming: {}",
            dir.display()
        );
    }
    assert!(
        !checkpoint.exists(),
        "the checkpoint goes once the result is written"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sends `signal` to a capture at work and checks that it stops cleanly: exit status 130, no
/// output and no lock or temporary file left.
fn signal_stops_a_capture_cleanly(signal: &str) {
    let dir = std::env::temp_dir().join(format!(
        "peristome-interrupt-{signal}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    // About 160,000 seeds: about 6 s of trajectories in the test build (opt-level 1) on two
    // cores, so the signal lands while they run (a release build now finishes them in about
    // 1.4 s).
    let child = Command::new(binary())
        .args(["capture", "--delta", "0.004", "--out"])
        .arg(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let sent = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        !out.status.success(),
        "an interrupted run must not report success: {err}"
    );
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted (Ctrl-C or SIGTERM): nothing written"),
        "{err}"
    );
    // The folder was made (and locked) before the work; nothing is left in it.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_stops_a_capture_cleanly_and_writes_nothing() {
    signal_stops_a_capture_cleanly("INT");
}

/// What Slurm sends on `scancel` and at the time limit.
#[test]
fn sigterm_stops_a_capture_like_ctrl_c() {
    signal_stops_a_capture_cleanly("TERM");
}
