//! What the commands share: loading a model config (a file or the embedded default), the
//! surface it makes with the peristome kernels, progress bars, a hash that identifies the model
//! and config, and writing an output whole or not at all.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use peristome::kernels::Peristome;
use peristome_runtime::{
    check_metric, run_trajectories_with, ModelConfig, Seed, Settings, Surface, SurfaceKernels,
    Trajectory,
};

/// A model config as loaded: the name it goes by, its text and the parsed config.
pub struct Loaded {
    pub file: String,
    pub text: String,
    pub config: ModelConfig,
}

/// The config at `path`, or the embedded default preset.
pub fn load(path: Option<&Path>) -> anyhow::Result<Loaded> {
    let (file, text) = match path {
        // A bare preset name (`flared`) that is not a file picks the embedded preset.
        Some(name)
            if !name.exists() && peristome::presets::by_name(&name.to_string_lossy()).is_some() =>
        {
            let (file, text) =
                peristome::presets::by_name(&name.to_string_lossy()).expect("checked");
            (file.to_string(), text.to_string())
        }
        Some(path) => (
            path.display().to_string(),
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read the model config {}", path.display()))?,
        ),
        None => {
            let (file, text) = peristome::presets::DEFAULT;
            (file.to_string(), text.to_string())
        }
    };
    let (config, warnings) = ModelConfig::parse_with_warnings(&text, &file)?;
    for warning in warnings {
        eprintln!("warning: {warning}");
    }
    Ok(Loaded { file, text, config })
}

/// The config at `path` (or the default), with the name to report it by.
pub fn load_config(path: Option<&Path>) -> anyhow::Result<(String, ModelConfig)> {
    let loaded = load(path)?;
    Ok((loaded.file, loaded.config))
}

impl Loaded {
    /// The surface of this config for the peristome kernels, and its integration settings.
    pub fn surface(&self) -> anyhow::Result<(Surface, Settings)> {
        let settings = Settings::from_dynamics(&self.config.dynamics);
        let surface = Surface::new(self.config.clone(), &self.file, Peristome.inputs())
            .with_context(|| format!("cannot use {} with the peristome model", self.file))?;
        check_metric(&surface, &Peristome).with_context(|| self.file.clone())?;
        Ok((surface, settings))
    }

    /// A hash of the surface model file and the config text (FNV-1a, 64 bits), to tell which
    /// model produced an output.
    pub fn model_hash(&self) -> String {
        let model = peristome::models::EMBEDDED[0].source;
        format!(
            "{:016x}",
            fnv1a(&[model.as_bytes(), b"\0", self.text.as_bytes()])
        )
    }
}

// Hand-written: a stable, documented 64-bit hash in a few lines (std's hasher may change).
fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in parts.iter().flat_map(|p| p.iter()) {
        hash ^= u64::from(*byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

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
        eprintln!(
            "\ninterrupted (Ctrl-C or SIGTERM): finishing the trajectories under way (Ctrl-C \
             again to quit now)"
        );
    });
}

/// True once Ctrl-C was pressed (or SIGTERM came).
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
    anyhow::ensure!(
        !interrupted(),
        "interrupted (Ctrl-C or SIGTERM): nothing written"
    );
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

/// The output folder, created if needed and locked for the rest of the run (see
/// `peristome::output`): a second run into it fails at once, and an unwritable folder fails
/// before anything is computed.
pub fn out_dir(dir: &Path) -> anyhow::Result<PathBuf> {
    peristome::output::hold(dir)
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`, so a
/// reader sees the old file or the whole new one (`peristome::output::write_atomically`).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    peristome::output::write_atomically(path, bytes)
}
