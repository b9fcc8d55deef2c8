//! The registry of surface models: every `models/<name>.model` is compiled by `build.rs` and
//! listed here by name, with its source, so that commands find a model by a config's `model`
//! key. The list is written by `build.rs`; [`ModelInfo`] says what a config gives each model.

use peristome_runtime::{constant_names, parameter_tables, Input, SurfaceKernels, BASE_CURVE};
use serde::Serialize;

/// A surface model compiled into the binary.
#[derive(Clone, Copy)]
pub struct Model {
    /// The stem of its file, which a config names with `model = "..."`.
    pub name: &'static str,
    /// The path the file was read from, relative to the repository root.
    pub path: &'static str,
    /// The model file as it was compiled (what `model_hash` hashes).
    pub source: &'static str,
    /// The generated kernels.
    pub kernels: &'static dyn SurfaceKernels,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.name)
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

include!(concat!(env!("OUT_DIR"), "/registry.rs"));

/// The model `name`, if this build has it.
pub fn by_name(name: &str) -> Option<&'static Model> {
    MODELS.iter().find(|m| m.name == name)
}

/// The model a config without a `model` key selects: the peristome surface.
pub fn default_model() -> &'static Model {
    by_name(peristome_runtime::DEFAULT_MODEL).expect("models/peristome.model is compiled")
}

/// The names of every model, for messages.
pub fn names() -> Vec<&'static str> {
    MODELS.iter().map(|m| m.name).collect()
}

/// What a config gives one model.
#[derive(Debug, Serialize)]
pub struct ModelInfo {
    pub name: &'static str,
    pub file: &'static str,
    /// `[parameters]` tables: the model's functions of s beside the base curve, and the edges.
    pub parameters: Vec<&'static str>,
    /// `[constants]` entries: the model's scalars without a fixed home.
    pub constants: Vec<&'static str>,
    /// Scalars declared whole numbers.
    pub integers: Vec<&'static str>,
    /// Whether the model reads `[ribs]` (it declares eps, omega and m).
    pub ribs: bool,
    /// Whether the kernels read the base curve (x, y) or its arc length.
    pub base_curve: bool,
    /// Number of inputs the kernels read at each point.
    pub inputs: usize,
}

impl ModelInfo {
    /// What a config gives `model` (`peristome models`).
    pub fn of(model: &Model) -> ModelInfo {
        let interface = model.kernels.interface();
        ModelInfo {
            name: model.name,
            file: model.path,
            parameters: parameter_tables(interface),
            constants: constant_names(interface),
            integers: interface
                .constants
                .iter()
                .filter(|c| c.integer)
                .map(|c| c.name)
                .collect(),
            ribs: interface.has_ribs(),
            base_curve: interface.inputs.iter().any(|i| match i {
                Input::Jet { function, .. } => BASE_CURVE.contains(function),
                Input::ArcLength => true,
                _ => false,
            }),
            inputs: interface.inputs.len(),
        }
    }
}
