//! A run's outputs are one set: concurrent runs into one folder leave one complete set or fail
//! at once naming the lock; a killed run's lock is taken over; an unwritable `--out` fails
//! before any computing; a full or read-only filesystem leaves the earlier set intact and no
//! temporary files.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support;

use support::cli::{assert_success, scratch};

const LOCK: &str = ".peristome.lock";

fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_peristome"))
}

fn capture(delta: &str, out: &Path) -> Command {
    let mut command = Command::new(binary());
    command
        .args(["--quiet", "capture", "--delta", delta, "--out"])
        .arg(out);
    command
}

/// Every file of a folder with its bytes (hidden ones too), sorted by name.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

fn names(dir: &Path) -> Vec<String> {
    contents(dir).into_iter().map(|(n, _)| n).collect()
}

#[test]
fn four_concurrent_runs_into_one_folder_leave_one_complete_set() {
    let dir = scratch("output-concurrent");
    // Four runs that differ (name and a hair of tilt: every file differs) but cost the same,
    // so that their writing overlaps and a mixed folder would show.
    std::fs::create_dir_all(&dir).unwrap();
    let example =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/example.toml"))
            .unwrap();
    let configs: Vec<PathBuf> = (0..4)
        .map(|k| {
            let text = example
                .replace("name = \"example\"", &format!("name = \"run-{k}\""))
                .replace("tilt = 0.5 ", &format!("tilt = 0.50000{k} "));
            assert_ne!(text, example);
            let path = dir.join(format!("run-{k}.toml"));
            std::fs::write(&path, text).unwrap();
            path
        })
        .collect();
    let run = |config: &Path, out: &Path| {
        let mut command = capture("0.07", out);
        command.arg(config);
        command
    };
    let references: Vec<Vec<(String, Vec<u8>)>> = configs
        .iter()
        .enumerate()
        .map(|(k, config)| {
            let reference = dir.join(format!("reference-{k}"));
            assert_success(&run(config, &reference).output().unwrap());
            let files = contents(&reference);
            assert_eq!(files.len(), 6, "{:?}", names(&reference));
            files
        })
        .collect();
    for (a, b) in references.iter().zip(&references[1..]) {
        for (file_a, file_b) in a.iter().zip(b) {
            assert!(
                file_a.1 != file_b.1 || file_a.0.ends_with(".png"),
                "{} is the same",
                file_a.0
            );
        }
    }

    let same = dir.join("same");
    let children: Vec<_> = configs
        .iter()
        .map(|config| {
            run(config, &same)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut succeeded = Vec::new();
    for (k, child) in children.into_iter().enumerate() {
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.success() {
            succeeded.push(k);
        } else {
            // Fails clearly: names the folder and its lock file.
            assert_eq!(out.status.code(), Some(2), "{err}");
            assert!(err.contains("another run"), "{err}");
            assert!(err.contains(&same.display().to_string()), "{err}");
            assert!(
                err.contains(&same.join(LOCK).display().to_string()),
                "{err}"
            );
        }
    }
    assert!(!succeeded.is_empty(), "no run succeeded");
    // One complete set, byte for byte one of the runs that succeeded, and no lock or temporary
    // file.
    let found = contents(&same);
    assert!(
        succeeded.iter().any(|&k| found == references[k]),
        "the folder is no successful run's set: {:?}",
        names(&same)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_live_lock_refuses_at_once_and_a_killed_runs_lock_is_taken_over() {
    let dir = scratch("output-lock");
    // A long run (about 160,000 seeds) that holds the folder.
    let mut long = capture("0.004", &dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let lock = dir.join(LOCK);
    let start = Instant::now();
    while !lock.exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "no lock file");
        assert!(long.try_wait().unwrap().is_none(), "the long run ended");
        std::thread::sleep(Duration::from_millis(5));
    }
    let held = std::fs::read_to_string(&lock).unwrap();
    assert!(
        held.starts_with(&format!("pid {} on ", long.id())),
        "{held}"
    );

    let start = Instant::now();
    let second = capture("0.1", &dir).output().unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success(), "{err}");
    assert!(err.contains(&format!("pid {}", long.id())), "{err}");
    assert!(err.contains(&lock.display().to_string()), "{err}");
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "refused only after {:?}",
        start.elapsed()
    );
    assert!(long.try_wait().unwrap().is_none(), "the long run ended");

    // Killed (as SIGKILL or a crashed node would): its lock file stays, and nobody holds it.
    long.kill().unwrap();
    long.wait().unwrap();
    assert!(lock.exists());
    let third = capture("0.1", &dir).output().unwrap();
    assert_success(&third);
    let err = String::from_utf8_lossy(&third.stderr);
    assert!(err.contains("took over the lock"), "{err}");
    assert!(!lock.exists(), "the lock goes when the run ends");
    assert_eq!(names(&dir).len(), 6, "{:?}", names(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_out_fails_before_computing() {
    let dir = scratch("output-unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("file"), "not a folder").unwrap();
    let out = dir.join("file").join("sub");
    for command in ["capture", "ribs"] {
        // Minutes of work in a debug build, if it were done first.
        let args: &[&str] = match command {
            "capture" => &["capture", "--delta", "0.004"],
            _ => &["ribs", "--delta", "0.01", "--steps", "20"],
        };
        let start = Instant::now();
        let run = Command::new(binary())
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{command}: {err}");
        assert!(err.contains(&out.display().to_string()), "{command}: {err}");
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "{command} failed only after {:?}",
            start.elapsed()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn check_and_a_refused_run_leave_no_folder_they_made_and_keep_those_that_were() {
    let dir = scratch("output-check");
    let made = dir.join("new").join("sub");
    let checked = Command::new(binary())
        .args(["capture", "--check", "--out"])
        .arg(&made)
        .output()
        .unwrap();
    assert_success(&checked);
    let stdout = String::from_utf8_lossy(&checked.stdout);
    assert!(
        stdout.contains(&format!("--out {} can be written", made.display())),
        "{stdout}"
    );
    assert!(!dir.exists(), "--check left {}", dir.display());
    // `..` in the path: the folders made on the way go too.
    let dots = dir.join("dots").join("sub").join("..");
    let checked = Command::new(binary())
        .args(["capture", "--check", "--out"])
        .arg(&dots)
        .output()
        .unwrap();
    assert_success(&checked);
    assert!(!dir.exists(), "--check left {}", dir.display());
    // A folder that was there stays, empty: the lock is gone too.
    let kept = dir.join("kept");
    std::fs::create_dir_all(&kept).unwrap();
    let checked = Command::new(binary())
        .args(["capture", "--check", "--out"])
        .arg(&kept)
        .output()
        .unwrap();
    assert_success(&checked);
    assert!(kept.is_dir());
    assert_eq!(std::fs::read_dir(&kept).unwrap().count(), 0, "{kept:?}");
    // A run refused before any work removes what it made, not what was there.
    let refused = Command::new(binary())
        .args(["capture", "--delta", "1e-5", "--out"])
        .arg(kept.join("a").join("b"))
        .output()
        .unwrap();
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(err.contains("delta = 0.0013 fits"), "{err}");
    assert!(
        !kept.join("a").exists(),
        "the refused run left {}",
        kept.display()
    );
    assert!(kept.is_dir());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Mounts a tmpfs at `dir` with `options`, or says loudly why not (not root, no mount).
fn mount_tmpfs(dir: &Path, options: &str) -> bool {
    std::fs::create_dir_all(dir).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", options, "tmpfs"])
        .arg(dir)
        .output();
    match mounted {
        Ok(out) if out.status.success() => true,
        other => {
            use std::io::Write;
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "cannot mount a tmpfs under CI=true (CI runs as root): {other:?}"
            );
            let _ = writeln!(
                std::io::stderr(),
                "\n*** SKIPPED a full and read-only filesystem test: cannot mount a tmpfs at {} \
                 ({other:?}); run the tests as root ***\n",
                dir.display()
            );
            false
        }
    }
}

fn unmount(dir: &Path) {
    let status = Command::new("umount").arg(dir).status().unwrap();
    assert!(status.success(), "umount {}", dir.display());
}

#[test]
fn a_full_or_read_only_filesystem_leaves_the_earlier_set_and_no_temporaries() {
    let dir = scratch("output-tmpfs");
    let mount = dir.join("mnt");
    // 1 MB: room for a set at delta 0.1 (about 410 kB), not beside one at delta 0.03 (1.7 MB).
    if !mount_tmpfs(&mount, "size=1m") {
        return;
    }
    let out = mount.join("out");
    let result = std::panic::catch_unwind(|| {
        assert_success(&capture("0.1", &out).output().unwrap());
        let earlier = contents(&out);
        assert_eq!(earlier.len(), 6);
        let full = capture("0.03", &out).output().unwrap();
        let err = String::from_utf8_lossy(&full.stderr);
        assert!(!full.status.success(), "{err}");
        assert!(err.contains("No space left"), "{err}");
        assert!(err.contains("earlier files are unchanged"), "{err}");
        assert!(contents(&out) == earlier, "{:?}", names(&out));

        // Read-only: refused before computing, the set as it was.
        let remount = Command::new("mount")
            .args(["-o", "remount,ro"])
            .arg(&mount)
            .status()
            .unwrap();
        assert!(remount.success());
        let start = Instant::now();
        let read_only = capture("0.004", &out).output().unwrap();
        let err = String::from_utf8_lossy(&read_only.stderr);
        assert!(!read_only.status.success(), "{err}");
        assert!(err.contains("Read-only file system"), "{err}");
        assert!(err.contains(&out.display().to_string()), "{err}");
        assert!(start.elapsed() < Duration::from_secs(10));
        assert!(contents(&out) == earlier, "{:?}", names(&out));
    });
    unmount(&mount);
    std::fs::remove_dir_all(&dir).unwrap();
    if let Err(panic) = result {
        std::panic::resume_unwind(panic);
    }
}
