//! A base curve through points sampled from the example's ellipse behaves like the ellipse:
//! same area, widths and capture fractions, through the generated kernels.

use std::f64::consts::PI;

use peristome::kernels::Peristome;
use peristome_runtime::{capture, measures, seed_surface, ModelConfig, Outcome, Settings, Surface};

fn surface(text: &str) -> (Surface, Settings) {
    let config = ModelConfig::parse(text, "example.toml").unwrap();
    let settings = Settings::from_dynamics(&config.dynamics);
    (
        Surface::new(config, "example.toml", &Peristome).unwrap(),
        settings,
    )
}

#[test]
fn points_sampled_from_the_ellipse_give_the_ellipse_surface() {
    let (_, text) = peristome::presets::DEFAULT;
    let n = 33;
    let s: Vec<f64> = (0..n).map(|i| PI * i as f64 / (n - 1) as f64).collect();
    let x: Vec<f64> = s.iter().map(|s| 1.0 * s.sin()).collect();
    let y: Vec<f64> = s.iter().map(|s| -1.5 * s.cos()).collect();
    let points = text.replace(
        "kind = \"ellipse\"\na = 1.0\nb = 1.5",
        &format!("kind = \"points\"\ns = {s:?}\nx = {x:?}\ny = {y:?}"),
    );
    assert_ne!(points, text, "the preset's base curve should be replaced");
    let (ellipse, settings) = surface(text);
    let (through_points, _) = surface(&points);
    let (a, b) = (
        measures(&ellipse, &Peristome, 65),
        measures(&through_points, &Peristome, 65),
    );
    assert!((a.max_width - b.max_width).abs() < 1e-6, "{a:?} {b:?}");
    assert!((a.min_width - b.min_width).abs() < 1e-6, "{a:?} {b:?}");
    let seeds = seed_surface(&ellipse, &Peristome, 0.1, 100_000).unwrap();
    let (ca, cb) = (
        capture(&ellipse, &Peristome, &seeds, &settings).unwrap(),
        capture(&through_points, &Peristome, &seeds, &settings).unwrap(),
    );
    assert!((ca.area.value - cb.area.value).abs() < 1e-6 * ca.area.value);
    assert_eq!(cb.counts.failed, 0);
    // Seeds right at a watershed may go either way; the fractions agree to a seed or two.
    for outcome in Outcome::ALL {
        let (pa, pb) = (ca.counts.get(outcome) as i64, cb.counts.get(outcome) as i64);
        assert!((pa - pb).abs() <= 2, "{outcome:?}: {pa} vs {pb}");
    }
}
