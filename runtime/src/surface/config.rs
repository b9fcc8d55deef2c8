//! Model configs: the TOML file that gives a surface its numbers (base curve, tilt, parameter
//! tables at knots, ribs, flaring, dynamics settings). Unknown keys are rejected.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::surface::curve::BaseCurve;
use crate::surface::quintic::{Parity, QuinticSpline};
use crate::surface::spline::{EndCondition, Spline, SplineError};

/// A model config as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    pub name: String,
    /// The surface model, by the stem of its file in `models/` (default `peristome`).
    #[serde(default = "default_model")]
    pub model: String,
    pub base_curve: BaseCurveConfig,
    #[serde(default)]
    pub orientation: Orientation,
    pub parameters: Parameters,
    pub ribs: Option<Ribs>,
    #[serde(default)]
    pub flaring: Flaring,
    #[serde(default)]
    pub dynamics: Dynamics,
    /// `[constants]`: the model's scalars that have no table of their own.
    #[serde(default)]
    pub constants: BTreeMap<String, f64>,
}

/// A config parsed once: the values, the warnings of a usable but doubtful config, and the
/// positions of its keys, which later checks (against the model) use for their messages.
#[derive(Clone, Debug)]
pub struct ParsedConfig {
    pub config: ModelConfig,
    pub warnings: Vec<String>,
    file: String,
    locator: crate::surface::validate::Locator,
}

impl ParsedConfig {
    /// Parses `text` (named `file` in messages) with the positions of its keys, and validates
    /// it.
    pub fn parse(text: &str, file: &str) -> Result<ParsedConfig, ConfigError> {
        let syntax = |message: String| ConfigError::Syntax {
            file: file.to_string(),
            message: message.trim_end().to_string(),
        };
        let document = toml_edit::ImDocument::parse(text.to_string())
            .map_err(|e| syntax(toml_edit::de::Error::from(e).to_string()))?;
        // Before serde, whose message for a table that is not a list names neither the key
        // nor its line (every other key of [parameters] is one).
        crate::surface::validate::parameter_tables_are_lists(&document, file)?;
        let config: ModelConfig =
            serde::Deserialize::deserialize(toml_edit::de::Deserializer::from(document.clone()))
                .map_err(|e| syntax(e.to_string()))?;
        let locator = crate::surface::validate::Locator::of(document);
        let warnings = crate::surface::validate::validate_at(&config, &locator, file)?;
        Ok(ParsedConfig {
            config,
            warnings,
            file: file.to_string(),
            locator,
        })
    }

    /// Checks that the config supplies exactly what `model` declares (see
    /// [`crate::check_against_model`]), with positions from this parse.
    pub fn check_against_model(&self, model: &crate::Interface) -> Result<(), ConfigError> {
        crate::surface::inputs::check_with(&self.config, &self.locator, &self.file, model)
    }

    /// Validates `config`, this config changed in memory (a fit's candidate), with the
    /// positions of this text for its messages, without parsing the text again.
    pub fn validate(&self, config: &ModelConfig) -> Result<Vec<String>, ConfigError> {
        crate::surface::validate::validate_at(config, &self.locator, &self.file)
    }

    /// The 1-based line and column of `table.key` (of `table` when `key` is `None`).
    pub fn position(&self, table: &str, key: Option<&str>) -> (usize, usize) {
        self.locator.position(table, key)
    }
}

/// The model a config without a `model` key selects.
pub const DEFAULT_MODEL: &str = "peristome";

fn default_model() -> String {
    DEFAULT_MODEL.to_string()
}

/// `[base_curve]`. (A plain struct rather than a tagged enum, so that errors point at the key.)
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BaseCurveConfig {
    pub kind: CurveKind,
    /// Ellipse: the semi-axis along x.
    pub a: Option<f64>,
    /// Ellipse: the semi-axis along y.
    pub b: Option<f64>,
    /// Points: the curve parameter at each point (its first and last values are the ends s1
    /// and sn, as for the parameter knots).
    pub s: Option<Vec<f64>>,
    /// Points: x at each point (0 at both ends, which lie on the symmetry plane).
    pub x: Option<Vec<f64>>,
    /// Points: y at each point.
    pub y: Option<Vec<f64>>,
}

/// The shape of the base curve.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CurveKind {
    /// x = a sin(s), y = -b cos(s).
    Ellipse,
    /// A quintic spline (four continuous derivatives) through the points (s, x, y).
    Points,
}

/// `[orientation]`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Orientation {
    /// phi: the tilt about the x axis, radians.
    #[serde(default)]
    pub tilt: f64,
}

