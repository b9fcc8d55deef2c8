//! Every kind of bad model config is an error that names the file, the line and column of the
//! key, the key and what was expected; doubtful ones give warnings. None panics.

use crate::support;

use peristome_runtime::{check_metric, ModelConfig, Surface};
use support::torus::{config_with, Torus};

const EXAMPLE: &str = include_str!("../../../presets/example.toml");

/// The 1-based line of the first line of `text` that starts with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(prefix))
        .expect(prefix)
        + 1
}

fn error_of(text: &str) -> String {
    ModelConfig::parse(text, "bad.toml")
        .expect_err("must be rejected")
        .to_string()
}

/// (what to replace, by what, the key, the start of its line, a piece of the message)
const CASES: &[(&str, &str, &str, &str, &str)] = &[
    ("r0     = [0.10, 0.11, 0.12, 0.14, 0.16]", "r0     = [0.10, 0.11]", "parameters.r0", "r0 ", "has 5 knots but 2 values"),
    (
        "s      = [0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345, 3.141592653589793]",
        "s      = [0.0]\nh2x = 0",
        "parameters.h2x",
        "h2x",
        "a table of values at the knots is a list of numbers",
    ),
    ("tilt = 0.5", "tilt = \"half\"", "", "", ""),
    (
        "s      = [0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345, 3.141592653589793]",
        "s      = [0.0, 1.5707963267948966, 0.7853981633974483, 2.356194490192345, 3.141592653589793]",
        "parameters.s",
        "s ",
        "knots must increase strictly",
    ),
    ("r0     = [0.10, 0.11, 0.12, 0.14, 0.16]", "r0     = [0.10, nan, 0.12, 0.14, 0.16]", "parameters.r0", "r0 ", "value 1 is not a finite number"),
    ("r0     = [0.10, 0.11, 0.12, 0.14, 0.16]", "r0     = [0.10, 0.11, -0.12, 0.14, 0.16]", "parameters.r0", "r0 ", "must stay positive"),
    // All knots positive, but the spline dips below zero between them.
    ("r0     = [0.10, 0.11, 0.12, 0.14, 0.16]", "r0     = [0.3, 0.3, 0.3, 0.001, 0.0011]", "parameters.r0", "r0 ", "its spline is -"),
    ("theta2 = [2.3, 2.4, 2.6, 2.5, 2.4]", "theta2 = [2.3, 2.4, -1.5, 2.5, 2.4]", "parameters.theta1", "theta1 ", "must stay below the outside edge"),
    ("tilt = 0.5 ", "tilt = 1.7 ", "orientation.tilt", "tilt", "must lie in [0, pi/2]"),
    ("tilt = 0.5 ", "tilt = inf ", "orientation.tilt", "tilt", "must be a finite number"),
    ("[flaring]\nscale = 1.0", "[flaring]\nscale = nan", "flaring.scale", "scale", "must be a finite number"),
    ("b = 1.5", "b = 0.0", "base_curve.b", "b ", "must be a positive number"),
];

#[test]
fn each_bad_value_names_its_key_and_position() {
    for (from, to, key, line_start, message) in CASES {
        assert!(EXAMPLE.contains(from), "the example has `{from}`");
        let bad = EXAMPLE.replacen(from, to, 1);
        let e = error_of(&bad);
        if key.is_empty() {
            // Serde's own errors (here: too few knots come with an unknown key) still name
            // the file and a line.
            assert!(e.starts_with("bad.toml: ") && e.contains("line"), "{e}");
            continue;
        }
        let line = line_of(&bad, line_start);
        let expected = format!("bad.toml:{line}:");
        assert!(
            e.starts_with(&expected),
            "{to}: `{e}` should start with {expected}"
        );
        assert!(
            e.contains(&format!(" {key}: ")),
            "{to}: `{e}` should name {key}"
        );
        assert!(e.contains(message), "{to}: `{e}` should say `{message}`");
    }
}

fn with_ribs(ribs: &str) -> String {
    format!("{EXAMPLE}\n[ribs]\n{ribs}\n")
}

#[test]
fn rib_errors_name_their_key() {
    for (ribs, key, message) in [
        (
            "height = -0.01\nwavenumber = 40.0\nsharpness = 4",
            "ribs.height",
            "must not be negative",
        ),
        (
            "height = 0.01\nwavenumber = -40.0\nsharpness = 4",
            "ribs.wavenumber",
            "must not be negative",
        ),
        (
            "height = 0.01\nwavenumber = 40.0\nsharpness = 0",
            "ribs.sharpness",
            "at least 1",
        ),
    ] {
        let text = with_ribs(ribs);
        let e = error_of(&text);
        let field = key.split('.').nth(1).unwrap();
        let line = line_of(&text, field);
        assert!(e.starts_with(&format!("bad.toml:{line}:")), "{e}");
        assert!(e.contains(key) && e.contains(message), "{e}");
    }
    // A fractional sharpness is a type error from the parser, with its line.
    let e = error_of(&with_ribs(
        "height = 0.01\nwavenumber = 40.0\nsharpness = 2.5",
    ));
    assert!(e.contains("sharpness") && e.contains("line"), "{e}");
}

