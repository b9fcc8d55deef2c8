//! `scripts/slurm-capture.sh` on a real Slurm cluster, run exactly as README.md documents it:
//! its merged result is byte for byte an unsharded run, and a failed shard cancels the merge
//! instead of leaving it pending. Needs `sbatch` on PATH and a controller that answers
//! (`bash scripts/slurm-up.sh` stands up a single-node cluster; `.ci/run` does); without them
//! these tests say loudly that they were skipped, and fail under `CI=true`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::support;

use support::cli::{assert_success, peristome};

/// The command README.md documents, run from the repository's root.
const DOCUMENTED: &str =
    r#"scripts/slurm-capture.sh presets/example.toml "target/slurm run's out" 3 --delta 0.1"#;
/// Its OUT_DIR, relative to the repository's root.
const DOCUMENTED_OUT: &str = "target/slurm run's out";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// True when Slurm's `sbatch` is here and a controller answers `sinfo`; otherwise says so (and
/// fails under CI=true).
fn have_slurm(test: &str) -> bool {
    let shell = |command: &str| {
        Command::new("sh")
            .args(["-c", command])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let missing = if !shell("command -v sbatch") {
        "sbatch is not on PATH"
    } else if !shell("timeout 20 sinfo -h >/dev/null 2>&1") {
        // Installed but not running (after a reboot, or `scripts/slurm-down.sh`): `sbatch`
        // would fail, and the tests with it.
        "sbatch is on PATH but no Slurm controller answers `sinfo`"
    } else {
        return true;
    };
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "{test}: {missing} under CI=true; .ci/run starts a cluster with \
         `bash scripts/slurm-up.sh`"
    );
    // Straight to stderr, past the test harness's capture, so it shows in a passing run.
    let _ = writeln!(
        std::io::stderr(),
        "\n*** SKIPPED {test}: {missing}, so scripts/slurm-capture.sh was not tested. A \
         single-node Slurm here: `bash scripts/slurm-up.sh` (as root; stop it with \
         `bash scripts/slurm-down.sh`). ***\n"
    );
    false
}

/// Runs a command line with bash in the repository's root, with PERISTOME_BIN set to the
/// binary cargo built for these tests.
fn submit(command: &str) -> Output {
    Command::new("bash")
        .args(["-c", command])
        .current_dir(root())
        .env("PERISTOME_BIN", env!("CARGO_BIN_EXE_peristome"))
        .output()
        .unwrap()
}

/// The merge job's id from the script's last line.
fn merge_job(out: &Output) -> String {
    job_after(out, "merge job ")
}

/// The id after `label` in the script's last line.
fn job_after(out: &Output, label: &str) -> String {
    let text = String::from_utf8_lossy(&out.stdout);
    text.split(label)
        .nth(1)
        .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
        .filter(|id| !id.is_empty())
        .unwrap_or_else(|| panic!("no `{label}` in the script's output: {text}"))
        .to_string()
}

/// The state of a job (COMPLETED, CANCELLED, ...) once it has ended, waiting at most `limit`.
fn wait_for(job: &str, limit: Duration) -> String {
    let start = Instant::now();
    loop {
        let show = Command::new("scontrol")
            .args(["show", "job", "-o", job])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&show.stdout);
        let state = text
            .split_whitespace()
            .find_map(|w| w.strip_prefix("JobState="))
            .unwrap_or("")
            .to_string();
        if !matches!(
            state.as_str(),
            "" | "PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING" | "SUSPENDED"
        ) {
            return state;
        }
        assert!(
            start.elapsed() < limit,
            "job {job} is still {state:?} after {limit:?}: {text}"
        );
        std::thread::sleep(Duration::from_millis(250));
    }
}

/// The files of a folder (hidden ones too), sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn logs(dir: &Path) -> String {
    let mut text = String::new();
    for name in names(dir).iter().filter(|n| n.ends_with(".log")) {
        let log = std::fs::read_to_string(dir.join(name)).unwrap_or_default();
        text += &format!("--- {name}\n{log}");
    }
    text
}

