//! Option groups that several commands share, flattened into their arguments.

use std::path::PathBuf;

use peristome::loaded::Loaded;
use peristome_runtime::Valleys;

/// The model config a command studies.
#[derive(Debug, clap::Args)]
pub struct ConfigArg {
    /// Model config (TOML) or the name of an embedded preset (example, cylindrical, flared,
    /// ribbed, toothed, steep, raised, elliptic, torus); default: the embedded
    /// presets/example.toml. Its `model` key selects the surface model (`peristome models`).
    pub config: Option<PathBuf>,
}

impl ConfigArg {
    /// The config, loaded with its model (warnings printed).
    pub fn load(&self) -> anyhow::Result<Loaded> {
        super::input::load(self.config.as_deref())
    }
}

/// How seeds are spread over the surface.
#[derive(Debug, clap::Args)]
pub struct SeedArgs {
    /// Seed spacing on the surface (SI 2A).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub delta: f64,
    /// Which cross-sections of a ribbed surface are seeded: `true`, the valleys of the rib
    /// profile cos^m (omega lambda = (2n + 1) pi / 2 for even m, (2n + 1) pi for odd m), or
    /// `reference`, (2n + 1) pi / 2 for every m as the reference prints it.
    #[arg(long, value_enum, default_value_t = ValleyRule::True)]
    pub valleys: ValleyRule,
}

/// The valley rules, as the command line names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ValleyRule {
    True,
    Reference,
}

impl SeedArgs {
    /// Refuses `--valleys reference` for a config without `[ribs]`, where no valley rule
    /// applies (it would be ignored without a word).
    pub fn check_applies(&self, loaded: &Loaded) -> anyhow::Result<()> {
        anyhow::ensure!(
            self.valleys == ValleyRule::True || loaded.config.ribs.is_some(),
            "--valleys chooses where a ribbed surface is seeded, but {} has no [ribs]",
            loaded.file
        );
        Ok(())
    }

    /// The runtime's rule.
    pub fn valleys(&self) -> Valleys {
        match self.valleys {
            ValleyRule::True => Valleys::True,
            ValleyRule::Reference => Valleys::Reference,
        }
    }
}

/// A point of the surface and a velocity there.
#[derive(Debug, clap::Args)]
pub struct PointArgs {
    /// Position along the rim, between the first and last knots.
    #[arg(long, allow_hyphen_values = true)]
    pub s: f64,
    /// Position around the cross-section, between the edges theta1(s) and theta2(s).
    #[arg(long, allow_hyphen_values = true)]
    pub theta: f64,
    /// Velocity ds/dt.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub sdot: f64,
    /// Velocity dtheta/dt.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub thetadot: f64,
}

/// A map of the surface: its grid and the friction coefficient of its stable set.
#[derive(Debug, clap::Args)]
pub struct MapArgs {
    /// Dry-friction coefficient of the stable set; default: the config's `friction`.
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<f64>,
    /// Points along s and around theta (per half, for meshes).
    #[arg(long, num_args = 2, value_names = ["N_S", "N_THETA"], default_values_t = [121, 41])]
    pub grid: Vec<usize>,
}

/// How a command prints its result.
#[derive(Debug, clap::Args)]
pub struct Format {
    /// Print the result as JSON on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}
