//! Output folders: one run at a time writes into a folder, and each file lands whole or not at
//! all.
//!
//! - [`OutputDir::open`] creates the folder and takes its lock, the file [`LOCK_FILE`] in it,
//!   created exclusively (`O_EXCL`) and holding the pid and host of the run, and also locked
//!   with `flock` so that a run that died (killed, a crashed node) is told apart from one that
//!   is alive: the kernel drops the `flock` of a dead process, and the next run takes the lock
//!   over and says so. A second run into a locked folder fails at once, naming the folder and
//!   the lock file. Taking the lock is also the check that the folder is writable, so commands
//!   do it before computing anything. The lock file goes when the run ends.
//! - [`write_atomically`] and [`write_with`] write a file under a temporary name unique to the
//!   process and the call (`.partial-PID-N-NAME`, created exclusively), sync it and rename it
//!   over the file: a reader sees the earlier file or the whole new one. On any error the
//!   temporary file is removed and the earlier file stays as it was.
//! - [`OneSet`] (or [`one_set`]) makes the files written while it lasts one set: each is
//!   written to its temporary file, and only when all are complete (and the run was not
//!   interrupted) are they renamed into place, one after the other; on any failure every
//!   temporary file is removed and the earlier files stay as they were.
//! - The command line holds its folders for the whole run with [`hold`] and lets them go with
//!   [`release_all`]; [`abandon`] is for a forced exit (a second Ctrl-C): it removes the
//!   temporary files under way too.

use std::cell::RefCell;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use anyhow::{anyhow, bail, Context};

/// The name of the lock file in an output folder.
pub const LOCK_FILE: &str = ".peristome.lock";

/// The prefix of temporary files (`.partial-PID-N-NAME`).
pub const TEMPORARY_PREFIX: &str = ".partial-";

/// An output folder locked by this process until the value is dropped (or [`release`]d).
///
/// [`release`]: OutputDir::release
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    lock: PathBuf,
    /// The open lock file, `flock`ed while this process runs (None where the filesystem has
    /// no `flock`: then the file alone is the lock).
    file: Option<File>,
}

/// Who holds a lock, as its file says.
fn holder_of(text: &str) -> String {
    let text = text.trim();
    if text.is_empty() {
        "a run that had not yet written its pid".to_string()
    } else {
        text.to_string()
    }
}

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

/// What this process writes into a lock file.
fn identity() -> String {
    format!("pid {} on {}\n", std::process::id(), host())
}

/// True when `file` (open) is the file at `path`, not one removed or replaced since it was
/// opened.
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}

/// For a lock without `flock`: true when it names a pid on this host that is not running.
fn dead_here(text: &str) -> bool {
    let mut words = text.split_whitespace();
    let (Some("pid"), Some(pid), Some("on"), Some(on)) =
        (words.next(), words.next(), words.next(), words.next())
    else {
        return false;
    };
    on == host()
        && Path::new("/proc/self").exists()
        && pid.parse::<u32>().is_ok()
        && !Path::new("/proc").join(pid).exists()
}

