//! `peristome reproduce`: every figure of the studies (flaring, its energetics, ribs and teeth,
//! finite-sized prey) regenerated into one folder, with an index page (Markdown and HTML) that
//! shows each figure with a caption written from the numbers of this run.

use std::f64::consts::FRAC_PI_4;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use peristome::energy::{Shape, BETAS, GAINS};
use peristome::prey::{gain, rho_star, Prey};
use peristome::study::energy::{energetics, Verdict};
use peristome::study::prey::{prey_report, write_figures};
use peristome::study::provenance::Provenance;
use peristome::study::ribs::{RibsPlan, Step, FAMILIES};
use peristome::study::sweep::{
    sweep, values, Identity, Param, Row, Spec, StoppedAfter, SweepFile, CHECKPOINT,
};

use super::input::{out_dir, write_atomically, Bar};
use super::options::{ConfigArg, SeedArgs};
use super::{energy, prey, ribs};

mod index;
use index::{energy_figure, flaring_figure, html, markdown, prey_figures, ribs_figure, Header};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// The folder for the figures, their data and index.md / index.html.
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// Largest flaring scale beta.
    #[arg(long, default_value_t = 2.0)]
    pub flaring_to: f64,
    /// Number of flaring values, 0 included.
    #[arg(long, default_value_t = 21)]
    pub flaring_steps: usize,
    /// Largest rib height.
    #[arg(long, default_value_t = 0.02)]
    pub ribs_to: f64,
    /// Number of rib heights, 0 included.
    #[arg(long, default_value_t = 6)]
    pub ribs_steps: usize,
    /// Rib wavenumber (per unit arc length of the base curve).
    #[arg(long, default_value_t = 40.0)]
    pub wavenumber: f64,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Friction coefficient for the stable fraction; default: the config's `friction`.
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<f64>,
    /// Friction coefficient of the prey report printed with the figures.
    #[arg(long, default_value_t = 0.1)]
    pub prey_mu: f64,
    /// Start the flaring study afresh even if --out holds the finished steps of an interrupted
    /// run (by default they are continued).
    #[arg(long)]
    pub fresh: bool,
}

/// Checks every argument before any study starts, naming this command's flags.
fn check(args: &Args) -> anyhow::Result<()> {
    anyhow::ensure!(
        (2..=200).contains(&args.flaring_steps),
        "--flaring-steps must be between 2 and 200, got {}",
        args.flaring_steps
    );
    anyhow::ensure!(
        (2..=100).contains(&args.ribs_steps),
        "--ribs-steps must be between 2 and 100, got {}",
        args.ribs_steps
    );
    for (flag, value) in [
        ("--flaring-to", args.flaring_to),
        ("--ribs-to", args.ribs_to),
        ("--wavenumber", args.wavenumber),
        ("--delta", args.seeding.delta),
    ] {
        anyhow::ensure!(
            value > 0.0 && value.is_finite(),
            "{flag} must be a positive number, got {value}"
        );
    }
    anyhow::ensure!(
        args.prey_mu >= 0.0 && args.prey_mu.is_finite(),
        "--prey-mu must be a non-negative number, got {}",
        args.prey_mu
    );
    Ok(())
}

/// One figure of the index: its image (PNG, with an SVG beside it), caption and data files,
/// paths relative to the index.
struct Figure {
    title: String,
    image: String,
    caption: String,
    data: Vec<String>,
}

