//! Model configs compiled into the binary, so that commands work without a config file: the
//! default (`presets/example.toml`) and one per surface category.

/// The default model config (`presets/example.toml`).
pub const DEFAULT: (&str, &str) = (
    "presets/example.toml",
    include_str!("../presets/example.toml"),
);

/// Every preset: (name, path, text). A command given a name that is not a file uses these.
pub const ALL: &[(&str, &str, &str)] = &[
    ("example", DEFAULT.0, DEFAULT.1),
    (
        "cylindrical",
        "presets/cylindrical.toml",
        include_str!("../presets/cylindrical.toml"),
    ),
    (
        "flared",
        "presets/flared.toml",
        include_str!("../presets/flared.toml"),
    ),
    (
        "ribbed",
        "presets/ribbed.toml",
        include_str!("../presets/ribbed.toml"),
    ),
    (
        "toothed",
        "presets/toothed.toml",
        include_str!("../presets/toothed.toml"),
    ),
    (
        "steep",
        "presets/steep.toml",
        include_str!("../presets/steep.toml"),
    ),
    (
        "raised",
        "presets/raised.toml",
        include_str!("../presets/raised.toml"),
    ),
    (
        "elliptic",
        "presets/elliptic.toml",
        include_str!("../presets/elliptic.toml"),
    ),
    (
        "torus",
        "presets/torus.toml",
        include_str!("../presets/torus.toml"),
    ),
];

/// The embedded preset called `name` (or with that path, `presets/<name>.toml`), as (path,
/// text).
pub fn by_name(name: &str) -> Option<(&'static str, &'static str)> {
    ALL.iter()
        .find(|(n, path, _)| *n == name || *path == name)
        .map(|(_, path, text)| (*path, *text))
}
