//! The page's edits to a config's text: a number set at a dotted key, a knot inserted or
//! removed. Applied with toml_edit, so comments, key order and alignment stay as written; what
//! comes out is checked like a file by the caller (`Loaded::from_text`).

use serde::Deserialize;
use toml_edit::{DocumentMut, Item, Value};

/// One edit, as the page sends it (`{"op": "set", "key": "parameters.r0.2", "value": 0.12}`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "op", rename_all = "snake_case", deny_unknown_fields)]
pub enum Edit {
    /// A number at `table.key` (`orientation.tilt`, `flaring.scale`, `base_curve.a`,
    /// `ribs.height`, `ribs.wavenumber`, `ribs.sharpness`, `constants.NAME`,
    /// `dynamics.friction`) or a table value at `parameters.NAME.INDEX` (`NAME` may be `s`,
    /// the knots).
    Set { key: String, value: f64 },
    /// A knot halfway between knots `after` and `after + 1`; every table gets the mean of
    /// its two neighbouring values there.
    InsertKnot { after: usize },
    /// Knot `index` and every table's value at it removed.
    RemoveKnot { index: usize },
}

/// The tables of fixed keys that a `set` may change.
const SCALAR_KEYS: &[(&str, &str)] = &[
    ("orientation", "tilt"),
    ("flaring", "scale"),
    ("base_curve", "a"),
    ("base_curve", "b"),
    ("ribs", "height"),
    ("ribs", "wavenumber"),
    ("ribs", "sharpness"),
    ("dynamics", "friction"),
];

/// `text` with `edits` applied in order; an error names the edit and what was expected.
pub fn apply_edits(text: &str, edits: &[Edit]) -> Result<String, String> {
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| format!("the config is not TOML: {e}"))?;
    for (n, edit) in edits.iter().enumerate() {
        apply(&mut doc, edit).map_err(|e| format!("edit {}: {e}", n + 1))?;
    }
    Ok(doc.to_string())
}

fn apply(doc: &mut DocumentMut, edit: &Edit) -> Result<(), String> {
    match edit {
        Edit::Set { key, value } => set(doc, key, *value),
        Edit::InsertKnot { after } => insert_knot(doc, *after),
        Edit::RemoveKnot { index } => remove_knot(doc, *index),
    }
}

/// Replaces `slot` by `new`, keeping the comments and spacing around the old value.
fn replace_keeping_decor(slot: &mut Value, new: Value) {
    let decor = slot.decor().clone();
    *slot = new;
    *slot.decor_mut() = decor;
}

