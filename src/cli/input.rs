//! What the commands share: loading a model config (a file or the embedded default) and writing
//! an output whole or not at all.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use peristome_runtime::ModelConfig;

/// The config at `path`, or the embedded default preset; with the name to report it by.
pub fn load_config(path: Option<&Path>) -> anyhow::Result<(String, ModelConfig)> {
    Ok(match path {
        Some(path) => (path.display().to_string(), ModelConfig::load(path)?),
        None => {
            let (file, text) = peristome::presets::DEFAULT;
            (file.to_string(), ModelConfig::parse(text, file)?)
        }
    })
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`, so a
/// reader sees the old file or the whole new one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    let temporary = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    let mut file = std::fs::File::create(&temporary)
        .with_context(|| format!("cannot create {}", temporary.display()))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .with_context(|| format!("cannot write {}", temporary.display()))?;
    std::fs::rename(&temporary, path)
        .with_context(|| format!("cannot move {} to {}", temporary.display(), path.display()))
}
