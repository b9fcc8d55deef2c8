//! The model files compiled into the binary, so that commands work without a file argument.

/// A model file embedded at compile time.
#[derive(Clone, Copy, Debug)]
pub struct EmbeddedModel {
    /// The module name (the file stem).
    pub name: &'static str,
    /// The path the file was read from, relative to the repository root.
    pub path: &'static str,
    pub source: &'static str,
}

/// Every model file of the repository; the first is the default.
pub const EMBEDDED: &[EmbeddedModel] = &[
    EmbeddedModel {
        name: "peristome",
        path: "models/peristome.model",
        source: include_str!("../models/peristome.model"),
    },
    EmbeddedModel {
        name: "torus",
        path: "models/torus.model",
        source: include_str!("../models/torus.model"),
    },
];

/// The default model: the peristome surface.
pub fn default_model() -> EmbeddedModel {
    EMBEDDED[0]
}
