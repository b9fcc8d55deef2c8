//! `peristome fit` timed: five measures (W2/L, W2/W1, H/W1, phi, L) and about ten free
//! parameters, as the minimum and median of repeated whole fits (the minimum is the code's
//! cost on a shared machine, the median what a user sees). Two fits: the ribbed preset with
//! r0, f and tilt perturbed, back to its own measures (free r0, f, tilt: 11 parameters), and
//! the example preset to the flared preset's measures (free r0:scale, f, tilt, base_curve.b:
//! 8 parameters). `cargo bench --bench fit [-- ROUNDS]`.

use std::path::Path;
use std::time::Instant;

use peristome::loaded::Loaded;
use peristome::study::fit::{fit, parse_free, FitOptions, Measure, Target};
use peristome_runtime::{measures, rewrite_config};

fn preset(name: &str) -> Loaded {
    Loaded::from_path(Some(Path::new(name))).expect("preset")
}

fn five_targets(loaded: &Loaded) -> Vec<Target> {
    let (surface, _) = loaded.surface().expect("surface");
    let m = measures(
        &surface,
        loaded.kernels(),
        peristome::study::fit::MEASURE_SAMPLES,
    );
    [
        Measure::RelativeWidth,
        Measure::Flaring,
        Measure::RibProminence,
        Measure::Tilt,
        Measure::Length,
    ]
    .into_iter()
    .map(|measure| Target {
        measure,
        value: measure.of(&m),
    })
    .collect()
}

fn perturbed(loaded: &Loaded) -> Loaded {
    let mut config = loaded.config.clone();
    let r0 = config.parameters.tables.get_mut("r0").expect("r0");
    for (i, r) in r0.iter_mut().enumerate() {
        *r *= 1.08 + 0.03 * i as f64;
    }
    for f in config.parameters.tables.get_mut("f").expect("f") {
        *f += 0.04;
    }
    config.orientation.tilt += 0.12;
    let text = rewrite_config(&loaded.text, &loaded.file, &loaded.config, &config).expect("text");
    Loaded::from_text(&text, "perturbed.toml").expect("config")
}

fn time(label: &str, rounds: usize, start: &Loaded, targets: &[Target], free: &str) {
    let mut options = FitOptions::new(targets.to_vec());
    options.free = Some(parse_free(free, start).expect("free"));
    let mut seconds = Vec::new();
    let mut last = None;
    for _ in 0..rounds {
        let clock = Instant::now();
        let report = fit(start, &options).expect("fit");
        seconds.push(clock.elapsed().as_secs_f64());
        last = Some(report);
    }
    seconds.sort_by(f64::total_cmp);
    let report = last.expect("a round");
    println!(
        "{label}: {} targets, {} free, met {}, worst residual {:.1e}, {} surfaces \
         ({} rejected); min {:.1} ms, median {:.1} ms over {rounds} fits",
        targets.len(),
        report.free.len(),
        report.met,
        report.worst_residual,
        report.work.evaluations,
        report.work.rejected,
        seconds[0] * 1e3,
        seconds[seconds.len() / 2] * 1e3,
    );
}

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments sets the rounds.
    let rounds = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(11);
    let ribbed = preset("ribbed");
    time(
        "ribbed perturbed -> ribbed",
        rounds,
        &perturbed(&ribbed),
        &five_targets(&ribbed),
        "r0,f,tilt",
    );
    time(
        "example -> flared",
        rounds,
        &preset("example"),
        &five_targets(&preset("flared")),
        "r0:scale,f,tilt,base_curve.b",
    );
}
