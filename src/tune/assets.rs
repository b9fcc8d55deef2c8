//! The page and its scripts, built into the binary (no network at run time): `assets/tune/`,
//! with three.js (MIT, its LICENSE beside it) vendored from npm.

/// (path under /assets/, content type, bytes).
pub const ASSETS: &[(&str, &str, &[u8])] = &[
    (
        "tune.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../assets/tune/tune.js"),
    ),
    (
        "tune.css",
        "text/css; charset=utf-8",
        include_bytes!("../../assets/tune/tune.css"),
    ),
    (
        "vendor/three/three.module.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../assets/tune/vendor/three/three.module.js"),
    ),
    (
        "vendor/three/three.core.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../assets/tune/vendor/three/three.core.js"),
    ),
    (
        "vendor/three/OrbitControls.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../assets/tune/vendor/three/OrbitControls.js"),
    ),
    (
        "vendor/three/LICENSE",
        "text/plain; charset=utf-8",
        include_bytes!("../../assets/tune/vendor/three/LICENSE"),
    ),
];

/// The page itself, served at `/`.
pub const INDEX: &str = include_str!("../../assets/tune/index.html");

/// The asset at `path`, with its content type.
pub fn asset(path: &str) -> Option<(&'static str, &'static [u8])> {
    ASSETS
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|(_, kind, bytes)| (*kind, *bytes))
}
