//! Writing a changed model config back into the text it was read from: the numbers that
//! changed are replaced in place (toml_edit), so comments, key order, alignment and every
//! untouched value stay as the author wrote them.

use crate::surface::config::{ConfigError, ModelConfig};

/// `text` (the config `from` was parsed from, named `file` in messages) with the values of
/// `to` wherever they differ from `from`: `[orientation] tilt`, `[flaring] scale`, the
/// ellipse's `a` and `b`, every `[parameters]` table value, `[ribs]` height and wavenumber and
/// the `[constants]`. A table or key the text lacks is added. Other differences (a new table,
/// a changed length, the model, the dynamics) are refused, and the result is parsed back and
/// compared with `to`, so what is written is exactly `to`.
pub fn rewrite_config(
    text: &str,
    file: &str,
    from: &ModelConfig,
    to: &ModelConfig,
) -> Result<String, ConfigError> {
    let refuse = |key: &str, message: &str| ConfigError::Missing {
        file: file.to_string(),
        key: key.to_string(),
        message: message.to_string(),
    };
    let mut doc: toml_edit::DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| ConfigError::Syntax {
                file: file.to_string(),
                message: e.to_string().trim_end().to_string(),
            })?;
    let mut set = |table: &str, key: &str, old: f64, new: f64| {
        if old.to_bits() == new.to_bits() {
            return;
        }
        let item = &mut doc[table];
        if item.is_none() {
            *item = toml_edit::table();
        }
        match item.get_mut(key).and_then(|i| i.as_value_mut()) {
            Some(value) => {
                let decor = value.decor().clone();
                *value = toml_edit::Value::from(new);
                *value.decor_mut() = decor;
            }
            None => item[key] = toml_edit::value(new),
        }
    };
    set(
        "orientation",
        "tilt",
        from.orientation.tilt,
        to.orientation.tilt,
    );
    set("flaring", "scale", from.flaring.scale, to.flaring.scale);
    for (key, old, new) in [
        ("a", from.base_curve.a, to.base_curve.a),
        ("b", from.base_curve.b, to.base_curve.b),
    ] {
        match (old, new) {
            (Some(old), Some(new)) => set("base_curve", key, old, new),
            (None, None) => {}
            _ => {
                return Err(refuse(
                    &format!("base_curve.{key}"),
                    "cannot add or remove it",
                ))
            }
        }
    }
    match (&from.ribs, &to.ribs) {
        (Some(old), Some(new)) => {
            set("ribs", "height", old.height, new.height);
            set("ribs", "wavenumber", old.wavenumber, new.wavenumber);
        }
        (None, None) => {}
        _ => return Err(refuse("ribs", "cannot add or remove the [ribs] table")),
    }
    for (name, new) in &to.constants {
        let old = from.constants.get(name).copied().unwrap_or(f64::NAN);
        set("constants", name, old, *new);
    }
    for (name, new) in &to.parameters.tables {
        let old = from.parameters.tables.get(name);
        if old.map(Vec::len) != Some(new.len()) {
            return Err(refuse(
                &format!("parameters.{name}"),
                "cannot add a table or change its length",
            ));
        }
        let old = old.expect("checked");
        let array = doc["parameters"]
            .get_mut(name.as_str())
            .and_then(|i| i.as_array_mut())
            .ok_or_else(|| refuse(&format!("parameters.{name}"), "not an array in the text"))?;
        for (i, (a, b)) in old.iter().zip(new).enumerate() {
            if a.to_bits() != b.to_bits() {
                array.replace(i, *b);
            }
        }
    }
    let written = doc.to_string();
    let back: ModelConfig = toml::from_str(&written).map_err(|e| ConfigError::Syntax {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    if &back != to {
        return Err(refuse(
            "config",
            "the changed config differs from the original in more than the values that can be \
             rewritten in place (tilt, flaring scale, ellipse axes, parameter tables, ribs, \
             constants)",
        ));
    }
    Ok(written)
}
