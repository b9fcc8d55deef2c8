//! `peristome sweep`: step one parameter and rerun capture and stability at each value (see
//! [`peristome::study::sweep`]).

use peristome::format::{fixed, shortest};
use std::path::PathBuf;

use peristome::study::sweep::{
    check_steps, resume_in, sweep, values, write_files, Identity, Param, Resume, Row, Spec,
    StoppedAfter, SweepFile, CHECKPOINT,
};

use super::input::{out_dir, print_written, stopped_by_user, Bar};
use super::options::{ConfigArg, Format, SeedArgs};

/// The parameters a sweep steps, as the command line names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ParamArg {
    /// The flaring scale beta (f -> beta f).
    Flaring,
    /// The rib height eps (seeds in the valleys).
    Ribs,
    /// The dry-friction coefficient mu (stability only; the dynamics are frictionless).
    Mu,
}

impl ParamArg {
    fn param(self) -> Param {
        match self {
            ParamArg::Flaring => Param::Flaring,
            ParamArg::Ribs => Param::Ribs,
            ParamArg::Mu => Param::Mu,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// The parameter to step.
    #[arg(long, value_enum)]
    pub param: ParamArg,
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// Number of values from --from to --to, both ends included: 2 to 1000 (the rule of every
    /// study's --steps).
    #[arg(long, allow_hyphen_values = true, default_value_t = 11)]
    pub steps: usize,
    #[command(flatten)]
    pub seeding: SeedArgs,
    /// Friction coefficient for the stable fraction; default: the config's `friction`.
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<f64>,
    /// Rib wavenumber when the config has no [ribs] (only with --param ribs); default 40.
    #[arg(long, allow_hyphen_values = true)]
    pub wavenumber: Option<f64>,
    /// Rib sharpness m when the config has no [ribs] (only with --param ribs): 1 sinusoidal,
    /// 4 ridges, 40 teeth; default 4.
    #[arg(long, allow_hyphen_values = true)]
    pub sharpness: Option<u32>,
    /// Write sweep.csv, sweep.json and a plot into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
    /// Continue the run whose checkpoint is in --out (after a kill or Ctrl-C); the result is
    /// the same as an uninterrupted run.
    #[arg(long, requires = "out")]
    pub resume: bool,
}

/// Runs the sweep, writes the outputs and returns the rows.
pub fn run(args: &Args, quiet: bool) -> anyhow::Result<Vec<Row>> {
    let loaded = args.config.load()?;
    check_steps("--steps", args.steps)?;
    anyhow::ensure!(
        args.from.is_finite() && args.to.is_finite(),
        "--from and --to must be numbers"
    );
    let param = args.param.param();
    if param != Param::Ribs {
        args.seeding.check_applies(&loaded)?;
    }
    anyhow::ensure!(
        args.from != args.to,
        "--from and --to are both {}: every step would repeat that one value",
        args.from
    );
    anyhow::ensure!(
        !(param == Param::Mu && args.mu.is_some()),
        "--mu sets the friction coefficient of the stable fraction, which --param mu steps: \
         give only --from and --to"
    );
    if let Some(w) = args.wavenumber {
        anyhow::ensure!(
            w > 0.0 && w.is_finite(),
            "--wavenumber must be a positive number (at 0 the ribs are a uniform thickening), \
             got {w}"
        );
    }
    // Rib settings that would be ignored are refused rather than silently dropped.
    if args.wavenumber.is_some() || args.sharpness.is_some() {
        anyhow::ensure!(
            param == Param::Ribs,
            "--wavenumber and --sharpness shape the ribs of --param ribs; a sweep of the {} \
             does not use them",
            param.describe()
        );
        anyhow::ensure!(
            loaded.config.ribs.is_none(),
            "{} has a [ribs] table, whose wavenumber and sharpness the sweep uses: change them \
             there instead of with --wavenumber or --sharpness",
            loaded.file
        );
    }
    let spec = Spec {
        param,
        delta: args.seeding.delta,
        valleys: args.seeding.valleys(),
        mu: args.mu,
        wavenumber: args.wavenumber.unwrap_or(40.0),
        sharpness: args.sharpness.unwrap_or(4),
    };
    let values = values(args.from, args.to, args.steps);
    let dir = args.out.as_deref().map(out_dir).transpose()?;
    let checkpoint = dir.as_ref().map(|d| d.join(CHECKPOINT));
    let identity = Identity::of(&loaded, &spec, &values);
    let mut resume = args.resume;
    if let (true, Some(dir)) = (args.resume, &dir) {
        match resume_in(dir, &identity)? {
            Resume::Checkpoint => {}
            Resume::Fresh => {
                eprintln!(
                    "note: {} holds no checkpoint of this sweep: starting it from the first step",
                    dir.display()
                );
                resume = false;
            }
            Resume::Finished(rows) => {
                eprintln!(
                    "{} holds this sweep finished: nothing to resume, nothing rewritten",
                    dir.display()
                );
                show(args, &loaded.label(), param, &values, &rows)?;
                return Ok(rows);
            }
        }
    }
    let bar = Bar::new("sweep", quiet);
    let rows =
        sweep(&loaded, &spec, &values, checkpoint.as_deref(), resume, &bar).map_err(|e| {
            match e.downcast_ref::<StoppedAfter>() {
                Some(s) => anyhow::anyhow!(
                    "interrupted after {} of {} steps; the finished ones are kept: run again with \
                 --resume to continue",
                    s.done,
                    s.total
                ),
                None => stopped_by_user(e),
            }
        })?;
    bar.finish();
    if let Some(dir) = &dir {
        let file = SweepFile {
            config: loaded.file.clone(),
            identity,
            rows,
        };
        let written = write_files(dir, param, &file)?;
        show(args, &loaded.label(), param, &values, &file.rows)?;
        if !args.format.json {
            print_written(&written, 5);
        }
        return Ok(file.rows);
    }
    show(args, &loaded.label(), param, &values, &rows)?;
    Ok(rows)
}

/// The rows as JSON or as a table.
fn show(
    args: &Args,
    label: &str,
    param: Param,
    values: &[f64],
    rows: &[Row],
) -> anyhow::Result<()> {
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(rows)?);
    } else {
        print_table(label, param, values, rows);
    }
    Ok(())
}

/// The table of a sweep over `values` of `param` on the config `file`.
pub fn print_table(file: &str, param: Param, values: &[f64], rows: &[Row]) {
    {
        let name = param.describe();
        println!(
            "{file}: {name} from {} to {} in {} steps",
            shortest(values[0]),
            shortest(values[values.len() - 1]),
            values.len()
        );
        println!(
            "  {:>10} {:>8} {:>10} {:>10} {:>7} {:>7} {:>5} {:>7} {:>7} {:>8}",
            "value", "W2/W1", "A", "A_in", "+-", "in %", "+-", "out %", "ret %", "stable %"
        );
        for r in rows {
            println!(
                "  {:>10} {:>8.4} {:>10.6} {:>10.6} {:>7.4} {:>7.2} {:>5.2} {:>7.2} {:>7.2} {:>8.2}",
                fixed(r.value, 4),
                r.flaring,
                r.area,
                r.area_in,
                r.area_in_error,
                r.percent_in,
                r.percent_in_error,
                r.percent_out,
                r.percent_retained,
                100.0 * r.stable_fraction
            );
        }
    }
}
