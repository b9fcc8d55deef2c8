//! `peristome codegen`: the generated Rust of a model file and its op counts.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;

use peristome::models::default_model;
use peristome_codegen::GenerateError;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file in the model language (default: the embedded models/peristome.model).
    pub model: Option<PathBuf>,
    /// Emit every definition of the model instead of the surface kernels.
    #[arg(long)]
    pub bindings: bool,
    /// Print only the op counts, not the code.
    #[arg(long)]
    pub counts_only: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let (src, file) = match &args.model {
        Some(path) => (
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read model file {}", path.display()))?,
            path.display().to_string(),
        ),
        None => {
            let m = default_model();
            (m.source.to_string(), m.path.to_string())
        }
    };
    let start = Instant::now();
    let generated = if args.bindings {
        peristome_codegen::bindings_module(&src, &file)?
    } else {
        match peristome_codegen::surface_module(&src, &file) {
            // What is missing first; the way out for a model that is not meant to be a surface
            // after it.
            Err(e @ GenerateError::Surface { .. }) => {
                return Err(anyhow::anyhow!(
                    "{e} (a model that is not a surface: add --bindings to emit its definitions)"
                ))
            }
            other => other?,
        }
    };
    let elapsed = start.elapsed();
    if !args.counts_only {
        let mut out = std::io::stdout().lock();
        out.write_all(generated.emitted.code.as_bytes())?;
        out.flush()?;
    }
    // The counts are the output with --counts-only, and a note beside the code without it.
    let mut err: Box<dyn Write> = if args.counts_only {
        Box::new(std::io::stdout().lock())
    } else {
        Box::new(std::io::stderr().lock())
    };
    writeln!(
        err,
        "// {file}: generated in {:.1} ms, {} DAG nodes",
        elapsed.as_secs_f64() * 1e3,
        generated.nodes
    )?;
    writeln!(err, "// Op counts after CSE, counted as sympy.count_ops counts (each +, -, *, /, negation, power, call is one):")?;
    for (kernel, count) in &generated.emitted.reports {
        writeln!(err, "//   {kernel:<10} {count}")?;
    }
    if let Some(target) = &generated.target {
        writeln!(err, "//   {:<10} {target}", "target")?;
        writeln!(err, "//   (target = G11, G12, G22, P_s x P_theta and the two Euler-Lagrange right-hand sides)")?;
    }
    Ok(())
}