pub fn run(args: &Args, quiet: bool) -> anyhow::Result<()> {
    check(args)?;
    let loaded = args.config.load()?;
    let dir = out_dir(&args.out)?;
    // An index from an earlier run must not stand beside the data of this one if it fails.
    for page in ["index.md", "index.html"] {
        match std::fs::remove_file(dir.join(page)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                anyhow::bail!("cannot remove the old {}: {e}", dir.join(page).display())
            }
            _ => {}
        }
    }
    let command = std::iter::once("peristome".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let mut figures = Vec::new();
    let mut timings = Vec::new();

    let started = Instant::now();
    println!("== flaring study ==");
    let flaring_dir = out_dir(&dir.join("flaring"))?;
    let checkpoint = flaring_dir.join(CHECKPOINT);
    if args.fresh && checkpoint.exists() {
        std::fs::remove_file(&checkpoint)?;
    }
    let spec = Spec {
        param: Param::Flaring,
        delta: args.seeding.delta,
        valleys: args.seeding.valleys(),
        mu: args.mu,
        // Rib settings do not enter a flaring study (the energy command uses the same).
        wavenumber: 0.0,
        sharpness: 1,
    };
    let flaring_values = values(0.0, args.flaring_to, args.flaring_steps);
    let bar = Bar::new("flaring study", quiet);
    // A run cut short left its finished steps in the checkpoint: continue from them.
    let resume = checkpoint.exists();
    let rows = sweep(
        &loaded,
        &spec,
        &flaring_values,
        Some(&checkpoint),
        resume,
        &bar,
    )
    .map_err(|e| {
        if e.is::<StoppedAfter>() {
            anyhow::anyhow!(
                "interrupted; the finished flaring steps are kept in {}: run the same \
                     command again to continue from them",
                checkpoint.display()
            )
        } else if checkpoint.exists() {
            anyhow::anyhow!(
                "{e:#}\n(add --fresh to start the flaring study again from its first step)"
            )
        } else {
            e
        }
    })?;
    bar.finish();
    let file = SweepFile {
        config: loaded.file.clone(),
        identity: Identity::of(&loaded, &spec, &flaring_values),
        rows,
    };
    peristome::study::sweep::write_files(&flaring_dir, Param::Flaring, &file)?;
    let rows = file.rows;
    super::sweep::print_table(&loaded.label(), Param::Flaring, &flaring_values, &rows);
    figures.push(flaring_figure(&rows, args));
    timings.push(("flaring study", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    println!("\n== energetics of flaring ==");
    let curves = energetics(&rows)?;
    let provenance = Provenance::of(&loaded, Some(args.seeding.delta), None);
    let source = peristome::study::energy::Source {
        config: loaded.file.clone(),
        provenance: provenance.clone(),
        sweep: None,
    };
    peristome::study::energy::write_files(&out_dir(&dir.join("energy"))?, &source, &rows, &curves)?;
    let verdicts: Vec<Verdict> = curves.into_iter().map(|c| c.verdict).collect();
    energy::print_verdicts(&rows, &verdicts, started.elapsed().as_secs_f64());
    figures.push(energy_figure(&verdicts, &rows));
    timings.push(("energetics", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    println!("\n== ribs and teeth ==");
    let plan = RibsPlan {
        to: args.ribs_to,
        steps: args.ribs_steps,
        wavenumber: args.wavenumber,
        delta: args.seeding.delta,
        valleys: args.seeding.valleys(),
    };
    let steps = ribs::study(
        &loaded,
        &plan,
        peristome::study::ribs::DEFAULT_MAX_WORK,
        quiet,
    )?;
    peristome::study::ribs::write_files(&out_dir(&dir.join("ribs"))?, &loaded, &plan, &steps)?;
    ribs::print_steps(&loaded.label(), &plan, &steps);
    figures.push(ribs_figure(&steps, args));
    timings.push(("ribs and teeth", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    println!("\n== finite-sized prey ==");
    let mut report = prey_report(FRAC_PI_4, None, args.prey_mu)?;
    report.files = write_figures(&out_dir(&dir.join("prey"))?)?;
    prey::print_report(&report);
    figures.extend(prey_figures()?);
    timings.push(("finite-sized prey", started.elapsed().as_secs_f64()));

    let header = Header {
        config: loaded.file.clone(),
        provenance,
        command,
        timings,
    };
    write_atomically(
        &dir.join("index.md"),
        markdown(&header, &figures).as_bytes(),
    )?;
    write_atomically(&dir.join("index.html"), html(&header, &figures).as_bytes())?;
    println!(
        "\n{} figures with captions: {} and {}",
        figures.len(),
        dir.join("index.md").display(),
        dir.join("index.html").display()
    );
    Ok(())
}