#[test]
fn dynamics_errors_name_their_key() {
    for (setting, key) in [
        ("rtol = 0.0", "dynamics.rtol"),
        ("rtol = 0.5", "dynamics.rtol"),
        ("atol = -1.0", "dynamics.atol"),
        ("t_max = 0.0", "dynamics.t_max"),
        ("gravity = nan", "dynamics.gravity"),
        ("friction = -0.1", "dynamics.friction"),
        ("max_steps = 0", "dynamics.max_steps"),
    ] {
        let text = format!("{EXAMPLE}\n[dynamics]\n{setting}\n");
        let e = error_of(&text);
        let line = line_of(&text, setting.split(' ').next().unwrap());
        assert!(
            e.starts_with(&format!("bad.toml:{line}:")) && e.contains(key),
            "{setting}: {e}"
        );
    }
}

#[test]
fn a_stalling_base_curve_is_an_error_and_ends_off_the_plane_a_warning() {
    let points = |x: &str, y: &str| {
        EXAMPLE.replace(
            "kind = \"ellipse\"\na = 1.0\nb = 1.5",
            &format!("kind = \"points\"\ns = [0.0, 1.5707963267948966, 3.141592653589793]\nx = {x}\ny = {y}"),
        )
    };
    let e = error_of(&points("[0.0, 0.0, 0.0]", "[1.0, 1.0, 1.0]"));
    assert!(e.contains("base_curve.kind") && e.contains("stalls"), "{e}");
    // A base curve through points that crosses itself: x = sin s, y = -1.5 cos s + 2 sin 2s
    // meets itself where sin s = 3/8 (s and pi - s), as the test works out by hand.
    let n = 33;
    let s: Vec<f64> = (0..n)
        .map(|i| std::f64::consts::PI * i as f64 / (n - 1) as f64)
        .collect();
    let x: Vec<f64> = s.iter().map(|s| s.sin()).collect();
    let y: Vec<f64> = s
        .iter()
        .map(|s| -1.5 * s.cos() + 2.0 * (2.0 * s).sin())
        .collect();
    let crossing = EXAMPLE.replace(
        "kind = \"ellipse\"\na = 1.0\nb = 1.5",
        &format!("kind = \"points\"\ns = {s:?}\nx = {x:?}\ny = {y:?}"),
    );
    let e = error_of(&crossing);
    assert!(
        e.contains("base_curve.kind") && e.contains("crosses itself"),
        "{e}"
    );
    let at = (3.0f64 / 8.0).asin();
    let near = |text: &str| {
        text.split("s = ")
            .skip(1)
            .filter_map(|t| t.split([' ', ')']).next()?.parse::<f64>().ok())
            .collect::<Vec<f64>>()
    };
    let found = near(&e);
    assert_eq!(found.len(), 2, "{e}");
    assert!(
        (found[0] - at).abs() < 0.1 && (found[1] - (std::f64::consts::PI - at)).abs() < 0.1,
        "{e}"
    );
    let (_, warnings) =
        ModelConfig::parse_with_warnings(&points("[0.0, 1.0, 0.2]", "[-1.0, 0.0, 1.0]"), "w.toml")
            .unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("sn") && warnings[0].contains("symmetry plane"),
        "{warnings:?}"
    );
    let (_, none) = ModelConfig::parse_with_warnings(EXAMPLE, "ok.toml").unwrap();
    assert!(none.is_empty(), "{none:?}");
}

