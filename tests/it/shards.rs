//! A capture run split into shards and merged is byte for byte the unsharded run; merge refuses
//! shards that are missing, repeated or from another run.

use std::path::{Path, PathBuf};

use crate::support;

use support::cli::{assert_success, peristome};

fn scratch() -> PathBuf {
    support::cli::scratch("shards")
}

fn capture(args: &[&str], out: &Path) {
    let run = peristome()
        .arg("capture")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert_success(&run);
}

fn merge(shards: &[&Path], out: &Path) -> std::process::Output {
    peristome()
        .arg("merge")
        .args(shards)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn three_shards_merge_into_the_unsharded_run_byte_for_byte() {
    let dir = scratch();
    let (s1, s2, s3, whole, merged) = (
        dir.join("s1"),
        dir.join("s2"),
        dir.join("s3"),
        dir.join("whole"),
        dir.join("merged"),
    );
    for (k, out) in [(1, &s1), (2, &s2), (3, &s3)] {
        capture(&["--delta", "0.1", "--shard", &format!("{k}/3")], out);
    }
    capture(&["--delta", "0.1"], &whole);
    // Shards given in any order.
    let run = merge(&[&s3, &s1, &s2], &merged);
    assert_success(&run);
    for file in ["capture.csv", "capture.json"] {
        let (a, b) = (
            std::fs::read(whole.join(file)).unwrap(),
            std::fs::read(merged.join(file)).unwrap(),
        );
        assert!(
            a == b,
            "{file} differs between the merged and the unsharded run"
        );
    }
    // Each shard holds every third seed.
    let rows = |d: &Path| {
        std::fs::read_to_string(d.join("capture.csv"))
            .unwrap()
            .lines()
            .count()
            - 1
    };
    assert_eq!(rows(&s1) + rows(&s2) + rows(&s3), rows(&whole));
    assert!(rows(&s1).abs_diff(rows(&s3)) <= 1);

    let refused = |shards: &[&Path], message: &str| {
        let run = merge(shards, &dir.join("refused"));
        assert!(!run.status.success());
        let err = String::from_utf8(run.stderr).unwrap();
        assert!(err.contains(message), "{err}");
    };
    refused(&[&s1, &s2], "missing shards: 3/3");
    refused(&[&s1, &s1, &s3], "appears twice");
    refused(&[&s1, &s2, &s3, &whole], "holds a whole run");
    let other = dir.join("other");
    capture(&["--delta", "0.12", "--shard", "2/3"], &other);
    refused(&[&s1, &other, &s3], "from another run");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_shard_argument_is_an_error() {
    for bad in ["0/3", "4/3", "3", "a/b"] {
        let run = peristome()
            .args(["capture", "--shard", bad])
            .output()
            .unwrap();
        assert!(!run.status.success(), "{bad}");
        assert!(
            String::from_utf8(run.stderr).unwrap().contains("--shard"),
            "{bad}"
        );
    }
}
