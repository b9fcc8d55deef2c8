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