#[test]
fn the_documented_slurm_run_merges_into_the_unsharded_run_byte_for_byte() {
    if !have_slurm("the_documented_slurm_run_merges_into_the_unsharded_run_byte_for_byte") {
        return;
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        readme.contains(DOCUMENTED),
        "README.md no longer documents `{DOCUMENTED}`: keep the two the same"
    );
    let out = root().join(DOCUMENTED_OUT);
    let _ = std::fs::remove_dir_all(&out);

    let start = Instant::now();
    let submitted = submit(DOCUMENTED);
    assert_success(&submitted);
    let job = merge_job(&submitted);
    let state = wait_for(&job, Duration::from_secs(600));
    let seconds = start.elapsed().as_secs_f64();
    assert_eq!(state, "COMPLETED", "merge job {job}: {}", logs(&out));
    eprintln!("the Slurm run (3 shards and the merge) took {seconds:.1} s from submission");

    // The unsharded run, from the same folder with the same config argument.
    let whole = support::cli::scratch("slurm-whole");
    let run = peristome()
        .current_dir(root())
        .args(["capture", "presets/example.toml", "--delta", "0.1", "--out"])
        .arg(&whole)
        .output()
        .unwrap();
    assert_success(&run);
    let merged = out.join("merged");
    let files = names(&whole);
    assert_eq!(names(&merged), files, "the same files, and nothing else");
    for file in &files {
        assert!(
            std::fs::read(whole.join(file)).unwrap() == std::fs::read(merged.join(file)).unwrap(),
            "{file} differs between the merged and the unsharded run"
        );
    }
    assert!(files.contains(&"capture.csv".to_string()) && files.len() == 6);
    for k in 1..=3 {
        let shard = out.join(format!("shard-{k}"));
        assert!(
            shard.join("capture.json").exists(),
            "{} is missing",
            shard.display()
        );
    }
    std::fs::remove_dir_all(&whole).unwrap();
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_failed_shard_cancels_the_merge_instead_of_leaving_it_pending() {
    if !have_slurm("a_failed_shard_cancels_the_merge_instead_of_leaving_it_pending") {
        return;
    }
    let out = support::cli::scratch("slurm failed shard");
    std::fs::create_dir_all(&out).unwrap();
    // Shard 2 cannot write its folder: a file is in the way.
    std::fs::write(out.join("shard-2"), "in the way").unwrap();
    let submitted = submit(&format!(
        "scripts/slurm-capture.sh example '{}' 3 --delta 0.2",
        out.display()
    ));
    assert_success(&submitted);
    let job = merge_job(&submitted);
    let state = wait_for(&job, Duration::from_secs(600));
    assert_eq!(state, "CANCELLED", "merge job {job}: {}", logs(&out));
    assert!(!out.join("merged").exists());
    let log = std::fs::read_to_string(out.join("shard-2.log")).unwrap();
    assert!(log.contains("cannot create the output folder"), "{log}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn the_script_checks_the_run_before_submitting_anything() {
    // Runs without Slurm too: these fail before sbatch is needed.
    let out = support::cli::scratch("slurm refused");
    for (command, message) in [
        (
            "scripts/slurm-capture.sh no-such.toml OUT 3",
            "cannot read the model config",
        ),
        (
            "scripts/slurm-capture.sh example OUT 3 --delta nonsense",
            "invalid value 'nonsense'",
        ),
        ("scripts/slurm-capture.sh example OUT 0", "N_SHARDS must be"),
        (
            "scripts/slurm-capture.sh example OUT 3 --out elsewhere",
            "--out is set by this script",
        ),
    ] {
        let command = command.replace("OUT", &format!("'{}'", out.display()));
        let run = submit(&command);
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{command}: {err}");
        assert!(err.contains(message), "{command}: {err}");
        assert!(!out.exists(), "{command} created {}", out.display());
    }
    // A binary that is not there.
    let run = Command::new("bash")
        .args(["-c", "scripts/slurm-capture.sh example /tmp/never 3"])
        .current_dir(root())
        .env("PERISTOME_BIN", "/nonexistent/peristome")
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("PERISTOME_BIN"));
}

#[test]
fn scancel_stops_a_shard_cleanly_and_cancels_the_merge() {
    if !have_slurm("scancel_stops_a_shard_cleanly_and_cancels_the_merge") {
        return;
    }
    let out = support::cli::scratch("slurm cancelled");
    // One shard of about 160,000 seeds: minutes in a debug build.
    let submitted = submit(&format!(
        "scripts/slurm-capture.sh example '{}' 1 --delta 0.004",
        out.display()
    ));
    assert_success(&submitted);
    let (array, merge) = (job_after(&submitted, "array job "), merge_job(&submitted));
    let shard = out.join("shard-1");
    let start = Instant::now();
    while !shard.join(".peristome.lock").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "the shard did not start: {}",
            logs(&out)
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    // What Slurm does at the time limit too: SIGTERM, then SIGKILL after KillWait.
    let cancelled = Command::new("scancel").arg(&array).status().unwrap();
    assert!(cancelled.success());
    assert_eq!(wait_for(&array, Duration::from_secs(120)), "CANCELLED");
    assert_eq!(wait_for(&merge, Duration::from_secs(120)), "CANCELLED");
    let log = std::fs::read_to_string(out.join("shard-1.log")).unwrap();
    assert!(
        log.contains("interrupted (Ctrl-C or SIGTERM): nothing written"),
        "{log}"
    );
    // Stopped cleanly: no output, no lock, no temporary file.
    assert_eq!(names(&shard), Vec::<String>::new());
    std::fs::remove_dir_all(&out).unwrap();
}