impl OutputDir {
    /// Creates `dir` if needed and takes its lock; fails at once if another run holds it, or if
    /// the folder cannot be written.
    pub fn open(dir: &Path) -> anyhow::Result<OutputDir> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
        let lock = dir.join(LOCK_FILE);
        let busy = |holder: &str| {
            anyhow!(
                "another run ({}) is writing into {}: its lock file is {}. Wait for it to end or \
                 choose another folder (remove the lock file only if no run is writing there)",
                holder_of(holder),
                dir.display(),
                lock.display()
            )
        };
        for _ in 0..10 {
            match OpenOptions::new().write(true).create_new(true).open(&lock) {
                Ok(mut file) => {
                    let flocked = match file.try_lock() {
                        Ok(()) => true,
                        // Someone opened our new file and locked it first: it thinks it took
                        // over a stale lock. Let it have the folder.
                        Err(std::fs::TryLockError::WouldBlock) => {
                            return Err(busy("a run that took the lock at the same moment"))
                        }
                        Err(std::fs::TryLockError::Error(_)) => false,
                    };
                    if let Err(e) = file
                        .write_all(identity().as_bytes())
                        .and_then(|()| file.sync_all())
                    {
                        drop(file);
                        let _ = std::fs::remove_file(&lock);
                        bail!("cannot write the lock file {}: {e}", lock.display());
                    }
                    return Ok(OutputDir {
                        dir: dir.to_path_buf(),
                        lock,
                        file: flocked.then_some(file),
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => {
                    return Err(anyhow!(
                        "cannot write into the output folder {} (creating its lock file {}): {e}",
                        dir.display(),
                        lock.display()
                    ))
                }
            }
            // A lock file is there: alive, stale, or going away right now.
            let mut file = match OpenOptions::new().read(true).write(true).open(&lock) {
                Ok(file) => file,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                Err(e) => {
                    return Err(anyhow!(
                        "{} is locked by {} and cannot be opened: {e}",
                        dir.display(),
                        lock.display()
                    ))
                }
            };
            let mut text = String::new();
            let _ = file.read_to_string(&mut text);
            match file.try_lock() {
                Err(std::fs::TryLockError::WouldBlock) => return Err(busy(&text)),
                Err(std::fs::TryLockError::Error(_)) => {
                    // No flock here: the pid decides, on this host only.
                    if !dead_here(&text) {
                        return Err(busy(&text));
                    }
                    eprintln!(
                        "note: took over the lock {} of {}, which is no longer running",
                        lock.display(),
                        holder_of(&text)
                    );
                    std::fs::remove_file(&lock)
                        .with_context(|| format!("cannot remove {}", lock.display()))?;
                    continue;
                }
                Ok(()) => {}
            }
            // Nobody holds the file: its run ended without removing it (killed), or it is
            // being removed by a run that just ended.
            if !same_file(&file, &lock) {
                continue;
            }
            file.set_len(0)
                .and_then(|()| file.rewind())
                .and_then(|()| file.write_all(identity().as_bytes()))
                .and_then(|()| file.sync_all())
                .with_context(|| format!("cannot write the lock file {}", lock.display()))?;
            eprintln!(
                "note: took over the lock {} left by {}, which is no longer running",
                lock.display(),
                holder_of(&text)
            );
            return Ok(OutputDir {
                dir: dir.to_path_buf(),
                lock,
                file: Some(file),
            });
        }
        bail!(
            "cannot take the lock {} of {}: it keeps changing",
            lock.display(),
            dir.display()
        )
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The lock file.
    pub fn lock_path(&self) -> &Path {
        &self.lock
    }

    /// Writes `bytes` to the file `name` in the folder, whole or not at all; returns its path.
    pub fn write(&self, name: &str, bytes: &[u8]) -> anyhow::Result<PathBuf> {
        let path = self.dir.join(name);
        write_atomically(&path, bytes)?;
        Ok(path)
    }

    /// Removes the lock file and lets the lock go.
    pub fn release(mut self) -> anyhow::Result<()> {
        self.unlock()
    }

    fn unlock(&mut self) -> anyhow::Result<()> {
        // Removed while still flocked, so no other run takes over a file about to vanish
        // (one that opened it meanwhile sees it gone and starts again).
        let removed = match std::fs::remove_file(&self.lock) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(anyhow!(
                "cannot remove the lock file {}: {e}",
                self.lock.display()
            )),
            _ => Ok(()),
        };
        self.file = None;
        self.lock = PathBuf::new();
        removed
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.lock.as_os_str().is_empty() {
            if let Err(e) = self.unlock() {
                eprintln!("warning: {e:#}");
            }
        }
    }
}

fn locked<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The folders this process holds, for the command line, each with the folders its [`hold`]
/// created (deepest first).
static HELD: Mutex<Vec<(PathBuf, OutputDir, Vec<PathBuf>)>> = Mutex::new(Vec::new());

/// Creates `dir`, takes its lock and holds it until [`release_all`]; holding a folder twice is
/// holding it once. Returns `dir`.
pub fn hold(dir: &Path) -> anyhow::Result<PathBuf> {
    let made = create_folders(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let canonical = dir
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", dir.display()))?;
    let mut held = locked(&HELD);
    if !held.iter().any(|(path, ..)| *path == canonical) {
        let output = OutputDir::open(dir).inspect_err(|_| remove_empty(&made))?;
        held.push((canonical, output, made));
    }
    Ok(dir.to_path_buf())
}

/// Creates `dir` and its missing parents, and returns those this call created (deepest
/// first): one `create_dir` a folder, so that one another process made at the same time is
/// not counted.
fn create_folders(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let missing: Vec<&Path> = dir
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| !a.exists())
        .collect();
    let mut made = Vec::new();
    for folder in missing.into_iter().rev() {
        match std::fs::create_dir(folder) {
            Ok(()) => made.push(folder.to_path_buf()),
            // Made by someone else meanwhile, or `.` and `..` naming a folder made above.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && folder.is_dir() => {}
            Err(e) => return Err(e),
        }
    }
    std::fs::create_dir_all(dir)?;
    made.reverse();
    Ok(made)
}

/// Lets go of every folder [`hold`] took and removes the folders its calls created where they
/// are still empty: what a run that wrote nothing leaves as it found it.
pub fn release_and_remove_empty() {
    let held = std::mem::take(&mut *locked(&HELD));
    for (_, output, made) in held {
        // The lock file goes first.
        drop(output);
        remove_empty(&made);
    }
}

/// Removes the folders `made` (deepest first) up to the first that holds something.
fn remove_empty(made: &[PathBuf]) {
    for dir in made {
        if std::fs::remove_dir(dir).is_err() {
            break;
        }
    }
}

/// Lets go of every folder [`hold`] took (their lock files are removed).
pub fn release_all() {
    let held = std::mem::take(&mut *locked(&HELD));
    drop(held);
}

/// For a process about to exit at once: removes the temporary files being written and the
/// lock files, without waiting for a writer.
pub fn abandon() {
    for _ in 0..100 {
        if let Ok(mut temporaries) = TEMPORARIES.try_lock() {
            for path in temporaries.drain(..) {
                let _ = std::fs::remove_file(path);
            }
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    for _ in 0..100 {
        if let Ok(mut held) = HELD.try_lock() {
            drop(std::mem::take(&mut *held));
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Temporary files being written, removed by [`abandon`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A temporary file beside its destination, removed when dropped unless renamed into place.
struct Temporary {
    path: PathBuf,
}

impl Temporary {
    /// Creates (exclusively, empty) a temporary file for `path`: `.partial-PID-N-NAME` in the
    /// same folder, so the extension stays (the plotting backends pick the format from it).
    fn create(path: &Path) -> anyhow::Result<(Temporary, File)> {
        let name = path
            .file_name()
            .with_context(|| format!("{} is not a file path", path.display()))?;
        loop {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let temporary = path.with_file_name(format!(
                "{TEMPORARY_PREFIX}{}-{n}-{}",
                std::process::id(),
                name.to_string_lossy()
            ));
            let mut temporaries = locked(&TEMPORARIES);
            match OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&temporary)
            {
                Ok(file) => {
                    temporaries.push(temporary.clone());
                    return Ok((Temporary { path: temporary }, file));
                }
                // Left by an earlier process of the same pid: take the next number.
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(anyhow!(
                        "cannot write {}: cannot create {}: {e}",
                        path.display(),
                        temporary.display()
                    ))
                }
            }
        }
    }

    fn forget(&self) {
        locked(&TEMPORARIES).retain(|p| *p != self.path);
    }

    /// Renames the temporary file over `path`.
    fn commit(self, path: &Path) -> anyhow::Result<()> {
        std::fs::rename(&self.path, path).map_err(|e| {
            anyhow!(
                "cannot move {} to {}: {e}",
                self.path.display(),
                path.display()
            )
        })?;
        self.forget();
        std::mem::forget(self);
        // The rename itself on disk (best effort: not every platform opens folders).
        if let Some(Ok(dir)) = path.parent().map(|p| {
            File::open(if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            })
        }) {
            let _ = dir.sync_all();
        }
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        self.forget();
    }
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`, so a
/// reader sees the old file or the whole new one; on an error nothing is left but the old file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_with(path, |temporary| {
        let mut file = OpenOptions::new().write(true).open(temporary)?;
        file.write_all(bytes)?;
        Ok(())
    })
}

/// Like [`write_atomically`] for writers that open the file themselves: `fill` writes the
/// temporary path it is given (it exists, empty); the file is then synced and renamed over
/// `path`. If `fill` or anything after it fails, the temporary file is removed and `path` is as
/// it was.
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let unchanged = |e: anyhow::Error| {
        let kept = if STAGED.with_borrow(Option::is_some) {
            " (none of the run's files are put in place: the earlier files are unchanged, and no \
             temporary file is left)"
        } else if path.exists() {
            " (the earlier file is unchanged)"
        } else {
            ""
        };
        e.context(format!("cannot write {}{kept}", path.display()))
    };
    let (temporary, file) = Temporary::create(path)?;
    drop(file);
    fill(&temporary.path).map_err(unchanged)?;
    File::open(&temporary.path)
        .and_then(|f| f.sync_all())
        .map_err(|e| unchanged(e.into()))?;
    let temporary = STAGED.with_borrow_mut(|staged| match staged {
        Some(set) => {
            set.push((temporary, path.to_path_buf()));
            None
        }
        None => Some(temporary),
    });
    match temporary {
        Some(temporary) => temporary.commit(path).map_err(unchanged),
        None => Ok(()),
    }
}

thread_local! {
    /// The files written inside a [`OneSet`] on this thread, waiting to be renamed into place.
    static STAGED: RefCell<Option<Vec<(Temporary, PathBuf)>>> = const { RefCell::new(None) };
}

/// Makes the files written from now on, on this thread, one set: each [`write_atomically`] and
/// [`write_with`] (into any folder) only prepares its file, and [`OneSet::commit`] renames them
/// all into place, unless the run was interrupted meanwhile. Dropped without a commit (an
/// error returned with `?` in between), it removes every temporary file and the earlier files
/// stay as they were. A file written in a set cannot be read back before the commit. A set
/// begun inside another joins it (its commit does nothing; the outer one decides).
#[must_use = "the files are put in place only by `commit`"]
pub struct OneSet {
    outer: bool,
}

impl OneSet {
    pub fn begin() -> OneSet {
        let outer = STAGED.with_borrow_mut(|staged| {
            if staged.is_some() {
                false
            } else {
                *staged = Some(Vec::new());
                true
            }
        });
        OneSet { outer }
    }

    /// Renames the set's files into place, one after the other; if `interrupted()`, removes
    /// them instead and fails.
    pub fn commit(mut self, interrupted: impl Fn() -> bool) -> anyhow::Result<()> {
        if !std::mem::take(&mut self.outer) {
            return Ok(());
        }
        let set = STAGED.with_borrow_mut(Option::take).unwrap_or_default();
        if interrupted() {
            drop(set);
            bail!(
                "interrupted (Ctrl-C or SIGTERM) while writing: none of the run's files were put in \
                 place (the earlier files are unchanged)"
            );
        }
        let mut done: Vec<String> = Vec::new();
        let mut set = set.into_iter();
        for (temporary, path) in set.by_ref() {
            if let Err(e) = temporary.commit(&path) {
                // The rest are removed as `set` drops.
                let not: Vec<String> = set.map(|(_, p)| p.display().to_string()).collect();
                return Err(e.context(format!(
                    "only part of the new files were put in place, so the folder now mixes two \
                     runs: new {}; earlier {}",
                    if done.is_empty() {
                        "none".to_string()
                    } else {
                        done.join(", ")
                    },
                    std::iter::once(path.display().to_string())
                        .chain(not)
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            done.push(path.display().to_string());
        }
        Ok(())
    }
}

impl Drop for OneSet {
    fn drop(&mut self) {
        if self.outer {
            // Not committed: the temporary files go as they drop.
            drop(STAGED.with_borrow_mut(Option::take));
        }
    }
}

/// [`OneSet`] around `write`: its files are put in place together once it has succeeded (and
/// unless `interrupted()`), or none of them.
pub fn one_set<T>(
    interrupted: impl Fn() -> bool,
    write: impl FnOnce() -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let set = OneSet::begin();
    let value = write()?;
    set.commit(interrupted)?;
    Ok(value)
}

#[cfg(test)]
mod tests;
