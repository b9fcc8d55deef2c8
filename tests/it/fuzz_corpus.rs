//! The fuzz targets' inputs, bounded for every test run: each file of `fuzz/corpus` and
//! thousands of mutations of it (bytes flipped, cut, repeated, spliced) go through the
//! model-config parser (with validation) and the model-language generator, which must return
//! a result or an error for every one, never panic. (`cargo +nightly fuzz run config` and
//! `... model` run the same targets without bound.)

use std::path::Path;

use peristome_runtime::Lcg;

const TOKENS: &[&str] = &[
    "=",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\"",
    "nan",
    "inf",
    "-",
    "1e999",
    "0",
    "\n",
    "[[x]]",
    "#",
    "let",
    "(",
    ")",
    ";",
    "*",
    "/",
    "powi(",
    "diff(",
    "variable()",
    "frame(",
    ".",
    "'",
    "\\",
];

fn mutate(text: &str, rng: &mut Lcg) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(5) {
            0 if !bytes.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            1 => {
                let token = TOKENS[rng.below(TOKENS.len())];
                bytes.splice(at..at, token.bytes());
            }
            2 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] = (rng.next_u64() & 0x7f) as u8;
            }
            3 if !bytes.is_empty() => {
                let start = rng.below(bytes.len());
                let end = (start + rng.below(64)).min(bytes.len());
                let piece = bytes[start..end].to_vec();
                bytes.splice(at..at, piece);
            }
            _ => bytes.truncate(at),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn corpus(kind: &str) -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(kind);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect()
}

fn survive(
    inputs: &[(String, String)],
    mutations: usize,
    seed: u64,
    check: impl Fn(&str),
) -> usize {
    let mut rng = Lcg(seed);
    let mut tried = 0;
    for (name, text) in inputs {
        check(text);
        for _ in 0..mutations {
            let mutated = mutate(text, &mut rng);
            let outcome =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&mutated)));
            assert!(outcome.is_ok(), "{name}: a mutation panicked:\n{mutated}");
            tried += 1;
        }
    }
    tried
}

#[test]
fn mutated_configs_never_panic_the_parser() {
    let inputs = corpus("config");
    assert!(inputs.len() >= 7);
    let tried = survive(&inputs, 1500, 11, |text| {
        let _ = peristome_runtime::ModelConfig::parse_with_warnings(text, "fuzz.toml");
    });
    assert!(tried >= 10_000, "{tried}");
}

#[test]
fn mutated_models_never_panic_the_generator() {
    let inputs = corpus("model");
    assert!(inputs.len() >= 2);
    let tried = survive(&inputs, 150, 5, |text| {
        let _ = peristome_codegen::surface_module(text, "fuzz.model");
    });
    assert!(tried >= 300, "{tried}");
}

/// The number of mutations per input: `default` in the test suite, or the count in
/// `PERISTOME_FUZZ_CASES` for a longer run outside it (`PERISTOME_FUZZ_CASES=20000 cargo test
/// --release --test it fuzz -- --nocapture`).
fn cases(default: usize) -> usize {
    std::env::var("PERISTOME_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs `check` on every input and `mutations` mutations of each (by `mutator`), catching
/// panics; returns how many mutations ran and how many `check` accepted.
fn survive_with(
    inputs: &[(String, String)],
    mutations: usize,
    seed: u64,
    mutator: fn(&str, &mut Lcg) -> String,
    check: impl Fn(&str) -> bool,
) -> (usize, usize) {
    let mut rng = Lcg(seed);
    let (mut tried, mut accepted) = (0, 0);
    for (name, text) in inputs {
        assert!(check(text), "{name}: the unmutated input must be accepted");
        for _ in 0..mutations {
            let mutated = mutator(text, &mut rng);
            let outcome =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&mutated)));
            match outcome {
                Ok(ok) => accepted += usize::from(ok),
                Err(_) => panic!("{name}: a mutation panicked:\n{mutated}"),
            }
            tried += 1;
        }
    }
    (tried, accepted)
}

