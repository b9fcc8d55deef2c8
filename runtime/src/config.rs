//! Model configs: the TOML file that gives a surface its numbers (base curve, tilt, parameter
//! tables at knots, ribs, flaring, dynamics settings). Unknown keys are rejected.

use std::path::Path;

use serde::Deserialize;

use crate::curve::BaseCurve;
use crate::quintic::{Parity, QuinticSpline};
use crate::spline::{EndCondition, Spline, SplineError};

/// A model config as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    pub name: String,
    pub base_curve: BaseCurveConfig,
    #[serde(default)]
    pub orientation: Orientation,
    pub parameters: Parameters,
    pub ribs: Option<Ribs>,
    #[serde(default)]
    pub flaring: Flaring,
    #[serde(default)]
    pub dynamics: Dynamics,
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

/// `[parameters]`: the cross-section parameters at the knots `s`, splined in s.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    pub s: Vec<f64>,
    pub h2: Vec<f64>,
    pub r0: Vec<f64>,
    pub f: Vec<f64>,
    pub varphi: Vec<f64>,
    #[serde(rename = "Theta")]
    pub theta_rot: Vec<f64>,
    pub theta1: Vec<f64>,
    pub theta2: Vec<f64>,
    #[serde(default)]
    pub end_condition: EndCondition,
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
    #[error("{file}: [parameters] {key}: {reason}")]
    Table {
        file: String,
        key: &'static str,
        reason: SplineError,
    },
}

/// The parameter splines of a config, in the order `h2 r0 f varphi Theta theta1 theta2`.
pub const PARAMETER_NAMES: [&str; 7] = ["h2", "r0", "f", "varphi", "Theta", "theta1", "theta2"];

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
        let config: ModelConfig = toml::from_str(text).map_err(|e| ConfigError::Syntax {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let warnings = crate::validate::validate(&config, text, file)?;
        Ok((config, warnings))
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

    /// The seven parameter splines, in [`PARAMETER_NAMES`] order.
    pub fn splines(&self, file: &str) -> Result<[Spline; 7], ConfigError> {
        let p = &self.parameters;
        let tables = [
            &p.h2,
            &p.r0,
            &p.f,
            &p.varphi,
            &p.theta_rot,
            &p.theta1,
            &p.theta2,
        ];
        let mut out = Vec::with_capacity(7);
        for (key, values) in PARAMETER_NAMES.iter().zip(tables) {
            let spline = Spline::new(&p.s, values, p.end_condition).map_err(|reason| {
                ConfigError::Table {
                    file: file.to_string(),
                    key,
                    reason,
                }
            })?;
            out.push(spline);
        }
        Ok(out.try_into().expect("seven tables"))
    }
}
