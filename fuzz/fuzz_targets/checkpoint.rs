//! Fuzz target: the sweep checkpoint reader (`sweep --resume`) never panics, whatever the text
//! (checked against the identity of a mu sweep of the example).
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use peristome::study::sweep::{read_checkpoint, values, Identity, Param, Spec};

fn identity() -> &'static Identity {
    static IDENTITY: OnceLock<Identity> = OnceLock::new();
    IDENTITY.get_or_init(|| {
        let loaded = peristome::loaded::Loaded::from_path(None).expect("the example loads");
        let spec = Spec {
            param: Param::Mu,
            delta: 0.3,
            valleys: peristome_runtime::Valleys::True,
            mu: None,
            wavenumber: 0.0,
            sharpness: 1,
        };
        Identity::of(&loaded, &spec, &values(0.1, 0.5, 3))
    })
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = read_checkpoint(text, "fuzz.jsonl", identity());
    }
});
