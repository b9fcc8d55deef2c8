//! Saving the page's config: only to the one file the session may write (the config file it
//! was started with, or `--save PATH`), only text that loads and validates as a config, written
//! whole (a temporary file, synced and renamed), and never over changes made to the file
//! outside the tuner since it was read.

use std::path::PathBuf;
use std::sync::Mutex;

use crate::loaded::Loaded;
use crate::output::write_atomically;

/// Where a session may save, and what it last read from or wrote there.
#[derive(Debug)]
pub struct SaveTarget {
    pub path: PathBuf,
    /// The file's text as the session last saw it (None: the file did not exist).
    seen: Mutex<Option<String>>,
}

/// Why a save was refused.
#[derive(Debug)]
pub enum SaveError {
    /// The text is not a valid config (the CLI's message).
    Invalid(String),
    /// The file changed on disk since the session read it.
    Changed(String),
    /// Writing failed.
    Io(String),
}

impl SaveTarget {
    /// A target at `path`, remembering its current text (if any).
    pub fn new(path: PathBuf) -> SaveTarget {
        let seen = std::fs::read_to_string(&path).ok();
        SaveTarget {
            path,
            seen: Mutex::new(seen),
        }
    }

    /// Writes `text` after checking that it is a valid config and that the file holds what
    /// the session last saw.
    pub fn save(&self, text: &str) -> Result<(), SaveError> {
        let shown = self.path.display().to_string();
        Loaded::from_text(text, &shown)
            .and_then(|loaded| loaded.surface().map(drop))
            .map_err(|e| SaveError::Invalid(format!("not saved: {e:#}")))?;
        let mut seen = self.seen.lock().unwrap_or_else(|e| e.into_inner());
        let now = std::fs::read_to_string(&self.path).ok();
        if now != *seen {
            return Err(SaveError::Changed(format!(
                "not saved: {shown} changed on disk since `peristome tune` read it; download \
                 the config instead, or restart the tuner on the new file"
            )));
        }
        write_atomically(&self.path, text.as_bytes())
            .map_err(|e| SaveError::Io(format!("not saved: {e:#}")))?;
        *seen = Some(text.to_string());
        Ok(())
    }
}