fn set(doc: &mut DocumentMut, key: &str, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("`{key}` wants a finite number"));
    }
    let parts: Vec<&str> = key.split('.').collect();
    match parts.as_slice() {
        ["parameters", name, index] => {
            let index: usize = index
                .parse()
                .map_err(|_| format!("`{key}`: `{index}` is not a knot index"))?;
            let array = doc["parameters"]
                .get_mut(name)
                .and_then(Item::as_array_mut)
                .ok_or_else(|| format!("`parameters.{name}` is not a table of the config"))?;
            let len = array.len();
            let slot = array
                .get_mut(index)
                .ok_or_else(|| format!("`{key}`: parameters.{name} has {len} values"))?;
            replace_keeping_decor(slot, Value::from(value));
            Ok(())
        }
        [table, name] if *table == "constants" || SCALAR_KEYS.contains(&(*table, *name)) => {
            let new = if *name == "sharpness" {
                if value < 0.0 || value.fract() != 0.0 || value > f64::from(u32::MAX) {
                    return Err(format!("`{key}` wants a whole number >= 0, got {value}"));
                }
                Value::from(value as i64)
            } else {
                Value::from(value)
            };
            let item = &mut doc[*table];
            if item.is_none() {
                *item = toml_edit::table();
            }
            let item = item
                .as_table_like_mut()
                .ok_or_else(|| format!("`{table}` is not a table in the config"))?;
            match item.get_mut(name).and_then(Item::as_value_mut) {
                Some(slot) => replace_keeping_decor(slot, new),
                None => {
                    item.insert(name, Item::Value(new));
                }
            }
            Ok(())
        }
        _ => Err(format!(
            "`{key}` is not a key the tuner sets (parameters.NAME.INDEX, constants.NAME, or one \
             of {})",
            SCALAR_KEYS
                .iter()
                .map(|(t, k)| format!("{t}.{k}"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

/// The `[parameters]` arrays as (name, numbers), the knots `s` first.
fn tables(doc: &DocumentMut) -> Result<Vec<(String, Vec<f64>)>, String> {
    let table = doc
        .get("parameters")
        .and_then(Item::as_table_like)
        .ok_or("the config has no [parameters] table")?;
    let mut out = Vec::new();
    for (name, item) in table.iter() {
        if let Some(array) = item.as_array() {
            let numbers = array
                .iter()
                .map(|v| {
                    v.as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| {
                            format!("parameters.{name} holds a value that is not a number")
                        })
                })
                .collect::<Result<Vec<f64>, String>>()?;
            out.push((name.to_string(), numbers));
        }
    }
    out.sort_by_key(|(name, _)| name != "s");
    if out.first().map(|(n, _)| n.as_str()) != Some("s") {
        return Err("the config has no knots `parameters.s`".into());
    }
    Ok(out)
}

fn insert_knot(doc: &mut DocumentMut, after: usize) -> Result<(), String> {
    let tables = tables(doc)?;
    let n = tables[0].1.len();
    if after + 1 >= n {
        return Err(format!(
            "a knot goes between two knots: `after` must be below {}, got {after}",
            n.saturating_sub(1)
        ));
    }
    for (name, numbers) in &tables {
        if numbers.len() != n {
            continue; // left for validation to name
        }
        let mean = 0.5 * (numbers[after] + numbers[after + 1]);
        let array = doc["parameters"][name.as_str()]
            .as_array_mut()
            .expect("an array, read above");
        array.insert(after + 1, mean);
    }
    Ok(())
}

fn remove_knot(doc: &mut DocumentMut, index: usize) -> Result<(), String> {
    let tables = tables(doc)?;
    let n = tables[0].1.len();
    if n <= 2 {
        return Err(format!(
            "a spline needs two knots at least; the config has {n}"
        ));
    }
    if index >= n {
        return Err(format!("there are {n} knots; no knot {index}"));
    }
    for (name, numbers) in &tables {
        if numbers.len() == n {
            let array = doc["parameters"][name.as_str()]
                .as_array_mut()
                .expect("an array, read above");
            let removed = array.remove(index);
            // The first value's spacing goes to the value that is now first.
            if index == 0 {
                if let Some(first) = array.get_mut(0) {
                    *first.decor_mut() = removed.decor().clone();
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"t\"\n[orientation]\ntilt = 0.5   # phi\n\n[parameters]\n\
                        s  = [0.0, 1.0, 2.0]\nr0 = [0.1, 0.2, 0.4]  # radius\n";

    #[test]
    fn set_keeps_comments_and_changes_only_the_value() {
        let out = apply_edits(
            TEXT,
            &[
                Edit::Set {
                    key: "orientation.tilt".into(),
                    value: 0.75,
                },
                Edit::Set {
                    key: "parameters.r0.1".into(),
                    value: 0.25,
                },
            ],
        )
        .unwrap();
        assert_eq!(
            out,
            TEXT.replace("tilt = 0.5 ", "tilt = 0.75 ")
                .replace("0.2, 0.4", "0.25, 0.4")
        );
    }

    #[test]
    fn knots_are_inserted_with_means_and_removed() {
        let out = apply_edits(TEXT, &[Edit::InsertKnot { after: 1 }]).unwrap();
        assert!(out.contains("s  = [0.0, 1.0, 1.5, 2.0]"), "{out}");
        assert!(
            out.contains("r0 = [0.1, 0.2, 0.30000000000000004, 0.4]  # radius"),
            "{out}"
        );
        let back = apply_edits(&out, &[Edit::RemoveKnot { index: 2 }]).unwrap();
        assert_eq!(back, TEXT);
        let first = apply_edits(TEXT, &[Edit::RemoveKnot { index: 0 }]).unwrap();
        assert!(
            first.contains("s  = [1.0, 2.0]\nr0 = [0.2, 0.4]  # radius"),
            "{first}"
        );
    }

    #[test]
    fn bad_edits_are_named() {
        let e = apply_edits(
            TEXT,
            &[Edit::Set {
                key: "model".into(),
                value: 1.0,
            }],
        )
        .unwrap_err();
        assert!(e.starts_with("edit 1: `model` is not a key"), "{e}");
        let e = apply_edits(TEXT, &[Edit::RemoveKnot { index: 3 }]).unwrap_err();
        assert_eq!(e, "edit 1: there are 3 knots; no knot 3");
        let e = apply_edits(
            TEXT,
            &[Edit::Set {
                key: "parameters.r0.7".into(),
                value: 1.0,
            }],
        )
        .unwrap_err();
        assert_eq!(e, "edit 1: `parameters.r0.7`: parameters.r0 has 3 values");
        let e = apply_edits(
            TEXT,
            &[Edit::Set {
                key: "ribs.sharpness".into(),
                value: 2.5,
            }],
        )
        .unwrap_err();
        assert!(e.contains("whole number"), "{e}");
    }
}
