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

    /// The trend of y against x. Points in x order that rise or fall at every step are
    /// [`Shape::of`] them; otherwise the shape of the least-squares quadratic through them over
    /// [min x, max x], which sees through the jitter of a capture fraction counted from about a
    /// thousand seeds (turns one or two seeds wide). The quadratic's slope at both ends decides;
    /// slopes that move y by less than 1e-9 of its range across the interval count as zero.
    pub fn trend(xs: &[f64], ys: &[f64]) -> Shape {
        assert_eq!(xs.len(), ys.len(), "one y per x");
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
        let in_order: Vec<f64> = order.iter().map(|&i| ys[i]).collect();
        let strict = Shape::of(&in_order);
        if matches!(strict, Shape::Rises | Shape::Falls | Shape::Flat) {
            return strict;
        }
        let (x0, x1) = xs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (y0, y1) = ys
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        if xs.len() < 2 || x1 <= x0 || y1 <= y0 {
            return Shape::Flat;
        }
        // On u in [-1, 1] the normal equations are well conditioned.
        let half = 0.5 * (x1 - x0);
        let us: Vec<f64> = xs.iter().map(|x| (x - x0) / half - 1.0).collect();
        let degree = if xs.len() >= 3 { 2 } else { 1 };
        let mut normal = nalgebra::DMatrix::<f64>::zeros(degree + 1, degree + 1);
        let mut rhs = nalgebra::DVector::<f64>::zeros(degree + 1);
        for (u, y) in us.iter().zip(ys) {
            for i in 0..=degree {
                rhs[i] += u.powi(i as i32) * y;
                for j in 0..=degree {
                    normal[(i, j)] += u.powi((i + j) as i32);
                }
            }
        }
        let Some(c) = normal.lu().solve(&rhs) else {
            return Shape::Mixed;
        };
        let curvature = if degree == 2 { c[2] } else { 0.0 };
        // dy/du at u = -1 and u = 1, as the change of y across the interval.
        let tolerance = 1e-9 * (y1 - y0);
        let sign = |d: f64| {
            if d.abs() * 2.0 <= tolerance {
                0
            } else if d > 0.0 {
                1
            } else {
                -1
            }
        };
        match (sign(c[1] - 2.0 * curvature), sign(c[1] + 2.0 * curvature)) {
            (0, 0) => Shape::Flat,
            (a, b) if a >= 0 && b >= 0 => Shape::Rises,
            (a, b) if a <= 0 && b <= 0 => Shape::Falls,
            (1, -1) => Shape::InteriorMaximum,
            _ => Shape::InteriorMinimum,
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
