//! Model configs: the example preset parses with its defaults; mistakes name file, key and line.

use crate::support;

use peristome_runtime::{ConfigError, EndCondition, Input, Interface, ModelConfig, Surface};
use support::reads::Reads;

const EXAMPLE: &str = include_str!("../../../presets/example.toml");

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

/// A key of [parameters] that is not a list (a mistyped `end_condition`, a table written as one
/// number) is an error at its own line naming it, not one at the table's header.
#[test]
fn a_parameters_key_that_is_not_a_list_is_named_at_its_line() {
    let typo = EXAMPLE.replace("end_condition =", "end_conditon =");
    let e = ModelConfig::parse(&typo, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.toml:23:"), "{e}");
    assert!(
        e.contains("parameters.end_conditon") && e.contains("did you mean `end_condition`?"),
        "{e}"
    );
    let number = EXAMPLE.replace("r0     = [0.10, 0.11, 0.12, 0.14, 0.16]", "r0     = 0.1");
    let e = ModelConfig::parse(&number, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.toml:17:"), "{e}");
    assert!(
        e.contains("parameters.r0") && e.contains("list of numbers"),
        "{e}"
    );
    assert!(!e.contains("did you mean"), "{e}");
}

/// An interface reading `inputs`, declaring the peristome's functions and `k`.
fn reading(inputs: &'static [Input]) -> Reads {
    Reads(Box::leak(Box::new(Interface {
        name: "test",
        inputs,
        functions: &[
            "x", "y", "h2", "r0", "f", "varphi", "Theta", "theta1", "theta2",
        ],
        constants: &[],
        idle_when_zero: &[],
    })))
}

fn jet(function: &'static str, order: usize) -> Input {
    Input::Jet { function, order }
}

#[test]
fn inputs_are_filled_from_the_config() {
    let c = ModelConfig::parse(EXAMPLE, "presets/example.toml").unwrap();
    static INPUTS: [Input; 7] = [
        Input::Jet {
            function: "x",
            order: 1,
        },
        Input::Jet {
            function: "r0",
            order: 0,
        },
        Input::Jet {
            function: "f",
            order: 1,
        },
        Input::ArcLength,
        Input::Constant("phi"),
        Input::Constant("eps"),
        Input::Constant("g"),
    ];
    let surface = Surface::new(c, "presets/example.toml", &reading(&INPUTS)).unwrap();
    let mut v = [0.0; 7];
    surface.fill(0.0, &mut v);
    // x' = a cos(0) = 1; r0 at the first knot; clamped: f' = 0 at the end; lambda(s1) = 0.
    let want = [1.0, 0.10, 0.0, 0.0, 0.5, 0.0, 1.0];
    for (got, want) in v.iter().zip(want) {
        assert!((got - want).abs() < 1e-15, "{v:?}");
    }
    // At s = pi / 2 the arc length of the ellipse (a, b) = (1, 1.5) is its quarter perimeter,
    // 1.9826 (Ramanujan's approximation of the whole perimeter, / 4, to 1e-4).
    surface.fill(std::f64::consts::FRAC_PI_2, &mut v);
    let (a, b) = (1.0f64, 1.5f64);
    let h = ((a - b) / (a + b)).powi(2);
    let quarter =
        std::f64::consts::PI * (a + b) * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt())) / 4.0;
    assert!((v[3] - quarter).abs() < 1e-6, "{} against {quarter}", v[3]);
    let c = ModelConfig::parse(EXAMPLE, "x").unwrap();
    static NOPE: [Input; 1] = [Input::Jet {
        function: "nope",
        order: 0,
    }];
    let e = Surface::new(c, "x", &reading(&NOPE))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`nope`"), "{e}");
}

#[test]
fn the_flaring_scale_multiplies_f_and_only_f() {
    let text = EXAMPLE.replace("scale = 1.0", "scale = 2.5");
    let c = ModelConfig::parse(&text, "flared.toml").unwrap();
    static INPUTS: [Input; 3] = [
        Input::Jet {
            function: "f",
            order: 0,
        },
        Input::Jet {
            function: "f",
            order: 1,
        },
        Input::Jet {
            function: "r0",
            order: 0,
        },
    ];
    let surface = Surface::new(c, "flared.toml", &reading(&INPUTS)).unwrap();
    let mut v = [0.0; 3];
    // At the knot s = pi / 2 the table gives f = 0.30 and r0 = 0.12.
    surface.fill(std::f64::consts::FRAC_PI_2, &mut v);
    assert!((v[0] - 2.5 * 0.30).abs() < 1e-15, "{v:?}");
    assert!((v[2] - 0.12).abs() < 1e-15, "{v:?}");
    let f_d1 = surface
        .splines
        .get("f")
        .unwrap()
        .jet(std::f64::consts::FRAC_PI_2)[1];
    assert_eq!(v[1], 2.5 * f_d1);
    let _ = jet("f", 0);
}

