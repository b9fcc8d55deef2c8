//! Surface integrals (SI eq. 17): the area A = integral of sqrt(det G) over the right half, and
//! the dry-friction stable part of it, by Gauss-Legendre quadrature in s and theta with an error
//! estimate from doubling the panels.

use crate::jets::Surface;
use crate::kernel::SurfaceKernels;

/// An integral and an estimate of its error (the change when the panels are doubled).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub error: f64,
}

/// 8-point Gauss-Legendre nodes and weights on [-1, 1].
const NODES: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const WEIGHTS: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// Composite Gauss-Legendre of `f` on [a, b] with `panels` panels.
fn integrate(a: f64, b: f64, panels: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    let h = (b - a) / panels as f64;
    let mut total = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            total += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * total
}

/// The integral of `weight(position) sqrt(det G)` over the surface, `panels` panels each way.
fn surface_integral(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    panels: usize,
    weight: &dyn Fn(&[f64], f64, f64) -> f64,
) -> f64 {
    let knots = &surface.config.parameters.s;
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    let mut jets = vec![0.0; surface.len()];
    integrate(s1, sn, panels, |s| {
        surface.fill(s, &mut jets);
        let (t1, t2) = (surface.splines[5].value(s), surface.splines[6].value(s));
        integrate(t1, t2, panels, |t| {
            weight(&jets, s, t) * kernels.metric(&jets, s, t).sqrt_det
        })
    })
}

fn estimate(f: impl Fn(usize) -> f64, panels: usize) -> Estimate {
    let coarse = f(panels);
    let fine = f(2 * panels);
    Estimate {
        value: fine,
        error: (fine - coarse).abs(),
    }
}

/// The area A of the right half (SI eq. 17).
pub fn area(surface: &Surface, kernels: &dyn SurfaceKernels, panels: usize) -> Estimate {
    estimate(
        |p| surface_integral(surface, kernels, p, &|_, _, _| 1.0),
        panels,
    )
}

/// The area where a point at rest is held by dry friction, F/N < mu (SI eq. 10). The
/// integrand jumps at the edge of the stable set, so the error estimate is what to trust.
pub fn stable_area(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    mu: f64,
    panels: usize,
) -> Estimate {
    let stable = |jets: &[f64], s: f64, t: f64| {
        if kernels.normal(jets, s, t).friction < mu {
            1.0
        } else {
            0.0
        }
    };
    estimate(|p| surface_integral(surface, kernels, p, &stable), panels)
}
