//! Fuzz target: the model-config parser and validation never panic, whatever the text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = peristome_runtime::ModelConfig::parse_with_warnings(text, "fuzz.toml");
    }
});
