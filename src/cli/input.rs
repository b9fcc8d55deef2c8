//! What the commands share: loading a model config (a file or the embedded default) with the
//! model it selects, progress bars, runs that stop at Ctrl-C, writing an output whole or not
//! at all, and saying what was written.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};
use peristome::study::control::{Stopped, Watch};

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

/// Set while a server runs (`tune`): Ctrl-C is then how it ends, not an interruption of work.
static SERVING: AtomicBool = AtomicBool::new(false);

/// Marks this process as a server that Ctrl-C (or SIGTERM) stops: the interrupt says so, and
/// the process ends with success.
pub fn serving() {
    SERVING.store(true, Ordering::SeqCst);
}

/// Whether [`serving`] was called.
pub fn is_serving() -> bool {
    SERVING.load(Ordering::SeqCst)
}

/// Makes Ctrl-C and SIGTERM (what Slurm sends on `scancel` and at the time limit; SIGHUP too)
/// set a flag that long runs poll (they stop launching work and write nothing unfinished); a
/// second one ends the process at once (exit status 130), removing the temporary files being
/// written and the output folders' locks.
pub fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            peristome::output::abandon();
            eprintln!("\ninterrupted again: quitting now");
            std::process::exit(130);
        }
        if is_serving() {
            eprintln!("\nstopping the server (Ctrl-C again to quit now)");
        } else {
            eprintln!(
                "\ninterrupted (Ctrl-C or SIGTERM): finishing the trajectories under way \
                 (Ctrl-C again to quit now)"
            );
        }
    });
}

/// True once Ctrl-C was pressed (or SIGTERM came).
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// A progress bar on stderr (hidden when stderr is not a terminal or `quiet` is set) that a
/// study ticks and that stops it at Ctrl-C.
pub struct Bar(ProgressBar);

impl Bar {
    pub fn new(what: &str, quiet: bool) -> Bar {
        Bar(progress(0, what, quiet))
    }

    /// Prints a line on stdout above the bar.
    pub fn print(&self, line: &str) {
        self.0.suspend(|| println!("{line}"));
    }

    /// Removes the bar from the terminal.
    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}

impl Watch for Bar {
    fn more(&self, n: u64) {
        self.0.inc_length(n);
    }
    fn tick(&self) {
        self.0.inc(1);
    }
    fn stop(&self) -> bool {
        interrupted()
    }
}

/// The error of a study, with a study stopped by Ctrl-C said as such.
pub fn stopped_by_user(e: anyhow::Error) -> anyhow::Error {
    if e.is::<Stopped>() {
        anyhow::anyhow!("interrupted (Ctrl-C or SIGTERM): nothing written")
    } else {
        e
    }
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

/// The output folder, created if needed and locked for the rest of the run (see
/// `peristome::output`): a second run into it fails at once, and an unwritable folder fails
/// before anything is computed.
pub fn out_dir(dir: &Path) -> anyhow::Result<PathBuf> {
    peristome::output::hold(dir)
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`, so a
/// reader sees the old file or the whole new one (`peristome::output::write_atomically`).
pub use peristome::output::write_atomically;

/// The lines after a command's table that name every file it wrote, one a line (not with
/// `--json`, whose stdout is the JSON alone): `wrote` in a label column `width` wide (so that
/// the paths line up with the table's values; 5 for none), then the path.
pub fn print_written<P: AsRef<Path>>(paths: &[P], width: usize) {
    for path in paths {
        println!("  {:<width$} {}", "wrote", path.as_ref().display());
    }
}
