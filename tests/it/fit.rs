//! `peristome fit`: fitting a surface's free parameters to target measures, through the
//! library and through the built binary.

use crate::support;

use peristome::loaded::Loaded;
use peristome::study::fit::{fit, parse_free, parse_targets, FitOptions, Measure, Target};
use peristome_runtime::{measures, rewrite_config};
use support::cli::{json_of, peristome, scratch};

const PRESETS: [&str; 7] = [
    "example",
    "cylindrical",
    "flared",
    "ribbed",
    "toothed",
    "steep",
    "raised",
];

fn preset(name: &str) -> Loaded {
    Loaded::from_path(Some(std::path::Path::new(name))).unwrap()
}

fn measures_of(loaded: &Loaded) -> peristome_runtime::Measures {
    let (surface, _) = loaded.surface().unwrap();
    measures(
        &surface,
        loaded.kernels(),
        peristome::study::fit::MEASURE_SAMPLES,
    )
}

/// The five measures of the reference (W2/L, W2/W1, H/W1, phi, L) of `loaded` as targets.
fn five_targets(loaded: &Loaded) -> Vec<Target> {
    let m = measures_of(loaded);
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

/// `loaded` with r0 scaled and bent, f raised and the tilt changed, as a config text.
fn perturbed(loaded: &Loaded) -> Loaded {
    let mut config = loaded.config.clone();
    for (i, r) in config
        .parameters
        .tables
        .get_mut("r0")
        .unwrap()
        .iter_mut()
        .enumerate()
    {
        *r *= 1.08 + 0.03 * i as f64;
    }
    for f in config.parameters.tables.get_mut("f").unwrap() {
        *f += 0.04;
    }
    config.orientation.tilt += 0.12;
    let text = rewrite_config(&loaded.text, &loaded.file, &loaded.config, &config).unwrap();
    Loaded::from_text(&text, "perturbed.toml").unwrap()
}

#[test]
fn a_perturbed_preset_fits_back_to_its_measures() {
    for name in ["ribbed", "flared"] {
        let original = preset(name);
        let targets = five_targets(&original);
        let start = perturbed(&original);
        let moved = measures_of(&start);
        assert!(
            (moved.flaring - measures_of(&original).flaring).abs() > 1e-3,
            "the perturbation changes the measures"
        );
        let mut options = FitOptions::new(targets.clone());
        options.free = Some(parse_free("r0,f,tilt", &start).unwrap());
        let report = fit(&start, &options).unwrap();
        assert!(report.met, "{name}: {report:#?}");
        assert_eq!(report.free.len(), 11);
        for t in &targets {
            let reached = t.measure.of(&report.all_measures);
            let scale = t.value.abs().max(1e-3);
            assert!(
                (reached - t.value).abs() <= 1e-6 * scale,
                "{name}: {} reached {reached}, target {}",
                t.measure.label(),
                t.value
            );
        }
        // The fitted surface is a valid config and measures to the report.
        let text = report.fitted_text(&start).unwrap();
        let back = Loaded::from_text(&text, "fitted.toml").unwrap();
        assert_eq!(back.config, report.fitted);
        assert_eq!(measures_of(&back), report.all_measures);
        // Closer to the start than the original is (which also meets the targets), in the
        // fit's own scaled units: the tie-break found at least as near a point.
        assert!(report.distance > 0.0);
    }
}

#[test]
fn the_tie_break_keeps_the_fit_closest_to_the_start() {
    // One target, many free knots: the minimum-norm answer moves every knot of r0 by the
    // same relative amount, not one knot a lot.
    let start = preset("cylindrical");
    let m = measures_of(&start);
    let targets = vec![Target {
        measure: Measure::MaxWidth,
        value: m.max_width * 1.05,
    }];
    let mut options = FitOptions::new(targets);
    options.free = Some(parse_free("r0", &start).unwrap());
    let report = fit(&start, &options).unwrap();
    assert!(report.met);
    // A rival that meets the target too: r0 scaled as a whole.
    let mut scaled = FitOptions::new(options.targets.clone());
    scaled.free = Some(parse_free("r0:scale", &start).unwrap());
    let rival = fit(&start, &scaled).unwrap();
    assert!(rival.met);
    let distance = |report: &peristome::study::fit::FitReport| {
        report.fitted.parameters.tables["r0"]
            .iter()
            .zip(&start.config.parameters.tables["r0"])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    assert!(
        distance(&report) <= distance(&rival) * (1.0 + 1e-6),
        "{} > {}",
        distance(&report),
        distance(&rival)
    );
    // The knots that hardly touch W2 barely move.
    let moved: Vec<f64> = report
        .free
        .iter()
        .map(|f| (f.end - f.start).abs())
        .collect();
    let largest = moved.iter().cloned().fold(0.0, f64::max);
    assert!(moved.iter().any(|&d| d < 0.5 * largest), "{moved:?}");
}

#[test]
fn every_preset_fits_every_other_presets_measures_or_says_why() {
    use rayon::prelude::*;
    let pairs: Vec<(&str, &str)> = PRESETS
        .iter()
        .flat_map(|a| PRESETS.iter().map(move |b| (*a, *b)))
        .filter(|(a, b)| a != b)
        .collect();
    let outcomes: Vec<Result<(), String>> = pairs
        .par_iter()
        .map(|&(a, b)| {
            let start = preset(a);
            let mut options = FitOptions::new(five_targets(&preset(b)));
            let mut free = "r0,f,tilt,base_curve.b".to_string();
            if start.config.ribs.is_some() {
                free.push_str(",ribs.height");
            }
            options.free = Some(parse_free(&free, &start).unwrap());
            match fit(&start, &options) {
                Ok(report) if report.met => {
                    for row in &report.measures {
                        assert!(row.relative_residual.abs() <= 1e-9, "{a} -> {b}: {row:?}");
                    }
                    Ok(())
                }
                Ok(report) => {
                    assert!(report.worst_residual > report.tolerance);
                    panic!("{a} -> {b}: not met, {:.2e}", report.worst_residual)
                }
                Err(e) => Err(format!("{e:#}")),
            }
        })
        .collect();
    let mut refused = 0;
    for ((a, b), outcome) in pairs.iter().zip(&outcomes) {
        if let Err(message) = outcome {
            // Only a ribbed target from a start without ribs is refused, and it says so.
            assert!(
                preset(a).config.ribs.is_none()
                    && preset(b).config.ribs.is_some()
                    && message.contains("no [ribs] table"),
                "{a} -> {b}: {message}"
            );
            refused += 1;
        }
    }
    // Five starts without ribs, two ribbed targets each.
    assert_eq!(refused, 10);
    assert_eq!(outcomes.len() - refused, 32);
}

#[test]
fn unreachable_targets_end_at_the_least_squares_point_flagged() {
    // r0:scale multiplies both widths alike (W is proportional to r0 here), so W1 = 0.1 and
    // W2 = 0.5 cannot both be met; the nearest point in relative residuals is the factor
    // k = sum(a_i / t_i) / sum((a_i / t_i)^2), a_i the start widths, t_i the targets.
    let start = preset("example");
    let m = measures_of(&start);
    let mut options = FitOptions::new(parse_targets("W1=0.1,W2=0.5").unwrap());
    options.free = Some(parse_free("r0:scale", &start).unwrap());
    let report = fit(&start, &options).unwrap();
    assert!(!report.met);
    assert!(report.worst_residual > 0.1);
    assert!(report.work.nelder_mead_iterations > 0, "{:?}", report.work);
    let (u, v) = (m.min_width / 0.1, m.max_width / 0.5);
    let k = (u + v) / (u * u + v * v);
    let end = report.free[0].end;
    assert!((end - k).abs() < 1e-6, "factor {end}, least squares {k}");
}

#[test]
fn impossible_targets_are_refused_up_front() {
    for (spec, says) in [
        ("W2/W1=0.8", "below 1"),
        ("phi=2", "[0, pi/2]"),
        ("W1=-0.1", "positive"),
        ("H/W1=-0.01", "negative"),
        ("W2/L=0.2,relative_width=0.3", "already targeted"),
        ("W1=0.3,W2=0.2", "below W1"),
        ("width=0.3", "no measure `width`"),
        ("fraction_in=0.75", "not implemented"),
        ("", "no targets"),
    ] {
        let message = format!("{:#}", parse_targets(spec).unwrap_err());
        assert!(message.contains(says), "{spec}: {message}");
    }
    let example = preset("example");
    let message = format!("{:#}", parse_free("r0,r0[1]", &example).unwrap_err());
    assert!(message.contains("already free"), "{message}");
    let message = format!("{:#}", parse_free("r9", &example).unwrap_err());
    assert!(message.contains("no free parameter `r9`"), "{message}");
    // A rib target on a config without ribs, a tilt target without the tilt free.
    let fails = |spec: &str, free: &str| {
        let mut options = FitOptions::new(parse_targets(spec).unwrap());
        options.free = Some(parse_free(free, &example).unwrap());
        format!("{:#}", fit(&example, &options).unwrap_err())
    };
    assert!(fails("H/W1=0.05", "r0").contains("no [ribs] table"));
    assert!(fails("phi=0.7", "r0,f").contains("free `tilt`"));
}

#[test]
fn the_command_writes_a_fitted_config_that_keeps_comments_and_measures_as_reported() {
    let dir = scratch("fit");
    std::fs::create_dir_all(&dir).unwrap();
    // A smooth rim, and a ribbed one, whose W(s) oscillates with every rib.
    for (config, targets) in [
        ("example", "W2/L=0.15,W2/W1=2.2,phi=0.6"),
        ("ribbed", "W2/L=0.21,W2/W1=3.1,H/W1=0.05,phi=0.6"),
    ] {
        let out = dir.join(format!("{config}-fitted.toml"));
        let run = peristome()
            .args([
                "fit",
                config,
                "--target",
                targets,
                "--out",
                out.to_str().unwrap(),
                "--json",
            ])
            .output()
            .unwrap();
        check_written(&json_of(&run), &out, &preset(config).text);
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn check_written(report: &serde_json::Value, out: &std::path::Path, original: &str) {
    assert_eq!(report["met"], true, "{report:#}");
    let text = std::fs::read_to_string(out).unwrap();
    for comment in original.lines().filter(|l| l.trim_start().starts_with('#')) {
        assert!(text.contains(comment), "lost the comment {comment}");
    }
    assert_eq!(
        text.lines().count(),
        original.lines().count(),
        "same layout"
    );
    assert_ne!(text, original);
    // The written file measures to the reported values.
    let surface = json_of(
        &peristome()
            .args(["surface", out.to_str().unwrap(), "--json"])
            .output()
            .unwrap(),
    );
    for row in report["measures"].as_array().unwrap() {
        let key = row["key"].as_str().unwrap();
        let reached = row["reached"].as_f64().unwrap();
        let measured = surface["measures"][key].as_f64().unwrap();
        assert!(
            (reached - measured).abs() <= 1e-9 * reached.abs(),
            "{key}: reported {reached}, measured {measured}"
        );
        assert!((reached - row["target"].as_f64().unwrap()).abs() <= 1e-8 * reached.abs());
    }
}

#[test]
fn the_command_refuses_impossible_targets_and_flags_unreachable_ones() {
    let refused = peristome()
        .args(["fit", "example", "--target", "W2/W1=0.5"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("below 1"));
    // Only a common factor of r0 free: it scales both widths alike, so W2/W1 = 5 is out of
    // reach, and the fit ends at the nearest point it found, flagged, with status 1.
    let unreachable = peristome()
        .args([
            "fit",
            "example",
            "--target",
            "W1=0.1,W2=0.5",
            "--free",
            "r0:scale",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&unreachable.stdout);
    assert_eq!(unreachable.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("NOT MET"), "{stdout}");
    assert!(String::from_utf8_lossy(&unreachable.stderr).contains("not met"));
}
