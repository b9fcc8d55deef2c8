//! `peristome sweep`: the study loop behind the reference's figures. One parameter (the flaring
//! scale beta, the rib height eps, or the friction coefficient mu) steps from A to B; each step
//! gives the measures, A, A_in, the capture fractions and the stable fraction.

use std::fmt::Write as _;
use std::path::PathBuf;

use peristome::plot::{line_plot, Labels};
use peristome_runtime::{
    area, area_converged, measures, seed_surface, stable_area, summarise, Capture, Outcome, Ribs,
    AREA_MAX_PANELS, AREA_PANELS, DEFAULT_SEED_LIMIT,
};
use serde::{Deserialize, Serialize};

use super::input::{
    interrupted, load, out_dir, progress, run_trajectories_interruptibly, write_atomically, Loaded,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Param {
    /// The flaring scale beta (f -> beta f).
    Flaring,
    /// The rib height eps (seeds in the valleys).
    Ribs,
    /// The dry-friction coefficient mu (stability only; the dynamics are frictionless).
    Mu,
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model config (TOML) or a preset name (example, cylindrical, flared, ribbed, toothed,
    /// steep, raised); default: the embedded presets/example.toml.
    pub config: Option<PathBuf>,
    /// The parameter to step.
    #[arg(long, value_enum)]
    pub param: Param,
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// Number of values, both ends included.
    #[arg(long, default_value_t = 11)]
    pub steps: usize,
    /// Seed spacing.
    #[arg(long, default_value_t = 0.05)]
    pub delta: f64,
    /// Friction coefficient for the stable fraction; default: the config's `friction`.
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rib wavenumber when the config has no [ribs] (for --param ribs).
    #[arg(long, default_value_t = 40.0)]
    pub wavenumber: f64,
    /// Rib sharpness m when the config has no [ribs]: 1 sinusoidal, 4 ridges, 40 teeth.
    #[arg(long, default_value_t = 4)]
    pub sharpness: u32,
    /// Write sweep.csv, sweep.json and a plot into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Continue the run whose checkpoint is in --out (after a kill or Ctrl-C); the result is
    /// the same as an uninterrupted run.
    #[arg(long, requires = "out")]
    pub resume: bool,
}

/// What a sweep step needs besides the value.
pub struct Spec {
    pub param: Param,
    pub delta: f64,
    pub mu: Option<f64>,
    pub wavenumber: f64,
    pub sharpness: u32,
}

/// One step of a sweep: the config with `value` set, its measures, capture and stability. A mu
/// sweep reuses the capture in `cache` (friction does not enter the dynamics).
pub fn compute_step(
    loaded: &Loaded,
    spec: &Spec,
    value: f64,
    cache: &mut Option<Capture>,
) -> anyhow::Result<Row> {
    let kernels = loaded.kernels();
    let mut config = loaded.config.clone();
    let mut mu = spec.mu.unwrap_or(config.dynamics.friction);
    match spec.param {
        Param::Flaring => config.flaring.scale = value,
        Param::Ribs => {
            anyhow::ensure!(
                value >= 0.0,
                "rib heights must be non-negative, got {value}"
            );
            let (wavenumber, sharpness) = config
                .ribs
                .as_ref()
                .map_or((spec.wavenumber, spec.sharpness), |r| {
                    (r.wavenumber, r.sharpness)
                });
            config.ribs = Some(Ribs {
                height: value,
                wavenumber,
                sharpness,
            });
        }
        Param::Mu => {
            anyhow::ensure!(value >= 0.0, "mu must be non-negative, got {value}");
            mu = value;
        }
    }
    let (surface, settings) = loaded
        .surface_of(config)
        .map_err(|e| anyhow::anyhow!("{} at {value}: {e:#}", loaded.file))?;
    let m = measures(&surface, kernels, 129);
    let capture = match (cache.as_ref(), spec.param) {
        (Some(c), Param::Mu) => c.clone(),
        _ => {
            let seeds = seed_surface(&surface, kernels, spec.delta, DEFAULT_SEED_LIMIT)?;
            // Ctrl-C stops the step too, not only the loop between steps.
            let hidden = indicatif::ProgressBar::hidden();
            let runs =
                run_trajectories_interruptibly(&surface, kernels, &seeds, &settings, &hidden)?;
            summarise(&surface, kernels, runs)
        }
    };
    // The stable share of the surface itself (ribbed if it has ribs), at equal panels.
    let stable = stable_area(&surface, kernels, mu, AREA_PANELS);
    let whole = area(&surface, kernels, AREA_PANELS);
    let surface_area = area_converged(&surface, kernels, 1e-7, AREA_MAX_PANELS);
    let counts = capture.counts;
    let row = Row {
        value,
        flaring_w2_w1: m.flaring,
        relative_width_w2_l: m.relative_width,
        area: capture.area.value,
        area_in: capture.area_in.value,
        surface_area: surface_area.value,
        seeds: counts.total(),
        percent_in: counts.percent(Outcome::In),
        percent_out: counts.percent(Outcome::Out),
        percent_retained: counts.percent(Outcome::Retained),
        percent_failed: counts.percent(Outcome::Failed),
        mu,
        stable_fraction: stable.value / whole.value,
    };
    if spec.param == Param::Mu {
        *cache = Some(capture);
    }
    Ok(row)
}

/// The file in --out where finished steps are appended (and synced) as they finish.
pub const CHECKPOINT: &str = "sweep.checkpoint.jsonl";

/// What identifies a sweep: a checkpoint resumes only the run it came from.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Identity {
    model: String,
    model_hash: String,
    config_hash: String,
    version: String,
    param: String,
    values: Vec<f64>,
    delta: f64,
    mu: Option<f64>,
    wavenumber: f64,
    sharpness: u32,
}

/// One step of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub value: f64,
    pub flaring_w2_w1: f64,
    pub relative_width_w2_l: f64,
    /// A of the smooth surface (the area A_in is measured on), and A_in.
    pub area: f64,
    pub area_in: f64,
    /// The area of the surface itself, ribs included.
    pub surface_area: f64,
    pub seeds: usize,
    pub percent_in: f64,
    pub percent_out: f64,
    pub percent_retained: f64,
    pub percent_failed: f64,
    pub mu: f64,
    pub stable_fraction: f64,
}

