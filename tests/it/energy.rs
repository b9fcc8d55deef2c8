//! The energetics helpers: dE's formula and the shape classifier, and the energy command's
//! outputs (9 panels x 6 gains, a figure that decodes).

use crate::support;

use peristome::energy::{net_energy, Shape, BETAS, GAINS};
use support::cli::{assert_success, peristome, scratch};

#[test]
fn net_energy_is_the_reference_formula() {
    // dE = c_g A_in^beta_g - c_c A^beta_c, by hand at one point.
    let de = net_energy(0.8, 2.0, 1.5, 2.5, 1.0, 0.2);
    assert!((de - (1.5 * 0.8f64.powf(2.5) - 2.0f64.powf(0.2))).abs() < 1e-15);
    assert_eq!(net_energy(1.0, 1.0, 1.0, 1.0, 1.0, 1.0), 0.0);
}

#[test]
fn shapes_are_classified() {
    assert_eq!(Shape::of(&[1.0, 2.0, 3.0]), Shape::Rises);
    assert_eq!(Shape::of(&[3.0, 2.0, 2.0, 1.0]), Shape::Falls);
    assert_eq!(Shape::of(&[1.0, 3.0, 2.0]), Shape::InteriorMaximum);
    assert_eq!(Shape::of(&[3.0, 1.0, 2.0]), Shape::InteriorMinimum);
    assert_eq!(Shape::of(&[1.0, 3.0, 2.0, 4.0]), Shape::Mixed);
    assert_eq!(Shape::of(&[2.0, 2.0]), Shape::Flat);
    // A concave function of x has an interior maximum; x^2.5 - x rises after a dip.
    let xs: Vec<f64> = (0..=20).map(|i| 0.2 + 0.1 * i as f64).collect();
    let concave: Vec<f64> = xs.iter().map(|x| 2.0 * x - x * x).collect();
    assert_eq!(Shape::of(&concave), Shape::InteriorMaximum);
    let dip: Vec<f64> = xs.iter().map(|x| x.powf(2.5) - x).collect();
    assert_eq!(Shape::of(&dip), Shape::InteriorMinimum);
}

#[test]
fn trends_see_through_seed_jitter() {
    let xs: Vec<f64> = (0..=20).map(|i| 1.6 + 0.08 * i as f64).collect();
    // A rise with a one-seed wobble: the strict shape turns, the trend rises.
    let wobble = |i: usize| if i % 4 == 1 { 0.012 } else { 0.0 };
    let rising: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(i, x)| 0.1 * x + wobble(i))
        .collect();
    assert_eq!(Shape::of(&rising), Shape::Mixed);
    assert_eq!(Shape::trend(&xs, &rising), Shape::Rises);
    let falling: Vec<f64> = rising.iter().map(|y| -y).collect();
    assert_eq!(Shape::trend(&xs, &falling), Shape::Falls);
    // A hump and a dip well inside the range, with the same wobble.
    let hump: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(i, x)| -(x - 2.4) * (x - 2.4) + wobble(i))
        .collect();
    assert_eq!(Shape::trend(&xs, &hump), Shape::InteriorMaximum);
    let dip: Vec<f64> = hump.iter().map(|y| -y).collect();
    assert_eq!(Shape::trend(&xs, &dip), Shape::InteriorMinimum);
    // A convex rise whose vertex lies left of the range only rises, jitter and all.
    let convex: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(i, x)| (x - 1.0) * (x - 1.0) + 12.5 * wobble(i))
        .collect();
    assert_eq!(Shape::of(&convex), Shape::Mixed);
    assert_eq!(Shape::trend(&xs, &convex), Shape::Rises);
    // The order of the points does not matter.
    let mut rev_x = xs.clone();
    rev_x.reverse();
    let mut rev_y = hump.clone();
    rev_y.reverse();
    assert_eq!(Shape::trend(&rev_x, &rev_y), Shape::InteriorMaximum);
    // Pure jitter about a level is flat, not a hump.
    let level: Vec<f64> = (0..xs.len()).map(|i| 1.0 + wobble(i)).collect();
    assert_eq!(Shape::trend(&xs, &level), Shape::Flat);
    // Non-finite values have no shape; ties in x leave too few abscissae for a quadratic.
    assert_eq!(
        Shape::trend(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, f64::NAN, 2.0]),
        Shape::Undefined
    );
    assert_eq!(
        Shape::trend(&[0.0, 0.0, 1.0], &[0.0, 1.0, 0.5]),
        Shape::of(&[0.0, 1.0, 0.5])
    );
}

