//! Where a summary's numbers come from: the hashes of the config, the model and the seeds
//! file, the build (crate version and git commit), the seed spacing and the integrator's
//! tolerances and limits. Every summary records them (capture.json, sweep.json and its
//! checkpoint, ribs.json, energy.json, reproduce's index), and whatever joins or continues
//! runs (`merge`, `--resume`, `energy --sweep`) compares them field by field.

use peristome_runtime::Settings;
use serde::{Deserialize, Serialize};

use crate::loaded::{hash_hex, Loaded};

/// The crate version of this build.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git commit this build was made from (`git rev-parse HEAD` at build time; uncommitted
/// changes are not detected), or "unknown" when it was built outside a git checkout.
pub const COMMIT: &str = env!("PERISTOME_GIT_COMMIT");

/// What a run's results depend on besides its own parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The surface model that ran, and its source hashed.
    pub model: String,
    pub model_hash: String,
    /// The config text, hashed.
    pub config_hash: String,
    /// The seeds file, hashed, when the seeds were read from one (`--seeds FILE`).
    pub seeds_hash: Option<String>,
    pub version: String,
    pub commit: String,
    /// The seed spacing (absent when the seeds come from a file).
    pub delta: Option<f64>,
    pub rtol: f64,
    pub atol: f64,
    pub t_max: f64,
    pub max_reflections: u32,
    pub max_steps: u32,
}

impl Provenance {
    /// The provenance of a run of `loaded` by this build, seeded with spacing `delta` or from
    /// a file whose text is `seeds`.
    pub fn of(loaded: &Loaded, delta: Option<f64>, seeds: Option<&str>) -> Provenance {
        let settings = Settings::from_dynamics(&loaded.config.dynamics);
        Provenance {
            model: loaded.model.name.to_string(),
            model_hash: loaded.model_hash(),
            config_hash: loaded.config_hash(),
            seeds_hash: seeds.map(|text| hash_hex(text.as_bytes())),
            version: VERSION.to_string(),
            commit: COMMIT.to_string(),
            delta,
            rtol: settings.rtol,
            atol: settings.atol,
            t_max: settings.t_max,
            max_reflections: settings.max_reflections,
            max_steps: settings.max_steps,
        }
    }

    /// Every field by its key, with its value as the files show it (floats in their shortest
    /// form that reads back to the same bits, so different bits never look alike).
    pub fn fields(&self) -> Vec<(&'static str, String)> {
        vec![
            ("model", self.model.clone()),
            ("model_hash", self.model_hash.clone()),
            ("config_hash", self.config_hash.clone()),
            ("seeds_hash", shown(&self.seeds_hash)),
            ("version", self.version.clone()),
            ("commit", self.commit.clone()),
            ("delta", shown(&self.delta)),
            ("rtol", format!("{:?}", self.rtol)),
            ("atol", format!("{:?}", self.atol)),
            ("t_max", format!("{:?}", self.t_max)),
            ("max_reflections", self.max_reflections.to_string()),
            ("max_steps", self.max_steps.to_string()),
        ]
    }
}

/// An optional value as JSON shows it (`null` when absent).
pub fn shown<T: std::fmt::Debug>(value: &Option<T>) -> String {
    match value {
        Some(v) => format!("{v:?}").trim_matches('"').to_string(),
        None => "null".to_string(),
    }
}

/// A field whose value differs between two runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    pub field: &'static str,
    pub this: String,
    pub other: String,
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` is {} in one and {} in the other",
            self.field, self.this, self.other
        )
    }
}

/// The first field (in order) whose values differ between `this` and `other`, lists of the
/// same keys.
pub fn first_difference(
    this: &[(&'static str, String)],
    other: &[(&'static str, String)],
) -> Option<Difference> {
    this.iter()
        .zip(other)
        .find(|(a, b)| a != b)
        .map(|((field, a), (_, b))| Difference {
            field,
            this: a.clone(),
            other: b.clone(),
        })
}
