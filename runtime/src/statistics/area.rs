//! Surface integrals (SI eq. 17): the area A = integral of sqrt(det G) over the right half, and
//! the dry-friction stable part of it, by Gauss-Legendre quadrature in s and theta with an error
//! estimate from doubling the panels.

use std::f64::consts::PI;

use crate::numerics::quadrature::GAUSS_LEGENDRE_8;
use crate::surface::jets::Surface;
use crate::surface::kernel::{Lanes, SurfaceKernels};

/// An integral and an estimate of its error (the change when the panels are doubled).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub error: f64,
}

/// Composite 8-point Gauss-Legendre of `f` on [a, b] with `panels` panels.
fn integrate(a: f64, b: f64, panels: usize, f: impl FnMut(f64) -> f64) -> f64 {
    GAUSS_LEGENDRE_8.integrate(a, b, panels, f)
}

/// Panels along s: `panels`, times a factor on a ribbed surface so that 16 panels already give
/// two per half-period of the ribs (8 nodes each). Doubling `panels` doubles them, so the
/// error estimate sees the ribs too.
fn s_panels(surface: &Surface, panels: usize) -> usize {
    match &surface.config.ribs {
        Some(r) if r.height != 0.0 && r.wavenumber > 0.0 => {
            let half_periods = r.wavenumber * surface.arc_length.value(surface.sn()) / PI;
            panels * ((2.0 * half_periods / 16.0).ceil() as usize).max(1)
        }
        _ => panels,
    }
}

/// The integral of `weight(position) sqrt(det G)` over the surface, `panels` panels around
/// theta and [`s_panels`] along s.
fn surface_integral(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    panels: usize,
    weight: &dyn Fn(&[f64], f64, f64) -> f64,
) -> f64 {
    integral_on(surface, kernels, s_panels(surface, panels), panels, weight)
}

/// The integral of `weight sqrt(det G)` with `along_s` panels in s and `around` in theta.
fn integral_on(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    along_s: usize,
    around: usize,
    weight: &dyn Fn(&[f64], f64, f64) -> f64,
) -> f64 {
    let knots = &surface.config.parameters.s;
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    let mut jets = vec![0.0; surface.len()];
    integrate(s1, sn, along_s, |s| {
        surface.fill(s, &mut jets);
        let (t1, t2) = surface.edges(s);
        integrate(t1, t2, around, |t| {
            weight(&jets, s, t) * kernels.metric(&jets, s, t).sqrt_det
        })
    })
}

/// The area integral `integral_on` gives with the weight 1: the inner theta nodes eight at a
/// time by [`SurfaceKernels::metric_lanes_from`] at the same s, summed in [`integral_on`]'s
/// order, so that it is that integral's to the bit (each lane is `metric`'s bits, and `1 * x`
/// is `x`).
fn area_on(surface: &Surface, kernels: &dyn SurfaceKernels, along_s: usize, around: usize) -> f64 {
    let knots = &surface.config.parameters.s;
    let (s1, sn) = (knots[0], knots[knots.len() - 1]);
    let mut jets = vec![0.0; surface.len()];
    let mut free = Vec::new();
    integrate(s1, sn, along_s, |s| {
        surface.fill(s, &mut jets);
        let (t1, t2) = surface.edges(s);
        // What does not depend on theta once per s.
        kernels.metric_free_at_s(&jets, s, &mut free);
        GAUSS_LEGENDRE_8.integrate_lanes(t1, t2, around, |t: Lanes| {
            kernels.metric_lanes_from(&jets, s, &free, t).sqrt_det
        })
    })
}

/// The area integral with `along_s` panels in s and `around` in theta.
type AreaOn = fn(&Surface, &dyn SurfaceKernels, usize, usize) -> f64;

/// [`area_on`]'s reference: the scalar route, one `metric` per node.
fn area_on_scalar(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    along_s: usize,
    around: usize,
) -> f64 {
    integral_on(surface, kernels, along_s, around, &|_, _, _| 1.0)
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
    area_by(area_on, surface, kernels, panels)
}

/// [`area`] by the scalar route (one `metric` per node): the reference that `area` equals to
/// the bit.
pub fn area_scalar(surface: &Surface, kernels: &dyn SurfaceKernels, panels: usize) -> Estimate {
    area_by(area_on_scalar, surface, kernels, panels)
}

fn area_by(on: AreaOn, surface: &Surface, kernels: &dyn SurfaceKernels, panels: usize) -> Estimate {
    estimate(|p| on(surface, kernels, s_panels(surface, p), p), panels)
}

/// The area A, with the panels along s doubled (from [`s_panels`] of 16) until the change is
/// within `relative` of A or they pass `max_panels` times the rib factor. The cross-section is
/// smooth in theta: each estimate compares 16 panels around it with 32.
pub fn area_converged(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    relative: f64,
    max_panels: usize,
) -> Estimate {
    area_converged_by(area_on, surface, kernels, relative, max_panels)
}

/// [`area_converged`] by the scalar route (one `metric` per node): the reference that
/// `area_converged` equals to the bit.
pub fn area_converged_scalar(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    relative: f64,
    max_panels: usize,
) -> Estimate {
    area_converged_by(area_on_scalar, surface, kernels, relative, max_panels)
}

fn area_converged_by(
    on: AreaOn,
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    relative: f64,
    max_panels: usize,
) -> Estimate {
    let (start, limit) = (s_panels(surface, 16), s_panels(surface, max_panels));
    let mut along = start;
    let mut coarse = on(surface, kernels, along, 16);
    loop {
        let fine = on(surface, kernels, 2 * along, 32);
        let error = (fine - coarse).abs();
        if error <= relative * fine.abs() || 2 * along >= limit {
            return Estimate { value: fine, error };
        }
        along *= 2;
        coarse = on(surface, kernels, along, 16);
    }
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
