//! `rewrite_config`: changed values written into the original text, everything else kept.

use peristome_runtime::{rewrite_config, ModelConfig};

const TEXT: &str = r#"# A comment that must survive.
name = "edit"

[base_curve]
kind = "ellipse"
a = 1.0
b = 1.5   # semi-axis along y

[parameters]
s      = [0.0, 1.5707963267948966, 3.141592653589793]
r0     = [0.10, 0.12, 0.10]   # tube radius
f      = [0.0, 0.3, 0.1]
h2     = [0.0, 0.0, 0.0]
varphi = [0.0, 0.0, 0.0]
Theta  = [0.0, 0.0, 0.0]
theta1 = [-1.3, -1.3, -1.3]
theta2 = [2.4, 2.6, 2.4]
"#;

#[test]
fn changed_values_are_replaced_in_place_and_missing_keys_added() {
    let from = ModelConfig::parse(TEXT, "edit.toml").unwrap();
    let mut to = from.clone();
    to.parameters.tables.get_mut("r0").unwrap()[1] = 0.15;
    to.base_curve.b = Some(1.75);
    to.orientation.tilt = 0.6; // absent from the text: [orientation] is added
    let text = rewrite_config(TEXT, "edit.toml", &from, &to).unwrap();
    assert_eq!(ModelConfig::parse(&text, "edit.toml").unwrap(), to);
    assert!(text.contains("# A comment that must survive."));
    assert!(
        text.contains("r0     = [0.10, 0.15, 0.10]   # tube radius"),
        "{text}"
    );
    assert!(text.contains("b = 1.75   # semi-axis along y"), "{text}");
    assert!(text.contains("f      = [0.0, 0.3, 0.1]"));
    assert!(text.contains("[orientation]\ntilt = 0.6"), "{text}");
    // Unchanged: the same bytes.
    assert_eq!(
        rewrite_config(TEXT, "edit.toml", &from, &from).unwrap(),
        TEXT
    );
}

#[test]
fn changes_it_cannot_write_in_place_are_refused() {
    let from = ModelConfig::parse(TEXT, "edit.toml").unwrap();
    let mut longer = from.clone();
    longer.parameters.tables.get_mut("r0").unwrap().push(0.1);
    let e = rewrite_config(TEXT, "edit.toml", &from, &longer).unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
    let mut other = from.clone();
    other.dynamics.rtol = 1e-8;
    let e = rewrite_config(TEXT, "edit.toml", &from, &other).unwrap_err();
    assert!(e.to_string().contains("differs"), "{e}");
}
