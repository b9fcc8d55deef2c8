//! Unit tests of the output folders: locks, temporaries and one-set writes.
use super::*;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("peristome-output-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_second_lock_fails_at_once_and_the_first_goes_without_a_trace() {
    let dir = scratch("lock");
    let first = OutputDir::open(&dir).unwrap();
    let text = std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap();
    assert!(text.starts_with(&format!("pid {} on ", std::process::id())));
    let err = format!("{:#}", OutputDir::open(&dir).unwrap_err());
    assert!(err.contains("another run"), "{err}");
    assert!(err.contains(&dir.join(LOCK_FILE).display().to_string()));
    first.write("a.txt", b"one").unwrap();
    first.release().unwrap();
    assert_eq!(names(&dir), ["a.txt"]);
    // Now free.
    drop(OutputDir::open(&dir).unwrap());
    assert_eq!(names(&dir), ["a.txt"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_lock_nobody_holds_is_taken_over() {
    let dir = scratch("stale");
    std::fs::create_dir_all(&dir).unwrap();
    // A lock file as a killed run leaves it: no process holds its flock.
    std::fs::write(dir.join(LOCK_FILE), "pid 4000000 on elsewhere\n").unwrap();
    let output = OutputDir::open(&dir).unwrap();
    let text = std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap();
    assert_eq!(text, identity());
    drop(output);
    assert!(names(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_write_leaves_the_old_file_and_no_temporary() {
    let dir = scratch("write");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("data.csv");
    write_atomically(&path, b"old\n").unwrap();
    let err = write_with(&path, |temporary| {
        std::fs::write(temporary, b"half of the n")?;
        bail!("disk full")
    })
    .unwrap_err();
    let err = format!("{err:#}");
    assert!(
        err.contains("(the earlier file is unchanged)") && err.contains("disk full"),
        "{err}"
    );
    assert_eq!(std::fs::read(&path).unwrap(), b"old\n");
    assert_eq!(names(&dir), ["data.csv"]);
    // Only this test's folder: the other tests run at the same time and have their own.
    assert!(!locked(&TEMPORARIES).iter().any(|p| p.starts_with(&dir)));
    // Temporary names never repeat within a process.
    let (a, _) = Temporary::create(&path).unwrap();
    let (b, _) = Temporary::create(&path).unwrap();
    assert_ne!(a.path, b.path);
    drop((a, b));
    assert_eq!(names(&dir), ["data.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_set_lands_whole_or_not_at_all() {
    let dir = scratch("set");
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.json"));
    one_set(
        || false,
        || {
            write_atomically(&a, b"a1")?;
            // Not in place before the set is complete.
            assert!(!a.exists());
            write_atomically(&b, b"b1")
        },
    )
    .unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), b"a1");
    assert_eq!(names(&dir), ["a.csv", "b.json"]);
    // The second file fails: the first is not replaced either.
    let err = one_set(
        || false,
        || {
            write_atomically(&a, b"a2")?;
            write_with(&b, |_| bail!("no space left"))
        },
    )
    .unwrap_err();
    assert!(format!("{err:#}").contains("earlier files are unchanged"));
    // Interrupted after writing: nothing replaced.
    let err = one_set(
        || true,
        || {
            write_atomically(&a, b"a3")?;
            write_atomically(&b, b"b3")
        },
    )
    .unwrap_err();
    assert!(format!("{err:#}").contains("interrupted"));
    assert_eq!(std::fs::read(&a).unwrap(), b"a1");
    assert_eq!(std::fs::read(&b).unwrap(), b"b1");
    assert_eq!(names(&dir), ["a.csv", "b.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
