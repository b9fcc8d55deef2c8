//! Model configs compiled into the binary, so that commands work without a config argument.

/// The default model config (`presets/example.toml`).
pub const DEFAULT: (&str, &str) = (
    "presets/example.toml",
    include_str!("../presets/example.toml"),
);
