//! Model configs: the example preset parses with its defaults; mistakes name file, key and line.

use peristome_runtime::{ConfigError, EndCondition, ModelConfig, Surface};

const EXAMPLE: &str = include_str!("../../presets/example.toml");

#[test]
fn example_preset_parses_with_defaults() {
    let c = ModelConfig::parse(EXAMPLE, "presets/example.toml").unwrap();
    assert_eq!(c.name, "example");
    assert_eq!(c.parameters.end_condition, EndCondition::Clamped);
    assert_eq!(c.dynamics.gravity, 1.0);
    assert_eq!(c.dynamics.rtol, 1e-10);
    assert_eq!(c.dynamics.t_max, 200.0);
    assert!(c.ribs.is_none());
}

#[test]
fn unknown_keys_name_the_key_and_line() {
    let bad = EXAMPLE.replace("tilt = 0.5", "tilt = 0.5\ntlit = 0.4");
    let e = ModelConfig::parse(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.toml: "), "{e}");
    assert!(e.contains("tlit") && e.contains("line 13"), "{e}");
}

#[test]
fn wrong_types_and_missing_tables_are_errors() {
    let bad = EXAMPLE.replace("a = 1.0", "a = \"one\"");
    let e = ModelConfig::parse(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 8, column 5") && e.contains("expected f64"),
        "{e}"
    );
    let missing = EXAMPLE.replace("[parameters]", "[params]");
    assert!(matches!(
        ModelConfig::parse(&missing, "m.toml"),
        Err(ConfigError::Syntax { .. })
    ));
}

#[test]
fn inputs_are_filled_from_the_config() {
    let c = ModelConfig::parse(EXAMPLE, "presets/example.toml").unwrap();
    let names = ["x_d1", "r0", "f_d1", "lambda", "phi", "eps", "g"];
    let surface = Surface::new(c, "presets/example.toml", &names).unwrap();
    let mut v = [0.0; 7];
    surface.fill(0.0, &mut v);
    // x' = a cos(0) = 1; r0 at the first knot; clamped: f' = 0 at the end; lambda(s1) = 0.
    let want = [1.0, 0.10, 0.0, 0.0, 0.5, 0.0, 1.0];
    for (got, want) in v.iter().zip(want) {
        assert!((got - want).abs() < 1e-15, "{v:?}");
    }
    let c = ModelConfig::parse(EXAMPLE, "x").unwrap();
    let e = Surface::new(c, "x", &["nope"]).unwrap_err().to_string();
    assert!(e.contains("`nope`"), "{e}");
}

#[test]
fn hoisted_sines_and_cosines_of_constants_are_filled_once() {
    // The generator hoists sin(phi) and cos(phi) out of the kernels as `_sin_phi`, `_cos_phi`.
    let c = ModelConfig::parse(EXAMPLE, "presets/example.toml").unwrap();
    let tilt = c.orientation.tilt;
    let names = ["_sin_phi", "_cos_phi", "_cos_g"];
    let surface = Surface::new(c, "presets/example.toml", &names).unwrap();
    let mut v = [f64::NAN; 3];
    surface.fill(1.0, &mut v);
    assert_eq!(v, [tilt.sin(), tilt.cos(), 1f64.cos()]);
    // Only constants can be hoisted: x varies with s, and lambda, though filled with 0 when
    // there are no ribs, is a function of s.
    for name in ["_sin_x", "_cos_lambda"] {
        let c = ModelConfig::parse(EXAMPLE, "x").unwrap();
        let e = Surface::new(c, "x", &[name]).unwrap_err().to_string();
        assert!(e.contains(&format!("`{name}`")), "{e}");
    }
}
