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
    /// Non-finite values.
    Undefined,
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
    /// [`Shape::of`] them; otherwise the least-squares quadratic through them decides, which sees
    /// through the jitter of a capture fraction counted from about a thousand seeds (turns one
    /// or two seeds wide). Only changes of the fit larger than twice the scatter of the points
    /// about it count: an interior extremum needs the fit to drop by that much from its vertex
    /// to both ends; otherwise the sign of the fit's end-to-end change, if that is larger, is
    /// the trend, and the points are flat. Non-finite values have no shape.
    pub fn trend(xs: &[f64], ys: &[f64]) -> Shape {
        assert_eq!(xs.len(), ys.len(), "one y per x");
        if xs.iter().chain(ys).any(|v| !v.is_finite()) {
            return Shape::Undefined;
        }
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
        let in_order: Vec<f64> = order.iter().map(|&i| ys[i]).collect();
        let strict = Shape::of(&in_order);
        let mut distinct: Vec<f64> = xs.to_vec();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        // A quadratic needs three abscissae; with fewer, the steps are all there is.
        if matches!(strict, Shape::Rises | Shape::Falls | Shape::Flat) || distinct.len() < 3 {
            return strict;
        }
        let (x0, x1) = (distinct[0], distinct[distinct.len() - 1]);
        // On u in [-1, 1] the normal equations are well conditioned.
        let half = 0.5 * (x1 - x0);
        let us: Vec<f64> = xs.iter().map(|x| (x - x0) / half - 1.0).collect();
        let mut normal = nalgebra::Matrix3::<f64>::zeros();
        let mut rhs = nalgebra::Vector3::<f64>::zeros();
        for (u, y) in us.iter().zip(ys) {
            let powers = [1.0, *u, u * u];
            for i in 0..3 {
                rhs[i] += powers[i] * y;
                for j in 0..3 {
                    normal[(i, j)] += powers[i] * powers[j];
                }
            }
        }
        let Some(c) = normal.lu().solve(&rhs) else {
            return strict;
        };
        let fit = |u: f64| c[0] + u * (c[1] + u * c[2]);
        let residuals: f64 = us.iter().zip(ys).map(|(u, y)| (y - fit(*u)).powi(2)).sum();
        let dof = xs.len().saturating_sub(3).max(1) as f64;
        let noise = 2.0 * (residuals / dof).sqrt();
        let (left, right) = (fit(-1.0), fit(1.0));
        if c[2] != 0.0 {
            let vertex = -c[1] / (2.0 * c[2]);
            if vertex.abs() < 1.0 {
                let top = fit(vertex);
                let (drop_left, drop_right) = (top - left, top - right);
                if drop_left > noise && drop_right > noise {
                    return Shape::InteriorMaximum;
                }
                if drop_left < -noise && drop_right < -noise {
                    return Shape::InteriorMinimum;
                }
            }
        }
        if right - left > noise {
            Shape::Rises
        } else if left - right > noise {
            Shape::Falls
        } else {
            Shape::Flat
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
            Shape::Undefined => "has non-finite values",
        }
    }
}
