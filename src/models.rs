//! The registry of surface models: every `models/<name>.model` is compiled by `build.rs` and
//! listed here by name, with its source, so that commands find a model by a config's `model`
//! key. Nothing here is written by hand.

use peristome_runtime::SurfaceKernels;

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