/// Replaces one to three numbers of `text` with hostile or plausible others (zero, negative,
/// huge, tiny, scaled, not a number), keeping the rest: most results still parse, so they
/// reach validation, preparation and integration.
fn mutate_numbers(text: &str, rng: &mut Lcg) -> String {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        let inside_word = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if starts && !inside_word {
            let start = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b".eE+-_".contains(&bytes[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return mutate(text, rng);
    }
    let mut out = text.to_string();
    let mut chosen: Vec<(usize, usize)> = (0..1 + rng.below(3))
        .map(|_| spans[rng.below(spans.len())])
        .collect();
    chosen.sort();
    chosen.dedup();
    for &(start, end) in chosen.iter().rev() {
        let old: f64 = text[start..end].parse().unwrap_or(1.0);
        let new = match rng.below(9) {
            0 => "0.0".to_string(),
            1 => format!("{:?}", -old),
            2 => "1e6".to_string(),
            3 => "1e-9".to_string(),
            4 => "nan".to_string(),
            5 => format!("{:?}", old * 10.0),
            6 => format!("{:?}", -6.0),
            7 => format!("{:?}", 6.0),
            _ => format!("{:?}", old * (0.5 + rng.below(1000) as f64 / 1000.0)),
        };
        out.replace_range(start..end, &new);
    }
    out
}

/// Mutated presets through everything a config goes through before and during a run: the
/// parse and validation, the model's interface, surface preparation with the fold and
/// overlap checks, seeding and a short integration of a few trajectories. Each must give a
/// result or an error, never a panic or a hang (the work per case is bounded).
#[test]
fn mutated_presets_validate_prepare_and_integrate_or_fail_cleanly() {
    use peristome_runtime::{run_trajectory, seed_surface_in, Valleys};
    let inputs: Vec<(String, String)> = peristome::presets::ALL
        .iter()
        .map(|(_, path, text)| (path.to_string(), text.to_string()))
        .collect();
    let started = std::time::Instant::now();
    let integrated = std::sync::atomic::AtomicUsize::new(0);
    let (tried, accepted) = survive_with(&inputs, cases(40), 23, mutate_numbers, |text| {
        let Ok(loaded) = peristome::loaded::Loaded::from_text(text, "fuzz.toml") else {
            return false;
        };
        let Ok((surface, mut settings)) = loaded.surface() else {
            return false;
        };
        settings.max_steps = settings.max_steps.min(2000);
        settings.t_max = settings.t_max.min(20.0);
        let Ok(seeds) = seed_surface_in(&surface, loaded.kernels(), 0.3, 400, Valleys::True) else {
            return true;
        };
        for seed in seeds.iter().step_by((seeds.len() / 4).max(1)).take(4) {
            let _ = run_trajectory(&surface, loaded.kernels(), *seed, &settings);
            integrated.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        true
    });
    eprintln!(
        "fuzz presets: {tried} mutated configs, {accepted} prepared, {} trajectories, {:.1} s",
        integrated.into_inner(),
        started.elapsed().as_secs_f64()
    );
    assert!(tried >= 9 * 40.min(cases(40)), "{tried}");
    // Number edits keep most configs parseable, so preparation and integration are reached.
    assert!(accepted * 10 >= tried, "{accepted} of {tried}");
}

/// Mutated seeds files through the seeds reader on the example surface.
#[test]
fn mutated_seeds_files_never_panic_the_reader() {
    let loaded = peristome::loaded::Loaded::from_path(None).unwrap();
    let (surface, _) = loaded.surface().unwrap();
    let inputs = corpus("seeds");
    assert!(inputs.len() >= 2);
    for mutator in [mutate, mutate_numbers] {
        let (tried, accepted) = survive_with(&inputs, cases(1000), 31, mutator, |text| {
            peristome_runtime::read_seeds_csv(&surface, text, "fuzz.csv").is_ok()
        });
        eprintln!("fuzz seeds: {tried} mutated files, {accepted} read");
        assert!(tried >= 2 * cases(1000).min(1000));
    }
}

/// A capture run of two shards, written as `capture --shard K/2 --out` writes them.
fn two_shards(dir: &Path) -> [std::path::PathBuf; 2] {
    use peristome::study::capture::{capture, write_files, CaptureOptions, Seeding};
    let loaded = peristome::loaded::Loaded::from_path(None).unwrap();
    [1, 2].map(|k| {
        let options = CaptureOptions {
            seeding: Seeding::spread(0.3),
            shard: Some((k, 2)),
        };
        let run = capture(&loaded, &options, &peristome::study::control::Unwatched).unwrap();
        let out = dir.join(format!("shard-{k}"));
        std::fs::create_dir_all(&out).unwrap();
        write_files(&out, &run.summary, &run.rows).unwrap();
        out
    })
}

/// Mutated capture.csv and capture.json of one shard through the merge readers and merge.
#[test]
fn mutated_shard_files_never_panic_merge() {
    use peristome::study::merge::{merge, read_shard};
    let dir = crate::support::cli::scratch("fuzz-merge");
    let [one, two] = two_shards(&dir);
    let first = read_shard(&one).unwrap();
    let case = dir.join("case");
    std::fs::create_dir_all(&case).unwrap();
    for file in ["capture.csv", "capture.json"] {
        let other = if file == "capture.csv" {
            "capture.json"
        } else {
            "capture.csv"
        };
        std::fs::copy(two.join(other), case.join(other)).unwrap();
        let inputs = vec![(
            file.to_string(),
            std::fs::read_to_string(two.join(file)).unwrap(),
        )];
        for mutator in [mutate, mutate_numbers] {
            let (tried, accepted) = survive_with(&inputs, cases(150), 41, mutator, |text| {
                std::fs::write(case.join(file), text).unwrap();
                match read_shard(&case) {
                    Ok(shard) => merge(&[first.clone(), shard]).is_ok(),
                    Err(_) => false,
                }
            });
            eprintln!("fuzz merge: {tried} mutated {file}, {accepted} merged");
            assert!(tried >= cases(150).min(150));
        }
        std::fs::copy(two.join(file), case.join(file)).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Mutated sweep checkpoints through the checkpoint reader.
#[test]
fn mutated_checkpoints_never_panic_the_reader() {
    use peristome::study::sweep::{read_checkpoint, sweep, values, Identity, Param, Spec};
    let dir = crate::support::cli::scratch("fuzz-checkpoint");
    std::fs::create_dir_all(&dir).unwrap();
    let loaded = peristome::loaded::Loaded::from_path(None).unwrap();
    let spec = Spec {
        param: Param::Mu,
        delta: 0.3,
        valleys: peristome_runtime::Valleys::True,
        mu: None,
        wavenumber: 0.0,
        sharpness: 1,
    };
    let steps = values(0.1, 0.5, 3);
    let path = dir.join("sweep.checkpoint.jsonl");
    let unwatched = peristome::study::control::Unwatched;
    sweep(&loaded, &spec, &steps, Some(&path), false, &unwatched).unwrap();
    let identity = Identity::of(&loaded, &spec, &steps);
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(read_checkpoint(&text, "c", &identity).unwrap().len(), 3);
    let inputs = vec![("checkpoint".to_string(), text)];
    for mutator in [mutate, mutate_numbers] {
        let (tried, accepted) = survive_with(&inputs, cases(1000), 53, mutator, |text| {
            read_checkpoint(text, "fuzz.jsonl", &identity).is_ok()
        });
        eprintln!("fuzz checkpoint: {tried} mutated checkpoints, {accepted} read");
        assert!(tried >= cases(1000).min(1000));
    }
    // A checkpoint with a step repeated beyond the sweep's values is refused, not sliced past
    // its end (a panic before).
    let mut long = std::fs::read_to_string(&path).unwrap();
    let last = long.lines().last().unwrap().to_string();
    long.push_str(&(last + "\n"));
    let e = read_checkpoint(&long, "c", &identity)
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than the 3 values"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
