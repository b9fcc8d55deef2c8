//! `peristome fit`: adjusts free parameters of a config until the surface's measures reach
//! targets (see [`peristome::study::fit`]), prints the report and writes the fitted config.

use std::path::PathBuf;

use peristome::study::fit::{fit, parse_free, parse_targets, FitOptions, FitReport, NotMet};

use super::input::write_atomically;
use super::options::ConfigArg;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// The targets, NAME=VALUE separated by commas; names: W2/L (relative_width), W2/W1
    /// (flaring), H/W1 (rib_prominence), phi (tilt), L (length), W1 (min_width), W2
    /// (max_width).
    #[arg(long, allow_hyphen_values = true)]
    pub target: String,
    /// The free parameters, separated by commas: `tilt`, `flaring`, `ribs.height`,
    /// `ribs.wavenumber`, `base_curve.a`, `base_curve.b`, a [constants] name, a table (`r0`:
    /// every knot), `r0:scale` (one factor for the table), `r0[2]` (one knot). Default: r0 and
    /// f for width targets, tilt for phi, ribs.height for H/W1, base_curve.b for L.
    #[arg(long)]
    pub free: Option<String>,
    /// The largest relative residual that counts as met (absolute for targets below 1e-3).
    #[arg(long, allow_hyphen_values = true, default_value_t = peristome::study::fit::DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Surfaces the fit may build and measure.
    #[arg(long, allow_hyphen_values = true, default_value_t = 20_000)]
    pub max_evaluations: usize,
    /// Write the fitted config here: the original's text with the fitted values replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let mut options = FitOptions::new(parse_targets(&args.target)?);
    options.free = args
        .free
        .as_deref()
        .map(|spec| parse_free(spec, &loaded))
        .transpose()?;
    options.tolerance = args.tolerance;
    options.max_evaluations = args.max_evaluations;
    let report = fit(&loaded, &options)?;
    let written = match &args.out {
        Some(path) => {
            write_atomically(path, report.fitted_text(&loaded)?.as_bytes())?;
            Some(path.display().to_string())
        }
        None => None,
    };
    if args.json {
        let mut value = serde_json::to_value(&report)?;
        value["written"] = serde_json::json!(written);
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        print_table(&report, written.as_deref());
    }
    if report.met {
        Ok(())
    } else {
        Err(NotMet {
            worst: report.worst_residual,
            tolerance: report.tolerance,
        }
        .into())
    }
}

fn print_table(report: &FitReport, written: Option<&str>) {
    println!(
        "{} ({}): {} target(s), {} free parameter(s)",
        report.config,
        report.name,
        report.measures.len(),
        report.free.len()
    );
    println!(
        "  {:<8} {:>13} {:>13} {:>13} {:>12}",
        "measure", "start", "target", "reached", "rel. resid."
    );
    for m in &report.measures {
        println!(
            "  {:<8} {:>13.9} {:>13.9} {:>13.9} {:>12.1e}",
            m.name, m.start, m.target, m.reached, m.relative_residual
        );
    }
    println!("  {:<16} {:>13} {:>13}", "free", "start", "end");
    for f in &report.free {
        println!("  {:<16} {:>13.9} {:>13.9}", f.name, f.start, f.end);
    }
    if report.met {
        println!(
            "  met: every target within {:e} (relative to the target)",
            report.tolerance
        );
        if report.work.closest {
            println!(
                "  distance from the start {:.6} (scaled): the closest such point (locally)",
                report.distance
            );
        } else {
            println!(
                "  distance from the start {:.6} (scaled); the tie-break stopped {:.1e} short of\n    \
                 the closest point of the linearised targets (a fold or a kink of W1 or W2 in the way)",
                report.distance, report.work.gap
            );
        }
    } else {
        println!(
            "  NOT MET: worst relative residual {:.3e} > {:e}; shown is the nearest point found\n    \
             (least squares of the relative residuals; distance from the start {:.6}, scaled)",
            report.worst_residual, report.tolerance, report.distance
        );
    }
    let w = &report.work;
    println!(
        "  {} surfaces ({} candidates rejected as invalid); reach {} steps, Nelder-Mead {}\n    \
         iterations, tie-break {} steps; {:.3} s",
        w.evaluations,
        w.rejected,
        w.reach_steps,
        w.nelder_mead_iterations,
        w.tie_break_steps,
        report.seconds
    );
    if let Some(path) = written {
        if report.met {
            println!("  wrote {path}");
        } else {
            println!("  wrote {path} (the nearest point, NOT meeting the targets)");
        }
    }
}