#[test]
fn a_rise_whose_fit_turns_only_within_the_jitter_rises() {
    // dE of the (1, 1) panel at c_g = 1.75 in a 21-step flaring study of the example: the
    // largest value is the last, but a quadratic through the seed jitter bends down at the end
    // by less than the jitter. Points clustered at small W2/W1, as in the study.
    let xs: Vec<f64> = (0..21)
        .map(|i| {
            let b = 0.1 * i as f64;
            1.6 + 0.05 * b + 0.4 * (b - 1.0).max(0.0).powi(2)
        })
        .collect();
    let jitter = [
        0.0, 0.01, -0.008, 0.012, -0.01, 0.006, 0.0, -0.012, 0.01, -0.004,
    ];
    let ys: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(i, x)| 0.6 + 0.05 * (x - 1.6) + jitter[i % jitter.len()])
        .collect();
    assert_eq!(Shape::of(&ys), Shape::Mixed);
    assert_eq!(Shape::trend(&xs, &ys), Shape::Rises);
}

#[test]
fn the_energy_command_writes_every_panel_and_gain() {
    let dir = scratch("energy");
    let out = peristome()
        .args([
            "energy", "--to", "1.5", "--steps", "3", "--delta", "0.15", "--json", "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let verdicts: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        verdicts.as_array().unwrap().len(),
        BETAS.len() * BETAS.len() * GAINS.len()
    );
    let csv = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9 * 6 * 3);
    let image = image::open(dir.join("energy.png")).unwrap().to_rgb8();
    assert!(image.width() >= 1000);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn flaring_widens_the_rim_monotonically() {
    // W2/W1 against the flaring scale beta on every preset of a model that flares: never
    // decreasing.
    use peristome::loaded::Loaded;
    use peristome_runtime::{measures, FLARING};
    for (name, path, text) in peristome::presets::ALL {
        let loaded = Loaded::from_text(text, path).unwrap();
        if !loaded.kernels().interface().declares_function(FLARING) {
            continue;
        }
        let mut last = 0.0;
        for k in 0..=10 {
            let beta = 0.2 * k as f64;
            let mut config = loaded.config.clone();
            config.flaring.scale = beta;
            let (surface, _) = loaded.surface_of(config).unwrap();
            let w = measures(&surface, loaded.kernels(), 129).flaring;
            assert!(
                w >= last - 1e-12,
                "{name}: W2/W1 fell from {last} to {w} at beta = {beta}"
            );
            last = w;
        }
    }
}

#[test]
fn on_the_example_cheap_gain_exponents_fall_and_steep_ones_rise() {
    // The reference: with beta_c = 1 and beta_g < 1, dE falls with flaring. And with a steep
    // gain exponent against a flat cost (2.5, 0.2), more capture area always pays.
    let out = peristome()
        .args([
            "energy", "--to", "2", "--steps", "5", "--delta", "0.1", "--json",
        ])
        .output()
        .unwrap();
    assert_success(&out);
    let verdicts: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for v in verdicts.as_array().unwrap() {
        let (bg, bc) = (v["beta_g"].as_f64().unwrap(), v["beta_c"].as_f64().unwrap());
        if (bg, bc) == (0.2, 1.0) {
            assert_eq!(v["shape"], "falls", "{v}");
        }
        if (bg, bc) == (2.5, 0.2) {
            assert_eq!(v["shape"], "rises", "{v}");
        }
    }
}

#[test]
fn the_ribs_study_covers_three_families_and_draws_them() {
    let dir = scratch("ribs");
    let out = peristome()
        .args([
            "ribs", "--to", "0.01", "--steps", "2", "--delta", "0.2", "--json", "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let steps: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let steps = steps.as_array().unwrap();
    assert_eq!(steps.len(), 3 * 2);
    // At eps = 0 the three families are the same smooth surface; ribs add area.
    let area = |s: &serde_json::Value| s["row"]["surface_area"].as_f64().unwrap();
    // Every step, eps = 0 included, is seeded in the same valleys (SI 2A). For even m the
    // profile cos^m is 0 there, so the valley cross-sections are the smooth ones and the seeds
    // are the same; for m = 1 the valleys are eps deep (cos = -1), the cross-sections shorter,
    // and the seeds along them fewer.
    let seeds = |s: &serde_json::Value| s["row"]["seeds"].as_u64().unwrap();
    for family in steps.chunks(2) {
        assert!((area(&family[0]) - area(&steps[0])).abs() < 1e-9);
        assert!(area(&family[1]) > area(&family[0]));
        if family[0]["sharpness"].as_u64().unwrap() % 2 == 0 {
            assert_eq!(seeds(&family[0]), seeds(&family[1]));
        } else {
            assert!(seeds(&family[1]) <= seeds(&family[0]));
            assert!(seeds(&family[1]) * 10 >= seeds(&family[0]) * 9);
        }
    }
    let csv = std::fs::read_to_string(dir.join("ribs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6);
    assert!(image::open(dir.join("ribs.png")).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}
