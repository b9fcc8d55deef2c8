//! Fuzz target: any config text that loads is prepared (folds and overlaps checked), seeded
//! and integrated briefly without a panic or a hang (work bounded per input).
#![no_main]

use libfuzzer_sys::fuzz_target;
use peristome_runtime::{run_trajectory, seed_surface_in, Valleys};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(loaded) = peristome::loaded::Loaded::from_text(text, "fuzz.toml") else {
        return;
    };
    let Ok((surface, mut settings)) = loaded.surface() else {
        return;
    };
    settings.max_steps = settings.max_steps.min(2000);
    settings.t_max = settings.t_max.min(20.0);
    if let Ok(seeds) = seed_surface_in(&surface, loaded.kernels(), 0.3, 400, Valleys::True) {
        for seed in seeds.iter().step_by((seeds.len() / 4).max(1)).take(4) {
            let _ = run_trajectory(&surface, loaded.kernels(), *seed, &settings);
        }
    }
});