#[test]
fn a_surface_that_folds_is_caught_before_integration() {
    // A torus whose tube is wider than its ring: det G = (R - r cos theta)^2 r^2 vanishes.
    let folded = config_with(1.0, 1.5, &[0.0, 1.5, std::f64::consts::PI], (-1.0, 1.0), "");
    let surface = Surface::new(folded, "fold.toml", &Torus).unwrap();
    let e = check_metric(&surface, &Torus).unwrap_err().to_string();
    assert!(
        e.contains("turns over around the cross-section") && e.contains("theta"),
        "{e}"
    );
    // It names the knot interval and the tables there, not a fixed list.
    assert!(
        e.contains("between the knots s[0] = 0 and s[1] = 1.5") && e.contains("r0 = 1.5 and 1.5"),
        "{e}"
    );
    // A cross-section wound almost twice (theta from -6 to 6 around a circular tube) is
    // regular everywhere locally but overlaps itself: refused, naming the edges.
    let wound = config_with(3.0, 1.0, &[0.0, 1.5, std::f64::consts::PI], (-6.0, 6.0), "");
    let surface = Surface::new(wound, "wound.toml", &Torus).unwrap();
    let e = check_metric(&surface, &Torus).unwrap_err().to_string();
    assert!(
        e.contains("turns through 12.000 rad, more than a full turn")
            && e.contains("theta1 = -6 and -6; theta2 = 6 and 6"),
        "{e}"
    );
    // A full turn (a closed tube) is not an overlap.
    let pi = std::f64::consts::PI;
    let closed = config_with(3.0, 1.0, &[0.0, 1.5, pi], (-pi, pi), "");
    let surface = Surface::new(closed, "closed.toml", &Torus).unwrap();
    assert!(check_metric(&surface, &Torus).is_ok());
    let fine = config_with(3.0, 1.0, &[0.0, 1.5, std::f64::consts::PI], (-1.0, 2.0), "");
    let surface = Surface::new(fine, "ok.toml", &Torus).unwrap();
    assert!(check_metric(&surface, &Torus).is_ok());
}

#[test]
fn the_fold_check_reports_the_first_cross_section_that_fails() {
    // A tube that widens along s past its ring's radius 1: every cross-section from where r0
    // reaches about 1 on folds. The cross-sections are checked in parallel; the error must be
    // the first in s, as checking them in order would find it, on any number of threads.
    let text = "name = \"torus\"\n[base_curve]\nkind = \"ellipse\"\na = 1.0\nb = 1.0\n\
                [parameters]\ns = [0.0, 1.5, 3.0]\nh2 = [0.0, 0.0, 0.0]\n\
                r0 = [0.5, 0.5, 1.5]\nf = [0.0, 0.0, 0.0]\nvarphi = [0.0, 0.0, 0.0]\n\
                Theta = [0.0, 0.0, 0.0]\ntheta1 = [-1.0, -1.0, -1.0]\ntheta2 = [1.0, 1.0, 1.0]\n";
    let config = ModelConfig::parse(text, "widening.toml").unwrap();
    let surface = Surface::new(config, "widening.toml", &Torus).unwrap();
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| check_metric(&surface, &Torus).unwrap_err())
    };
    let (one, two, four) = (on(1), on(2), on(4));
    assert_eq!(
        (one.s, one.theta),
        (two.s, two.theta),
        "{one} against {two}"
    );
    assert_eq!(
        (one.s, one.theta),
        (four.s, four.theta),
        "{one} against {four}"
    );
    // The samples along s are the knots and 64 points inside each piece: r0 is below 1 at
    // every one before the reported s, and about 1 or more there.
    let r0 = |s: f64| {
        let mut jets = vec![0.0; surface.len()];
        surface.fill(s, &mut jets);
        jets[0]
    };
    assert!(r0(one.s) > 0.99, "r0 = {} at {one}", r0(one.s));
    let before: Vec<f64> = (0..64)
        .map(|k| 1.5 + 1.5 * k as f64 / 64.0)
        .filter(|&s| s < one.s)
        .collect();
    assert!(
        before.len() > 10,
        "the fold starts inside the second piece: {one}"
    );
    for s in before {
        assert!(r0(s) < 1.0, "r0 = {} at s = {s}, before {one}", r0(s));
    }
}

#[test]
fn random_edits_of_a_config_never_panic() {
    // Replace one number of the example by a value from a hostile list, many times over.
    let hostile = [
        "0", "-0.0", "1e308", "-1e308", "nan", "inf", "-inf", "1e-320", "3.5", "-2",
    ];
    let numbers: Vec<(usize, usize)> = {
        let bytes = EXAMPLE.as_bytes();
        let mut spans = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
                let start = i;
                while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                    i += 1;
                }
                spans.push((start, i));
            }
            i += 1;
        }
        spans
    };
    let mut tried = 0;
    for (k, (start, end)) in numbers.iter().enumerate() {
        for value in hostile.iter().skip(k % 3).step_by(2) {
            let text = format!("{}{value}{}", &EXAMPLE[..*start], &EXAMPLE[*end..]);
            let result = std::panic::catch_unwind(|| {
                if let Ok(config) = ModelConfig::parse(&text, "edit.toml") {
                    let _ =
                        Surface::new(config, "edit.toml", &Torus).map(|s| check_metric(&s, &Torus));
                }
            });
            assert!(result.is_ok(), "panicked on:\n{text}");
            tried += 1;
        }
    }
    assert!(tried > 200, "{tried}");
}