/// `[parameters]`: the knots `s` and, for every function of s the model declares (beside the
/// base curve), its values at the knots, splined in s. `theta1` and `theta2` are the edges.
/// (Which tables belong is checked against the model: see [`crate::check_against_model`].)
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Parameters {
    pub s: Vec<f64>,
    #[serde(default)]
    pub end_condition: EndCondition,
    /// The value tables by name, such as `r0` or `Theta`.
    #[serde(flatten)]
    pub tables: BTreeMap<String, Vec<f64>>,
}

impl Parameters {
    /// The table `name`, if the config has one.
    pub fn table(&self, name: &str) -> Option<&[f64]> {
        self.tables.get(name).map(Vec::as_slice)
    }
}

/// `[ribs]`: rho = r0 e^(f theta) + height cos(wavenumber lambda)^sharpness.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ribs {
    pub height: f64,
    pub wavenumber: f64,
    pub sharpness: u32,
}

/// `[flaring]`: the flaring function is scaled, f -> scale f.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Flaring {
    #[serde(default = "one")]
    pub scale: f64,
}

impl Default for Flaring {
    fn default() -> Flaring {
        Flaring { scale: 1.0 }
    }
}

/// `[dynamics]`: settings of the point-mass model.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Dynamics {
    /// g, dimensionless (it only sets the time scale).
    #[serde(default = "one")]
    pub gravity: f64,
    /// Dry-friction coefficient mu for stability maps.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Relative tolerance of the integrator.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Time after which a trajectory counts as retained.
    #[serde(default = "default_t_max")]
    pub t_max: f64,
    /// Reflections at the symmetry plane after which a trajectory counts as retained.
    #[serde(default = "default_max_reflections")]
    pub max_reflections: u32,
    /// Accepted integrator steps after which a trajectory counts as failed.
    #[serde(default = "default_max_steps")]
    pub max_steps: u32,
}

impl Default for Dynamics {
    fn default() -> Dynamics {
        Dynamics {
            gravity: 1.0,
            friction: default_friction(),
            rtol: default_rtol(),
            atol: default_atol(),
            t_max: default_t_max(),
            max_reflections: default_max_reflections(),
            max_steps: default_max_steps(),
        }
    }
}

fn one() -> f64 {
    1.0
}
fn default_atol() -> f64 {
    1e-12
}
fn default_max_reflections() -> u32 {
    1000
}
fn default_max_steps() -> u32 {
    1_000_000
}
fn default_friction() -> f64 {
    0.5
}
fn default_rtol() -> f64 {
    1e-10
}
fn default_t_max() -> f64 {
    200.0
}

/// A config that could not be read or used; the message names the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{file}: cannot read: {reason}")]
    Read {
        file: String,
        reason: std::io::Error,
    },
    /// toml's message gives the line, the column and the key.
    #[error("{file}: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: [base_curve] {key}: {reason}")]
    BaseCurve {
        file: String,
        key: &'static str,
        reason: String,
    },
    /// A value that parses but cannot be used, at `line`:`column` of the file.
    #[error("{file}:{line}:{column}: {key}: {message}")]
    Invalid {
        file: String,
        line: usize,
        column: usize,
        key: String,
        message: String,
    },
    /// A key the config lacks.
    #[error("{file}: {key}: missing: {message}")]
    Missing {
        file: String,
        key: String,
        message: String,
    },
    #[error("{file}: [parameters] {key}: {reason}")]
    Table {
        file: String,
        key: String,
        reason: SplineError,
    },
}

/// The edges of the surface in theta: tables every config has, whatever the model.
pub const EDGES: [&str; 2] = ["theta1", "theta2"];

impl CurveKind {
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Ellipse => "ellipse",
            CurveKind::Points => "points",
        }
    }
}

impl ModelConfig {
    /// Parses and validates config text; `file` names it in messages. Warnings are dropped:
    /// see [`ModelConfig::parse_with_warnings`].
    pub fn parse(text: &str, file: &str) -> Result<ModelConfig, ConfigError> {
        Self::parse_with_warnings(text, file).map(|(config, _)| config)
    }

    /// Parses and validates config text, with the warnings of a usable but doubtful config.
    pub fn parse_with_warnings(
        text: &str,
        file: &str,
    ) -> Result<(ModelConfig, Vec<String>), ConfigError> {
        let parsed = ParsedConfig::parse(text, file)?;
        Ok((parsed.config, parsed.warnings))
    }

