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
    #[arg(long, default_value_t = 0.05)]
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
    /// The runtime's rule.
    pub fn valleys(&self) -> Valleys {
        match self.valleys {
            ValleyRule::True => Valleys::True,
            ValleyRule::Reference => Valleys::Reference,
        }
    }
}
