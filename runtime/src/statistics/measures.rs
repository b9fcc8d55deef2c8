//! Surface measures (SI section 1C): interior length L, minimum and maximum widths W1, W2, the
//! tilt phi, the rib height H, and the ratios W2/L, W2/W1, H/W1.

use serde::Serialize;

use crate::numerics::roots::golden_section;
use crate::surface::jets::Surface;
use crate::surface::kernel::SurfaceKernels;

/// The measures of a surface.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measures {
    /// L = y(sn) - y(s1), the length of the rim along the symmetry plane.
    pub length: f64,
    /// W1 = min over s of W(s) = |P(s, theta1) - P(s, theta2)|, and where.
    pub min_width: f64,
    pub s_min_width: f64,
    /// W2 = max over s of W(s), and where.
    pub max_width: f64,
    pub s_max_width: f64,
    /// phi, the tilt.
    pub tilt: f64,
    /// H, the rib height (0 without ribs).
    pub rib_height: f64,
    /// W2 / L (relative width), W2 / W1 (flaring), H / W1 (prominence of ribs).
    pub relative_width: f64,
    pub flaring: f64,
    pub rib_prominence: f64,
}

/// W(s): the distance between the inside and outside edges of the cross-section at s.
pub fn width(surface: &Surface, kernels: &dyn SurfaceKernels, s: f64, jets: &mut [f64]) -> f64 {
    surface.fill(s, jets);
    let (t1, t2) = surface.edges(s);
    let (a, b) = (
        kernels.position(jets, s, t1).cartesian,
        kernels.position(jets, s, t2).cartesian,
    );
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The measures, with W1 and W2 from `samples` values of s refined by golden-section search.
pub fn measures(surface: &Surface, kernels: &dyn SurfaceKernels, samples: usize) -> Measures {
    let knots = &surface.config.parameters.s;
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    let mut jets = vec![0.0; surface.len()];
    let samples = samples.max(2);
    let grid: Vec<(f64, f64)> = (0..samples)
        .map(|i| {
            let s = s1 + (sn - s1) * i as f64 / (samples - 1) as f64;
            (s, width(surface, kernels, s, &mut jets))
        })
        .collect();
    let h = (sn - s1) / (samples - 1) as f64;
    let mut refine = |sign: f64| {
        let best = grid
            .iter()
            .copied()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            .expect("samples");
        let (lo, hi) = ((best.0 - h).max(s1), (best.0 + h).min(sn));
        let (lo, hi) = golden_section(
            lo,
            hi,
            200,
            |s| -sign * width(surface, kernels, s, &mut jets),
            |_, _| false,
        )
        .unwrap_or_else(|never| (never.0, never.0));
        let s = 0.5 * (lo + hi);
        let w = width(surface, kernels, s, &mut jets);
        if sign * w >= sign * best.1 {
            (s, w)
        } else {
            best
        }
    };
    let (s_max, w2) = refine(1.0);
    let (s_min, w1) = refine(-1.0);
    let (_, y) = surface.curve.jets(s1);
    let (_, y_end) = surface.curve.jets(sn);
    let length = y_end[0] - y[0];
    let rib_height = surface.config.ribs.as_ref().map_or(0.0, |r| r.height);
    Measures {
        length,
        min_width: w1,
        s_min_width: s_min,
        max_width: w2,
        s_max_width: s_max,
        tilt: surface.config.orientation.tilt,
        rib_height,
        relative_width: w2 / length,
        flaring: w2 / w1,
        rib_prominence: rib_height / w1,
    }
}
