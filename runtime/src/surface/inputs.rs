//! Where a model's inputs come from in a config, and the check that a config supplies exactly
//! what the selected model declares.
//!
//! Names with a fixed home keep it: the base curve `x`, `y` from `[base_curve]`, `phi` from
//! `[orientation] tilt`, `eps`, `omega`, `m` from `[ribs]`, `g` from `[dynamics] gravity`, and
//! `[flaring] scale` multiplies `f`. Every other function of s is a `[parameters]` table (with
//! the edges `theta1`, `theta2`, which every config has); every other scalar is a `[constants]`
//! entry.

use crate::surface::config::{ConfigError, ModelConfig, EDGES};
use crate::surface::kernel::Interface;
use crate::surface::validate::Locator;

/// The functions of s that come from `[base_curve]`.
pub const BASE_CURVE: [&str; 2] = ["x", "y"];

/// The rib constants (height, wavenumber, sharpness) that come from `[ribs]`.
pub const RIB_CONSTANTS: [&str; 3] = ["eps", "omega", "m"];

/// The function that `[flaring] scale` multiplies.
pub const FLARING: &str = "f";

/// Where a scalar with a fixed home comes from, for messages.
fn fixed_home(name: &str) -> Option<&'static str> {
    match name {
        "phi" => Some("[orientation] tilt"),
        "g" => Some("[dynamics] gravity"),
        "eps" => Some("[ribs] height"),
        "omega" => Some("[ribs] wavenumber"),
        "m" => Some("[ribs] sharpness"),
        _ => None,
    }
}

/// The value of the scalar `name` in `config`, once it has passed [`check_against_model`].
pub fn constant_value(config: &ModelConfig, name: &str) -> Option<f64> {
    let ribs = config.ribs.as_ref();
    match name {
        "phi" => Some(config.orientation.tilt),
        "g" => Some(config.dynamics.gravity),
        "eps" => Some(ribs.map_or(0.0, |r| r.height)),
        "omega" => Some(ribs.map_or(0.0, |r| r.wavenumber)),
        "m" => Some(ribs.map_or(1.0, |r| f64::from(r.sharpness))),
        _ => config.constants.get(name).copied(),
    }
}

/// The `[parameters]` tables a config for `model` has: its functions of s beside the base
/// curve, and the edges.
pub fn parameter_tables(model: &Interface) -> Vec<&'static str> {
    let mut tables: Vec<&'static str> = model
        .functions
        .iter()
        .copied()
        .filter(|f| !BASE_CURVE.contains(f))
        .collect();
    for edge in EDGES {
        if !tables.contains(&edge) {
            tables.push(edge);
        }
    }
    tables
}

/// The `[constants]` entries a config for `model` has: its scalars without a fixed home.
pub fn constant_names(model: &Interface) -> Vec<&'static str> {
    model
        .constants
        .iter()
        .map(|c| c.name)
        .filter(|name| fixed_home(name).is_none())
        .collect()
}

/// What `model` declares, for messages: its tables and constants.
pub fn describe(model: &Interface) -> String {
    let list = |names: Vec<&str>| {
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    format!(
        "model `{}` reads [parameters] {} and [constants] {}{}",
        model.name,
        list(parameter_tables(model)),
        list(constant_names(model)),
        if model.has_ribs() {
            ", and has [ribs]"
        } else {
            ", and has no [ribs]"
        }
    )
}

/// Checks that `config` (parsed from `text`, named `file`) supplies every input of `model`
/// and nothing it does not declare; each error names `file:line:column`, the key, and lists
/// what the model declares.
pub fn check_against_model(
    config: &ModelConfig,
    text: &str,
    file: &str,
    model: &Interface,
) -> Result<(), ConfigError> {
    check_with(config, &Locator::new(text), file, model)
}

/// [`check_against_model`] with the positions of the parsed text.
pub(crate) fn check_with(
    config: &ModelConfig,
    locator: &Locator,
    file: &str,
    model: &Interface,
) -> Result<(), ConfigError> {
    let tables = parameter_tables(model);
    let error = |table: &str, key: Option<&str>, message: String| {
        let (line, column) = locator.position(table, key);
        ConfigError::Invalid {
            file: file.to_string(),
            line,
            column,
            key: key.map_or(table.to_string(), |k| format!("{table}.{k}")),
            message: format!("{message}; {}", describe(model)),
        }
    };
    for name in config.parameters.tables.keys() {
        if !tables.contains(&name.as_str()) {
            let why = if BASE_CURVE.contains(&name.as_str()) {
                format!("`{name}` is the base curve, set in [base_curve]")
            } else {
                format!("model `{}` declares no function `{name}`", model.name)
            };
            return Err(error("parameters", Some(name), why));
        }
    }
    for name in &tables {
        if !config.parameters.tables.contains_key(*name) {
            return Err(error(
                "parameters",
                None,
                format!("missing the table `{name}` (one value per knot)"),
            ));
        }
    }
    for (name, value) in &config.constants {
        if let Some(home) = fixed_home(name) {
            return Err(error(
                "constants",
                Some(name),
                format!("`{name}` is set by {home}, not in [constants]"),
            ));
        }
        let Some(declared) = model.constant(name) else {
            return Err(error(
                "constants",
                Some(name),
                format!("model `{}` declares no scalar `{name}`", model.name),
            ));
        };
        if !value.is_finite() {
            return Err(error(
                "constants",
                Some(name),
                format!("must be a finite number, got {value}"),
            ));
        }
        if declared.integer && value.fract() != 0.0 {
            return Err(error(
                "constants",
                Some(name),
                format!("`{name}` is declared a whole number, got {value}"),
            ));
        }
    }
    for name in constant_names(model) {
        if !config.constants.contains_key(name) {
            return Err(error(
                "constants",
                None,
                format!("missing the scalar `{name}`"),
            ));
        }
    }
    if config.ribs.is_some() && !model.has_ribs() {
        return Err(error(
            "ribs",
            None,
            format!(
                "model `{}` has no ribs (it does not declare eps, omega and m)",
                model.name
            ),
        ));
    }
    if config.flaring.scale != 1.0 && !model.declares_function(FLARING) {
        return Err(error(
            "flaring",
            Some("scale"),
            format!(
                "[flaring] scale multiplies the function `f`, which model `{}` does not declare",
                model.name
            ),
        ));
    }
    Ok(())
}