/// Runs the sweep, writes the outputs and returns the rows.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Row>> {
    let loaded = load(args.config.as_deref())?;
    anyhow::ensure!(
        (1..=1000).contains(&args.steps),
        "--steps must be between 1 and 1000"
    );
    anyhow::ensure!(
        args.from.is_finite() && args.to.is_finite(),
        "--from and --to must be numbers"
    );
    let values: Vec<f64> = (0..args.steps)
        .map(|i| {
            if args.steps == 1 {
                args.from
            } else {
                args.from + (args.to - args.from) * i as f64 / (args.steps - 1) as f64
            }
        })
        .collect();
    let identity = Identity {
        model: loaded.model.name.to_string(),
        model_hash: loaded.model_hash(),
        config_hash: loaded.config_hash(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        param: format!("{:?}", args.param),
        values: values.clone(),
        delta: args.delta,
        mu: args.mu,
        wavenumber: args.wavenumber,
        sharpness: args.sharpness,
    };
    let mut checkpoint = match &args.out {
        Some(dir) => Some(Checkpoint::open(
            &out_dir(dir)?.join(CHECKPOINT),
            &identity,
            args.resume,
        )?),
        None => None,
    };
    let mut rows: Vec<Row> = checkpoint
        .as_ref()
        .map_or_else(Vec::new, |c| c.rows.clone());
    let bar = progress(values.len() as u64, "sweep", quiet);
    bar.inc(rows.len() as u64);
    let spec = Spec {
        param: args.param,
        delta: args.delta,
        mu: args.mu,
        wavenumber: args.wavenumber,
        sharpness: args.sharpness,
    };
    let mut capture_cache = None;
    for &value in &values[rows.len()..] {
        // A step cut short by Ctrl-C fails; the steps before it are kept.
        match compute_step(&loaded, &spec, value, &mut capture_cache) {
            Ok(row) => {
                if let Some(c) = checkpoint.as_mut() {
                    c.append(&row)?;
                }
                rows.push(row);
                bar.inc(1);
            }
            Err(e) if !interrupted() => return Err(e),
            Err(_) => {}
        }
        if interrupted() {
            bar.finish_and_clear();
            anyhow::bail!(
                "interrupted after {} of {} steps; the finished ones are kept: run again with \
                 --resume to continue",
                rows.len(),
                values.len()
            );
        }
    }
    bar.finish_and_clear();
    let name = match args.param {
        Param::Flaring => "flaring scale beta",
        Param::Ribs => "rib height eps",
        Param::Mu => "friction coefficient mu",
    };
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let mut csv = String::from("value,w2_w1,w2_l,area,area_in,surface_area,seeds,percent_in,percent_out,percent_retained,percent_failed,mu,stable_fraction\n");
        for r in &rows {
            writeln!(
                csv,
                "{:?},{:?},{:?},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?}",
                r.value,
                r.flaring_w2_w1,
                r.relative_width_w2_l,
                r.area,
                r.area_in,
                r.surface_area,
                r.seeds,
                r.percent_in,
                r.percent_out,
                r.percent_retained,
                r.percent_failed,
                r.mu,
                r.stable_fraction
            )?;
        }
        write_atomically(&dir.join("sweep.csv"), csv.as_bytes())?;
        write_atomically(
            &dir.join("sweep.json"),
            serde_json::to_string_pretty(&rows)?.as_bytes(),
        )?;
        let series = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.value, f(r))).collect::<Vec<_>>();
        let title = format!("capture and stability against the {name}");
        let labels = Labels {
            title: &title,
            x: name,
            y: "percent of seeds / of area",
        };
        line_plot(
            &dir.join("sweep"),
            &labels,
            &[
                ("fall in (% of seeds)", series(|r| r.percent_in)),
                ("fall out (% of seeds)", series(|r| r.percent_out)),
                (
                    "stable at rest (% of area)",
                    series(|r| 100.0 * r.stable_fraction),
                ),
            ],
        )?;
        // Everything is in sweep.csv and sweep.json now.
        let _ = std::fs::remove_file(dir.join(CHECKPOINT));
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        println!(
            "{}: {name} from {} to {} in {} steps",
            loaded.file, args.from, args.to, args.steps
        );
        println!(
            "  {:>10} {:>8} {:>10} {:>10} {:>7} {:>7} {:>7} {:>8}",
            "value", "W2/W1", "A", "A_in", "in %", "out %", "ret %", "stable %"
        );
        for r in &rows {
            println!(
                "  {:>10.4} {:>8.4} {:>10.6} {:>10.6} {:>7.2} {:>7.2} {:>7.2} {:>8.2}",
                r.value,
                r.flaring_w2_w1,
                r.area,
                r.area_in,
                r.percent_in,
                r.percent_out,
                r.percent_retained,
                100.0 * r.stable_fraction
            );
        }
    }
    Ok(rows)
}

