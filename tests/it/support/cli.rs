//! Running the `peristome` binary as a user would: the command, a scratch folder per test, and
//! the checks every command test makes of what it printed and wrote.

use std::path::{Path, PathBuf};
use std::process::Output;

/// The built binary, ready for arguments.
pub fn peristome() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("peristome").expect("binary is built")
}

/// An empty folder path of this test process (removed if a previous run left it).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("peristome-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Fails the test with the command's stderr unless it succeeded.
pub fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON a successful command printed.
pub fn json_of(out: &Output) -> serde_json::Value {
    assert_success(out);
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Decodes a PNG and checks it is a picture with more than one colour.
pub fn check_png(path: &Path) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let rgb = image.to_rgb8();
    assert!(rgb.width() >= 400 && rgb.height() >= 300);
    let first = *rgb.get_pixel(0, 0);
    assert!(
        rgb.pixels().any(|p| *p != first),
        "{} is blank",
        path.display()
    );
}