#[test]
fn hoisted_sines_and_cosines_of_constants_are_filled_once() {
    // The generator hoists sin(phi) and cos(phi) out of the kernels as inputs of their own.
    let c = ModelConfig::parse(EXAMPLE, "presets/example.toml").unwrap();
    let tilt = c.orientation.tilt;
    static INPUTS: [Input; 3] = [Input::Sin("phi"), Input::Cos("phi"), Input::Cos("g")];
    let surface = Surface::new(c, "presets/example.toml", &reading(&INPUTS)).unwrap();
    let mut v = [f64::NAN; 3];
    surface.fill(1.0, &mut v);
    assert_eq!(v, [tilt.sin(), tilt.cos(), 1f64.cos()]);
    // A scalar the config does not have, and a derivative the splines do not give.
    static MISSING: [Input; 1] = [Input::Sin("k")];
    let c = ModelConfig::parse(EXAMPLE, "x").unwrap();
    let e = Surface::new(c, "x", &reading(&MISSING))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`k`"), "{e}");
    static FOURTH: [Input; 1] = [Input::Jet {
        function: "r0",
        order: 4,
    }];
    let c = ModelConfig::parse(EXAMPLE, "x").unwrap();
    let e = Surface::new(c, "x", &reading(&FOURTH))
        .unwrap_err()
        .to_string();
    assert!(e.contains("derivative 4 of `r0`"), "{e}");
}

#[test]
fn a_scalar_declared_whole_takes_only_whole_numbers() {
    static WHOLE: Interface = Interface {
        name: "counting",
        inputs: &[Input::Constant("n")],
        functions: &["x", "y", "theta1", "theta2"],
        constants: &[peristome_runtime::Constant {
            name: "n",
            integer: true,
        }],
        idle_when_zero: &[],
    };
    let base = "name = \"c\"\nmodel = \"counting\"\n[base_curve]\nkind = \"ellipse\"\na = 1.0\n\
        b = 1.0\n[parameters]\ns = [0.0, 3.141592653589793]\ntheta1 = [-1.0, -1.0]\n\
        theta2 = [1.0, 1.0]\n[constants]\n";
    for (value, ok) in [("3", true), ("3.0", true), ("2.5", false)] {
        let text = format!("{base}n = {value}\n");
        let c = ModelConfig::parse(&text, "c.toml").unwrap();
        let checked = peristome_runtime::check_against_model(&c, &text, "c.toml", &WHOLE);
        match (checked, ok) {
            (Ok(()), true) => {
                let surface = Surface::new(c, "c.toml", &Reads(&WHOLE)).unwrap();
                let mut v = [0.0];
                surface.fill(0.0, &mut v);
                assert_eq!(v[0], 3.0);
            }
            (Err(e), false) => {
                let e = e.to_string();
                assert!(e.starts_with("c.toml:12:5: constants.n:"), "{e}");
                assert!(e.contains("whole number, got 2.5"), "{e}");
            }
            (got, _) => panic!("n = {value}: {got:?}"),
        }
    }
}

/// Every spline-read input as the surface fills it (one table for all splines, evaluated run
/// by run) equals the spline's own jet times the flaring scale, to the bit, at points inside
/// every piece, on the knots and beyond the ends, under each end condition.
#[test]
fn spline_inputs_are_each_splines_jet_to_the_bit() {
    const FUNCTIONS: [&str; 7] = ["h2", "r0", "f", "varphi", "Theta", "theta1", "theta2"];
    // Runs of one order, runs broken by another order or by the base curve, single slots.
    static INPUTS: [Input; 30] = {
        let mut out = [Input::ArcLength; 30];
        let mut k = 0;
        while k < 28 {
            // Function k % 7, order k / 7: four runs of seven slots...
            out[k] = Input::Jet {
                function: FUNCTIONS[k % 7],
                order: k / 7,
            };
            k += 1;
        }
        out
    };
    // ...and the same slots shuffled, so that runs are short and orders interleave.
    static SHUFFLED: [Input; 30] = {
        let mut out = [Input::ArcLength; 30];
        let mut k = 0;
        while k < 28 {
            let j = (k * 11) % 28;
            out[k] = Input::Jet {
                function: FUNCTIONS[j % 7],
                order: j / 7,
            };
            k += 1;
        }
        out[28] = Input::Jet {
            function: "x",
            order: 2,
        };
        out[29] = Input::Jet {
            function: "f",
            order: 3,
        };
        out
    };
    for end in ["clamped", "not-a-knot", "natural"] {
        let text = EXAMPLE.replace("scale = 1.0", "scale = 2.5").replace(
            "end_condition = \"clamped\"",
            &format!("end_condition = \"{end}\""),
        );
        let c = ModelConfig::parse(&text, "scaled.toml").unwrap();
        let knots = c.parameters.s.clone();
        for inputs in [&INPUTS, &SHUFFLED] {
            let surface = Surface::new(c.clone(), "scaled.toml", &reading(inputs)).unwrap();
            let mut points: Vec<f64> = (-20..=340).map(|i| 0.01 * f64::from(i)).collect();
            points.extend(&knots);
            points.extend([-1.0, 4.0, std::f64::consts::PI + 1e-15]);
            for s in points {
                let mut v = [f64::NAN; 30];
                surface.fill(s, &mut v);
                for (slot, input) in inputs.iter().enumerate() {
                    let Input::Jet { function, order } = *input else {
                        continue;
                    };
                    let want = match function {
                        "x" => continue,
                        "f" => 2.5 * surface.splines.get("f").unwrap().jet(s)[order],
                        _ => 1.0 * surface.splines.get(function).unwrap().jet(s)[order],
                    };
                    assert_eq!(
                        v[slot].to_bits(),
                        want.to_bits(),
                        "{end}: {function} derivative {order} at s = {s}: {} against {want}",
                        v[slot]
                    );
                }
            }
        }
    }
}