/// Finished steps, appended one JSON line each and synced, after a first line that identifies
/// the run.
struct Checkpoint {
    file: std::fs::File,
    rows: Vec<Row>,
}

impl Checkpoint {
    fn open(
        path: &std::path::Path,
        identity: &Identity,
        resume: bool,
    ) -> anyhow::Result<Checkpoint> {
        use std::io::Write;
        let shown = path.display();
        if !resume {
            anyhow::ensure!(
                !path.exists(),
                "{shown} holds the finished steps of an earlier run: continue it with --resume, \
                 or remove the file to start again"
            );
            let mut file = std::fs::File::create(path)?;
            writeln!(file, "{}", serde_json::to_string(identity)?)?;
            file.sync_all()?;
            return Ok(Checkpoint {
                file,
                rows: Vec::new(),
            });
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("--resume: cannot read {shown}: {e}"))?;
        let mut lines = text.lines();
        let first: Identity = serde_json::from_str(lines.next().unwrap_or(""))
            .map_err(|e| anyhow::anyhow!("{shown}:1: not a sweep checkpoint: {e}"))?;
        anyhow::ensure!(
            first == *identity,
            "{shown} is the checkpoint of another sweep (model, parameter, values or settings \
             differ): it cannot be resumed with these arguments"
        );
        let mut rows = Vec::new();
        // A line cut short by a kill is the step that did not finish: dropped.
        let complete = text.ends_with('\n');
        let lines: Vec<&str> = lines.collect();
        for (i, line) in lines.iter().enumerate() {
            match serde_json::from_str::<Row>(line) {
                Ok(row) => rows.push(row),
                Err(_) if i + 1 == lines.len() && !complete => break,
                Err(e) => anyhow::bail!("{shown}:{}: not a sweep step: {e}", i + 2),
            }
        }
        for (row, value) in rows.iter().zip(&identity.values) {
            anyhow::ensure!(
                row.value.to_bits() == value.to_bits(),
                "{shown}: steps out of order"
            );
        }
        // Rewrite without a cut-off last line, then append from there.
        let mut kept = serde_json::to_string(identity)? + "\n";
        for row in &rows {
            kept.push_str(&(serde_json::to_string(row)? + "\n"));
        }
        std::fs::write(path, kept)?;
        let file = std::fs::OpenOptions::new().append(true).open(path)?;
        file.sync_all()?;
        Ok(Checkpoint { file, rows })
    }

    fn append(&mut self, row: &Row) -> anyhow::Result<()> {
        use std::io::Write;
        writeln!(self.file, "{}", serde_json::to_string(row)?)?;
        self.file.sync_all()?;
        Ok(())
    }
}
