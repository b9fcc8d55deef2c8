//! Model configs: the TOML file that gives a surface its numbers (base curve, tilt, parameter
//! tables at knots, ribs, flaring, dynamics settings). Unknown keys are rejected.

use std::path::Path;

use serde::Deserialize;

use crate::curve::BaseCurve;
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
    /// Semi-axis along x.
    pub a: f64,
    /// Semi-axis along y.
    pub b: f64,
}

/// The shape of the base curve.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CurveKind {
    /// x = a sin(s), y = -b cos(s).
    Ellipse,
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
    #[error("{file}: [parameters] {key}: {reason}")]
    Table {
        file: String,
        key: &'static str,
        reason: SplineError,
    },
}

/// The parameter splines of a config, in the order `h2 r0 f varphi Theta theta1 theta2`.
pub const PARAMETER_NAMES: [&str; 7] = ["h2", "r0", "f", "varphi", "Theta", "theta1", "theta2"];

impl ModelConfig {
    /// Parses config text; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<ModelConfig, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Syntax {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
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

    /// The base curve.
    pub fn base_curve(&self) -> BaseCurve {
        let BaseCurveConfig { kind, a, b } = self.base_curve;
        match kind {
            CurveKind::Ellipse => BaseCurve::Ellipse { a, b },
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