    /// Reads and parses a config file.
    pub fn load(path: &Path) -> Result<ModelConfig, ConfigError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|reason| ConfigError::Read {
            file: file.clone(),
            reason,
        })?;
        ModelConfig::parse(&text, &file)
    }

    /// The base curve; `file` names the config in errors.
    pub fn base_curve(&self, file: &str) -> Result<BaseCurve, ConfigError> {
        let c = &self.base_curve;
        let error = |key: &'static str, reason: String| ConfigError::BaseCurve {
            file: file.to_string(),
            key,
            reason,
        };
        let absent = |key: &'static str, present: bool| {
            if present {
                Err(error(
                    key,
                    format!("does not belong to kind = \"{}\"", c.kind.name()),
                ))
            } else {
                Ok(())
            }
        };
        match c.kind {
            CurveKind::Ellipse => {
                absent("s", c.s.is_some())?;
                absent("x", c.x.is_some())?;
                absent("y", c.y.is_some())?;
                let a =
                    c.a.ok_or_else(|| error("a", "missing: the semi-axis along x".into()))?;
                let b =
                    c.b.ok_or_else(|| error("b", "missing: the semi-axis along y".into()))?;
                for (key, v) in [("a", a), ("b", b)] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(error(key, format!("must be a positive number, got {v}")));
                    }
                }
                Ok(BaseCurve::Ellipse { a, b })
            }
            CurveKind::Points => {
                absent("a", c.a.is_some())?;
                absent("b", c.b.is_some())?;
                let table = |key: &'static str, v: &Option<Vec<f64>>| {
                    v.clone()
                        .ok_or_else(|| error(key, "missing: one value per point".into()))
                };
                let (s, x, y) = (table("s", &c.s)?, table("x", &c.x)?, table("y", &c.y)?);
                let spline = |key: &'static str, values: &[f64], parity| {
                    QuinticSpline::new(&s, values, parity).map_err(|e| error(key, e.to_string()))
                };
                let x = spline("x", &x, Parity::Odd)?;
                let y = spline("y", &y, Parity::Even)?;
                let knots = &self.parameters.s;
                let (first, last) = (knots[0], knots[knots.len() - 1]);
                if s[0] != first || s[s.len() - 1] != last {
                    return Err(error(
                        "s",
                        format!(
                            "must run from the first to the last parameter knot ({first} to \
                             {last}), got {} to {}",
                            s[0],
                            s[s.len() - 1]
                        ),
                    ));
                }
                Ok(BaseCurve::Points(Box::new((x, y))))
            }
        }
    }

    /// The splines of every `[parameters]` table, by name.
    pub fn splines(&self, file: &str) -> Result<NamedSplines, ConfigError> {
        let p = &self.parameters;
        let mut names = Vec::with_capacity(p.tables.len());
        let mut splines = Vec::with_capacity(p.tables.len());
        for (key, values) in &p.tables {
            let spline = Spline::new(&p.s, values, p.end_condition).map_err(|reason| {
                ConfigError::Table {
                    file: file.to_string(),
                    key: key.clone(),
                    reason,
                }
            })?;
            names.push(key.clone());
            splines.push(spline);
        }
        let position = |edge: &str| {
            names
                .iter()
                .position(|n| n == edge)
                .ok_or_else(|| ConfigError::Missing {
                    file: file.to_string(),
                    key: format!("parameters.{edge}"),
                    message: "every config needs the edges theta1 and theta2 (one value per knot)"
                        .to_string(),
                })
        };
        let edges = [position(EDGES[0])?, position(EDGES[1])?];
        Ok(NamedSplines {
            names,
            splines,
            edges,
        })
    }
}

/// The splines of a config's `[parameters]` tables, found by name; the edges theta1 and
/// theta2 are always among them.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedSplines {
    names: Vec<String>,
    splines: Vec<Spline>,
    edges: [usize; 2],
}

impl NamedSplines {
    /// The spline of the table `name`.
    pub fn get(&self, name: &str) -> Option<&Spline> {
        self.index(name).map(|i| &self.splines[i])
    }

    /// The position of `name` among [`NamedSplines::all`].
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Every spline with its name, in name order.
    pub fn all(&self) -> impl Iterator<Item = (&str, &Spline)> {
        self.names.iter().map(String::as_str).zip(&self.splines)
    }

    /// The number of tables.
    pub fn len(&self) -> usize {
        self.splines.len()
    }

    /// True when there is no table (never, since the edges are always there).
    pub fn is_empty(&self) -> bool {
        self.splines.is_empty()
    }

    /// The spline at `index` (see [`NamedSplines::index`]).
    pub fn at(&self, index: usize) -> &Spline {
        &self.splines[index]
    }

    /// The inside edge theta1 (where the mass falls in).
    pub fn theta1(&self) -> &Spline {
        &self.splines[self.edges[0]]
    }

    /// The outside edge theta2 (where the mass falls out).
    pub fn theta2(&self) -> &Spline {
        &self.splines[self.edges[1]]
    }

    /// (theta1, theta2) at `s`.
    pub fn edges(&self, s: f64) -> (f64, f64) {
        (self.theta1().value(s), self.theta2().value(s))
    }
}
