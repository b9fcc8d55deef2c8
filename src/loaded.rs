//! A model config as loaded, with the surface model it selects: the one way every front end
//! (the CLI, the tests, the library's users) turns config text into a surface.

use std::path::Path;

use anyhow::Context;
use peristome_runtime::{
    check_metric, ModelConfig, ParsedConfig, Settings, Surface, SurfaceKernels,
};

use crate::models::{self, Model};

/// A model config as loaded: the name it goes by, its text, the parsed and checked config, the
/// model it selects, and the warnings of a usable but doubtful config.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub file: String,
    pub text: String,
    pub config: ModelConfig,
    pub model: &'static Model,
    pub warnings: Vec<String>,
    /// The parse of `text`, whose positions locate the errors of changed configs.
    source: std::sync::Arc<ParsedConfig>,
}

impl Loaded {
    /// Parses `text` (named `file` in messages), selects its model and checks that the config
    /// supplies exactly what the model declares.
    pub fn from_text(text: &str, file: &str) -> anyhow::Result<Loaded> {
        let parsed = ParsedConfig::parse(text, file)?;
        let model = models::by_name(&parsed.config.model).ok_or_else(|| {
            let (line, column) = parsed.position("model", None);
            anyhow::anyhow!(
                "{file}:{line}:{column}: model: no surface model `{}` is compiled into this \
                 build; the models are {} (a new one is a file models/<name>.model and a \
                 rebuild)",
                parsed.config.model,
                models::names().join(", ")
            )
        })?;
        parsed.check_against_model(model.kernels.interface())?;
        Ok(Loaded {
            file: file.to_string(),
            text: text.to_string(),
            config: parsed.config.clone(),
            model,
            warnings: parsed.warnings.clone(),
            source: std::sync::Arc::new(parsed),
        })
    }

    /// The config at `path`: a file, or, when no such file exists, an embedded preset of that
    /// name; without a path, the embedded default.
    pub fn from_path(path: Option<&Path>) -> anyhow::Result<Loaded> {
        let (file, text) = match path {
            // A bare preset name (`flared`) that is not a file picks the embedded preset.
            Some(name)
                if !name.exists() && crate::presets::by_name(&name.to_string_lossy()).is_some() =>
            {
                let (file, text) =
                    crate::presets::by_name(&name.to_string_lossy()).expect("checked");
                (file.to_string(), text.to_string())
            }
            Some(path) => (
                path.display().to_string(),
                std::fs::read_to_string(path).with_context(|| {
                    let presets: Vec<&str> = crate::presets::ALL.iter().map(|p| p.0).collect();
                    format!(
                        "cannot read the model config {} (not a file, nor an embedded preset: \
                         {})",
                        path.display(),
                        presets.join(", ")
                    )
                })?,
            ),
            None => {
                let (file, text) = crate::presets::DEFAULT;
                (file.to_string(), text.to_string())
            }
        };
        Loaded::from_text(&text, &file)
    }

    /// The config, its name and its model, as printed tables name them:
    /// `presets/example.toml (example), model peristome`.
    pub fn label(&self) -> String {
        format!(
            "{} ({}), model {}",
            self.file, self.config.name, self.model.name
        )
    }

    /// The kernels of the selected model.
    pub fn kernels(&self) -> &'static dyn SurfaceKernels {
        self.model.kernels
    }

    /// The surface of this config, checked for folds, and its integration settings.
    pub fn surface(&self) -> anyhow::Result<(Surface, Settings)> {
        self.surface_of(self.config.clone())
    }

    /// The surface of `config` (this config changed, as by a sweep step) for this model.
    pub fn surface_of(&self, config: ModelConfig) -> anyhow::Result<(Surface, Settings)> {
        self.surface_like(config, None)
    }

    /// The surface of `config` (this config changed in memory) after every check its text
    /// would get: the validation of values and of the splines between the knots (r0 > 0,
    /// theta1 < theta2; errors located in this config's text), then the folds.
    pub fn checked_surface_of(&self, config: ModelConfig) -> anyhow::Result<(Surface, Settings)> {
        self.source.validate(&config)?;
        self.surface_of(config)
    }

    /// The surface of `config` for this model, reusing what `previous` (a surface of the
    /// same model) shares with it: see [`Surface::reusing`].
    pub fn surface_like(
        &self,
        config: ModelConfig,
        previous: Option<&Surface>,
    ) -> anyhow::Result<(Surface, Settings)> {
        let settings = Settings::from_dynamics(&config.dynamics);
        let surface = self.prepare(config, previous)?;
        check_metric(&surface, self.kernels()).with_context(|| self.file.clone())?;
        Ok((surface, settings))
    }

    /// The surface of this config without the check for folds (for looking at one point).
    pub fn surface_unchecked(&self) -> anyhow::Result<Surface> {
        self.prepare(self.config.clone(), None)
    }

    fn prepare(&self, config: ModelConfig, previous: Option<&Surface>) -> anyhow::Result<Surface> {
        Surface::reusing(config, &self.file, self.kernels(), previous).with_context(|| {
            format!(
                "cannot use {} with the model `{}`",
                self.file, self.model.name
            )
        })
    }

    /// A hash of the source of the model that runs (FNV-1a, 64 bits).
    pub fn model_hash(&self) -> String {
        hash_hex(self.model.source.as_bytes())
    }

    /// A hash of the config text (FNV-1a, 64 bits).
    pub fn config_hash(&self) -> String {
        hash_hex(self.text.as_bytes())
    }
}

/// The hash the summaries record of a text (FNV-1a, 64 bits, in hex).
pub fn hash_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a(bytes))
}

// Hand-written: a stable, documented 64-bit hash in a few lines (std's hasher may change).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in bytes {
        hash ^= u64::from(*byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}
