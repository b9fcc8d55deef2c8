//! Fuzz target: the readers of a shard's capture.json and capture.csv, and merge, never panic.
//! The input is the JSON, a NUL byte, then the CSV (corpus: `fuzz/corpus/merge`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use peristome::study::merge::{merge, read_shard};

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(2, |b| *b == 0);
    let (json, csv) = (parts.next().unwrap_or(&[]), parts.next().unwrap_or(&[]));
    let dir = std::env::temp_dir().join(format!("peristome-fuzz-merge-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_err()
        || std::fs::write(dir.join("capture.json"), json).is_err()
        || std::fs::write(dir.join("capture.csv"), csv).is_err()
    {
        return;
    }
    if let Ok(shard) = read_shard(&dir) {
        let _ = merge(&[shard.clone(), shard]);
    }
});
