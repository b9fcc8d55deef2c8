//! Energetics of a peristome (SI eq. 18 and section 2D): the net gain dE = c_g A_in^beta_g -
//! c_c A^beta_c of a surface with area A and capture area A_in, and the shape of dE along a
//! study (falls, rises, an interior maximum or minimum).

use serde::Serialize;

/// The exponent sets of the reference's Fig. S5.
pub const BETAS: [f64; 3] = [0.2, 1.0, 2.5];

/// The gain coefficients c_g studied (c_c = 1).
pub const GAINS: [f64; 6] = [1.0, 1.25, 1.5, 1.75, 2.0, 2.25];

/// dE = c_g A_in^beta_g - c_c A^beta_c.
pub fn net_energy(area_in: f64, area: f64, c_g: f64, beta_g: f64, c_c: f64, beta_c: f64) -> f64 {
    c_g * area_in.powf(beta_g) - c_c * area.powf(beta_c)
}

/// How a sequence changes along a study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    Rises,
    Falls,
    InteriorMaximum,
    InteriorMinimum,
    /// Several turns.
    Mixed,
    Flat,
}

impl Shape {
    /// The shape of `values` (in study order); changes within `tolerance` of the range are
    /// ignored.
    pub fn of(values: &[f64]) -> Shape {
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let tolerance = 1e-9 * (hi - lo).abs().max(1e-300);
        let signs: Vec<i8> = values
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| d.abs() > tolerance)
            .map(|d| if d > 0.0 { 1 } else { -1 })
            .collect();
        let mut turns: Vec<i8> = Vec::new();
        for s in signs {
            if turns.last() != Some(&s) {
                turns.push(s);
            }
        }
        match turns.as_slice() {
            [] => Shape::Flat,
            [1] => Shape::Rises,
            [-1] => Shape::Falls,
            [1, -1] => Shape::InteriorMaximum,
            [-1, 1] => Shape::InteriorMinimum,
            _ => Shape::Mixed,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Shape::Rises => "rises",
            Shape::Falls => "falls",
            Shape::InteriorMaximum => "has an interior maximum",
            Shape::InteriorMinimum => "falls, then rises",
            Shape::Mixed => "turns several times",
            Shape::Flat => "is flat",
        }
    }
}
