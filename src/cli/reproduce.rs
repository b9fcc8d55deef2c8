//! `peristome reproduce`: every figure of the studies (flaring, its energetics, ribs and teeth,
//! finite-sized prey) regenerated into one folder, with an index page (Markdown and HTML) that
//! shows each figure with a caption written from the numbers of this run.

use std::f64::consts::FRAC_PI_4;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use peristome::energy::{Shape, BETAS, GAINS};
use peristome::mesh::Mesh;
use peristome::plot::render::{render_surface, Colouring};
use peristome::prey::{gain, rho_star, Prey};
use peristome::study::energy::{energetics, Verdict};
use peristome::study::prey::{prey_report, write_figures};
use peristome::study::provenance::Provenance;
use peristome::study::ribs::{RibsPlan, Step, FAMILIES};
use peristome::study::sweep::{
    check_steps, sweep, values, Identity, Param, Row, Spec, StoppedAfter, SweepFile, CHECKPOINT,
};

use super::input::{out_dir, print_written, write_atomically, Bar};
use super::options::{ConfigArg, SeedArgs};
use super::{energy, prey, ribs};

mod index;
use index::{
    energy_figure, flaring_figure, html, markdown, prey_figures, ribs_figure, surface_figure,
    Header,
};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// The folder for the figures, their data and index.md / index.html.
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// Largest flaring scale beta.
    #[arg(long, allow_hyphen_values = true, default_value_t = 2.0)]
    pub flaring_to: f64,
    /// Number of flaring values from 0 to --flaring-to, both included: 2 to 1000.
    #[arg(long, allow_hyphen_values = true, default_value_t = 21)]
    pub flaring_steps: usize,
    /// Largest rib height.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.02)]
    pub ribs_to: f64,
    /// Number of rib heights from 0 to --ribs-to, both included: 2 to 1000.
    #[arg(long, allow_hyphen_values = true, default_value_t = 6)]
    pub ribs_steps: usize,
    /// Rib wavenumber (per unit arc length of the base curve).
    #[arg(long, allow_hyphen_values = true, default_value_t = 40.0)]
    pub wavenumber: f64,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Friction coefficient for the stable fraction; default: the config's `friction`.
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<f64>,
    /// Friction coefficient of the prey report printed with the figures.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.1)]
    pub prey_mu: f64,
    /// Start the flaring study afresh even if --out holds the finished steps of an interrupted
    /// run (by default they are continued).
    #[arg(long)]
    pub fresh: bool,
    /// Print the index as JSON on stdout (config, model, hashes, the figures with their
    /// captions and data files) instead of the studies' tables.
    #[arg(long)]
    pub json: bool,
}

/// Checks every argument before any study starts, naming this command's flags.
fn check(args: &Args) -> anyhow::Result<()> {
    check_steps("--flaring-steps", args.flaring_steps)?;
    check_steps("--ribs-steps", args.ribs_steps)?;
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
#[derive(serde::Serialize)]
struct Figure {
    title: String,
    image: String,
    /// Whether an SVG stands beside the PNG (the shaded picture of the surface is PNG only).
    vector: bool,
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
    let show = !args.json;
    let say = |text: &str| {
        if show {
            println!("{text}");
        }
    };
    say("== flaring study ==");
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
    let written = peristome::study::sweep::write_files(&flaring_dir, Param::Flaring, &file)?;
    let rows = file.rows;
    if show {
        super::sweep::print_table(&loaded.label(), Param::Flaring, &flaring_values, &rows);
        print_written(&written, 5);
    }
    figures.push(flaring_figure(&rows, args));
    timings.push(("flaring study", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    say("\n== energetics of flaring ==");
    let curves = energetics(&rows)?;
    let provenance = Provenance::of(&loaded, Some(args.seeding.delta), None);
    let source = peristome::study::energy::Source {
        config: loaded.file.clone(),
        provenance: provenance.clone(),
        sweep: None,
    };
    let written = peristome::study::energy::write_files(
        &out_dir(&dir.join("energy"))?,
        &source,
        &rows,
        &curves,
    )?;
    let verdicts: Vec<Verdict> = curves.into_iter().map(|c| c.verdict).collect();
    if show {
        energy::print_verdicts(&rows, &verdicts, started.elapsed().as_secs_f64());
        print_written(&written, 5);
    }
    figures.push(energy_figure(&verdicts, &rows));
    timings.push(("energetics", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    say("\n== ribs and teeth ==");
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
    let written =
        peristome::study::ribs::write_files(&out_dir(&dir.join("ribs"))?, &loaded, &plan, &steps)?;
    if show {
        ribs::print_steps(&loaded.label(), &plan, &steps);
        print_written(&written, 5);
    }
    figures.push(ribs_figure(&steps, args));
    timings.push(("ribs and teeth", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    say("\n== finite-sized prey ==");
    let mut report = prey_report(FRAC_PI_4, None, args.prey_mu)?;
    report.files = write_figures(&out_dir(&dir.join("prey"))?, report.alpha, report.rho)?;
    if show {
        prey::print_report(&report);
    }
    figures.extend(prey_figures()?);
    timings.push(("finite-sized prey", started.elapsed().as_secs_f64()));

    let started = Instant::now();
    say("\n== the surface ==");
    let (surface, _) = loaded.surface()?;
    let mu = args.mu.unwrap_or(surface.config.dynamics.friction);
    anyhow::ensure!(
        mu >= 0.0 && mu.is_finite(),
        "--mu must be a non-negative number, got {mu}"
    );
    let mesh = Mesh::resolving_ribs(&surface, loaded.kernels(), 121, 41, mu)?;
    let picture = render_surface(
        &out_dir(&dir.join("surface"))?.join("surface"),
        &mesh,
        Colouring::FrictionRatio,
        mu,
        &format!(
            "{}: both halves, coloured by F/N (stable below mu = {mu})",
            surface.config.name
        ),
    )?;
    if show {
        print_written(&[picture], 5);
    }
    // First in the index: the reference's figures all start from the surface.
    figures.insert(0, surface_figure(&loaded.label(), mu));
    timings.push(("the surface", started.elapsed().as_secs_f64()));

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
    if args.json {
        // The config, then the provenance every study of the run shares, then the figures.
        let mut index = serde_json::json!({ "config": header.config });
        if let (Some(index), serde_json::Value::Object(provenance)) = (
            index.as_object_mut(),
            serde_json::to_value(&header.provenance)?,
        ) {
            index.extend(provenance);
        }
        let rest = serde_json::json!({
            "command": header.command,
            "index": [
                dir.join("index.md").display().to_string(),
                dir.join("index.html").display().to_string(),
            ],
            "figures": figures,
        });
        if let (Some(index), serde_json::Value::Object(rest)) = (index.as_object_mut(), rest) {
            index.extend(rest);
        }
        println!("{}", serde_json::to_string_pretty(&index)?);
        return Ok(());
    }
    let index = [dir.join("index.md"), dir.join("index.html")];
    println!("\n== the index ==");
    print_written(&index, 5);
    println!(
        "\n{} figures with captions: {} and {}",
        figures.len(),
        index[0].display(),
        index[1].display()
    );
    Ok(())
}
