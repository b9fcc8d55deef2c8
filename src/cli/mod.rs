//! Command-line definitions and dispatch.

use clap::{Parser, Subcommand};

mod capture;
mod codegen;
mod energy;
mod fit;
mod input;
mod merge;
mod models;
mod options;
mod prey;
mod probe;
mod reproduce;
mod ribs;
mod stability;
mod surface;
mod sweep;
mod trajectory;
mod tune;
mod verify;

pub use input::{interrupted, is_serving};

/// Mechanics of prey capture on the peristome of Nepenthes pitcher plants.
#[derive(Debug, Parser)]
#[command(name = "peristome", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// No progress bars (they are hidden anyway when stderr is not a terminal).
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Release a point mass at rest at every seed and report where it goes (in, out, retained,
    /// failed), with the surface area A and the capture area A_in.
    ///
    /// Fewer than 100 seeds warn that the percentages mean little (with their binomial standard
    /// error); with --seeds the percentages are of those seeds and A_in is not applicable.
    ///
    /// Examples:
    ///   peristome capture                              # the embedded example, delta = 0.05
    ///   peristome capture presets/example.toml --delta 0.02 --out results/
    ///   peristome capture my.toml --seeds seeds.csv --json
    #[command(verbatim_doc_comment)]
    Capture(capture::Args),
    /// Surface measures (L, W1, W2, phi, H and ratios), area and stable fraction, and meshes of
    /// both halves (OBJ, PLY, VTK) with per-vertex F/N, stability and capture outcome, and a
    /// shaded picture of them from four sides (surface.png).
    ///
    /// Examples:
    ///   peristome surface
    ///   peristome surface presets/example.toml --mu 0.3 --out mesh/
    ///   peristome surface --capture --grid 61 21 --out mesh/   # outcome of every vertex too
    ///   peristome surface flared --colour-by friction --out mesh/   # the picture by F/N
    #[command(verbatim_doc_comment)]
    Surface(surface::Args),
    /// Energetics of flaring: dE = c_g A_in^beta_g - A^beta_c against W2/W1 for the 3 x 3
    /// exponent grid of the reference's Fig. S5, from a flaring study.
    ///
    /// Examples:
    ///   peristome energy --to 2 --steps 11 --out energy/
    ///   peristome sweep --param flaring --from 0 --to 2 --steps 21 --out flaring/ \
    ///     && peristome energy --sweep flaring/ --out energy/
    #[command(verbatim_doc_comment)]
    Energy(energy::Args),
    /// The ribs and teeth study: fall-in fraction, A(eps) and dE against the rib height for
    /// sinusoidal ridges (m = 1), ridges (m = 4) and teeth (m = 40), seeding the valleys.
    ///
    /// Examples:
    ///   peristome ribs --to 0.02 --steps 6 --out ribs/
    ///   peristome ribs flared --wavenumber 60 --steps 3 --json
    #[command(verbatim_doc_comment)]
    Ribs(ribs::Args),
    /// Regenerate every figure of the studies (flaring, energetics, ribs and teeth, prey) into
    /// one folder with an index page (index.md and index.html) of figures and captions.
    ///
    /// Examples:
    ///   peristome reproduce                           # into figures/, 2 to 15 s
    ///   peristome reproduce flared --out flared-figures/ --delta 0.08
    #[command(verbatim_doc_comment)]
    Reproduce(reproduce::Args),
    /// Adjust free parameters (r0, f, tilt, ...) until the surface's measures reach targets,
    /// staying as close to the start as the targets allow; writes the fitted config with the
    /// original's comments. Exits with 1 if the targets are out of reach.
    ///
    /// Examples:
    ///   peristome fit example --target "W2/L=0.21,W2/W1=3.1,phi=0.6"
    ///   peristome fit flared --target "W2/W1=2.5,H/W1=0" --free r0,f:scale --out fitted.toml
    ///   peristome fit ribbed --target "H/W1=0.05,L=3.2" --json
    #[command(verbatim_doc_comment)]
    Fit(fit::Args),
    /// Join the folders of `capture --shard K/N` runs into the result of one whole run.
    ///
    /// Examples:
    ///   peristome capture --shard 1/3 --out s1 && peristome capture --shard 2/3 --out s2 \
    ///     && peristome capture --shard 3/3 --out s3 && peristome merge s1 s2 s3 --out all
    #[command(verbatim_doc_comment)]
    Merge(merge::Args),
    /// Dry-friction stability: F/N on (s, theta) and on the surface, and the stable fraction.
    ///
    /// Examples:
    ///   peristome stability --mu 0.5
    ///   peristome stability presets/example.toml --mu 0.3 --out maps/
    #[command(verbatim_doc_comment)]
    Stability(stability::Args),
    /// One trajectory as CSV and plots.
    ///
    /// Examples:
    ///   peristome trajectory --s 1.2 --theta 0.5
    ///   peristome trajectory --s 0.4 --theta 1.0 --sdot 0.3 --out traj/
    #[command(verbatim_doc_comment)]
    Trajectory(trajectory::Args),
    /// Step one parameter and rerun capture and stability at each value.
    ///
    /// Examples:
    ///   peristome sweep --param flaring --from 0 --to 2 --steps 11 --out flaring/
    ///   peristome sweep --param ribs --from 0 --to 0.02 --steps 5 --sharpness 40
    ///   peristome sweep --param mu --from 0.1 --to 1 --steps 10
    #[command(verbatim_doc_comment)]
    Sweep(sweep::Args),
    /// The finite-sized prey model: critical inclination, tumbling and wedging thresholds,
    /// optimal size and gain, with the direct equilibrium solve beside the closed forms.
    ///
    /// Examples:
    ///   peristome prey                                   # alpha = pi/4 at the optimal size
    ///   peristome prey --alpha 0.6 --rho 0.8 --mu 0.3 --json
    ///   peristome prey --out prey/                       # the Fig. S7 panels and their data
    #[command(verbatim_doc_comment)]
    Prey(prey::Args),
    /// Re-check the generated kernels against finite differences at random points.
    ///
    /// Examples:
    ///   peristome verify
    ///   peristome verify my.toml --points 1000
    #[command(verbatim_doc_comment)]
    Verify(verify::Args),
    /// Print the Rust that a model file turns into, with op counts (no build needed).
    ///
    /// Examples:
    ///   peristome codegen                        # the embedded peristome model
    ///   peristome codegen models/torus.model
    ///   peristome codegen my.model --bindings    # every definition, for models that are not surfaces
    #[command(verbatim_doc_comment)]
    Codegen(codegen::Args),
    /// List the surface models compiled into this build and what a config gives each: its
    /// [parameters] tables, [constants] and whether it has [ribs].
    ///
    /// Examples:
    ///   peristome models
    ///   peristome models --json
    #[command(verbatim_doc_comment)]
    Models(models::Args),
    /// Print P, G_ij, the normal, F/N, the accelerations and the energy at one point of the
    /// surface (between the edges theta1(s) and theta2(s); a point off them is refused).
    ///
    /// Examples:
    ///   peristome probe --s 1.2 --theta 0.5                    # the embedded example config
    ///   peristome probe presets/example.toml --s 1.2 --theta 0.5 --sdot 0.1 --thetadot -0.2
    ///   peristome probe --s 0.3 --theta -1.0 --json
    #[command(verbatim_doc_comment)]
    Probe(probe::Args),
    /// Shape a surface live in the browser: a local page (127.0.0.1 only) with a 3D view,
    /// a control for every value of the config, the measures and a live capture. The first
    /// line printed is the page's URL with its access token.
    ///
    /// Examples:
    ///   peristome tune my.toml                       # saves back to my.toml
    ///   peristome tune flared --save flared-mine.toml
    ///   peristome tune --no-browser --port 8080      # the embedded example; download only
    #[command(verbatim_doc_comment)]
    Tune(tune::Args),
}

/// Runs one command.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    input::catch_interrupts();
    match cli.command {
        Command::Capture(args) => capture::run(&args, cli.quiet),
        Command::Surface(args) => surface::run(&args, cli.quiet),
        Command::Reproduce(args) => reproduce::run(&args, cli.quiet),
        Command::Merge(args) => merge::run(&args),
        Command::Fit(args) => fit::run(&args),
        Command::Energy(args) => energy::run(&args, cli.quiet).map(drop),
        Command::Ribs(args) => ribs::run(&args, cli.quiet).map(drop),
        Command::Stability(args) => stability::run(&args),
        Command::Trajectory(args) => trajectory::run(&args),
        Command::Sweep(args) => sweep::run(&args, cli.quiet).map(drop),
        Command::Verify(args) => verify::run(&args),
        Command::Prey(args) => prey::run(&args),
        Command::Codegen(args) => codegen::run(&args),
        Command::Probe(args) => probe::run(&args),
        Command::Models(args) => models::run(&args),
        Command::Tune(args) => tune::run(&args),
    }
}
