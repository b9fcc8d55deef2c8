//! What the commands share: loading a model config (a file or the embedded default) with the
//! model it selects, progress bars, runs that stop at Ctrl-C, and writing an output whole or not
//! at all.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use peristome_runtime::{
    run_trajectories_with, Seed, Settings, Surface, SurfaceKernels, Trajectory,
};

pub use peristome::loaded::Loaded;

/// The config at `path` (a file or a preset name), or the embedded default, with its model;
/// its warnings are printed.
pub fn load(path: Option<&Path>) -> anyhow::Result<Loaded> {
    let loaded = Loaded::from_path(path)?;
    for warning in &loaded.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(loaded)
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Makes Ctrl-C set a flag that long runs poll (they stop launching work and write nothing
/// unfinished); a second Ctrl-C ends the process at once.
pub fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\ninterrupted: finishing the trajectories under way (Ctrl-C again to quit now)");
    });
}

/// True once Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Runs a trajectory from every seed in parallel, ticking `bar`. At Ctrl-C no further
/// trajectory starts, and the run fails once those under way have finished.
pub fn run_trajectories_interruptibly(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
    bar: &ProgressBar,
) -> anyhow::Result<Vec<Trajectory>> {
    let runs = run_trajectories_with(
        surface,
        kernels,
        seeds,
        settings,
        &|| bar.inc(1),
        &interrupted,
    )?;
    bar.finish_and_clear();
    anyhow::ensure!(!interrupted(), "interrupted by Ctrl-C: nothing written");
    Ok(runs)
}

/// A progress bar on stderr, hidden when stderr is not a terminal or `quiet` is set.
pub fn progress(len: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta} left)")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}

/// The output folder, created if needed.
pub fn out_dir(dir: &Path) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir.to_path_buf())
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`, so a
/// reader sees the old file or the whole new one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    let temporary = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    let mut file = std::fs::File::create(&temporary)
        .with_context(|| format!("cannot create {}", temporary.display()))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .with_context(|| format!("cannot write {}", temporary.display()))?;
    std::fs::rename(&temporary, path)
        .with_context(|| format!("cannot move {} to {}", temporary.display(), path.display()))
}
