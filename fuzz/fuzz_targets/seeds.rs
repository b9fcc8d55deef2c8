//! Fuzz target: the seeds CSV reader (`capture --seeds FILE`) on the example surface never
//! panics, whatever the text.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use peristome_runtime::Surface;

fn surface() -> &'static Surface {
    static SURFACE: OnceLock<Surface> = OnceLock::new();
    SURFACE.get_or_init(|| {
        let loaded = peristome::loaded::Loaded::from_path(None).expect("the example loads");
        loaded.surface().expect("the example prepares").0
    })
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = peristome_runtime::read_seeds_csv(surface(), text, "fuzz.csv");
    }
});
