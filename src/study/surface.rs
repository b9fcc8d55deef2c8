//! The numbers `peristome surface` reports for a surface: the measures (SI 1C), the area A
//! (SI eq. 17) and the stable area and fraction at mu. One function, so the command and the
//! live tuner (`peristome tune`) cannot drift apart.

use peristome_runtime::{
    area_converged, measures, stable_area, Measures, Surface, SurfaceKernels, AREA_MAX_PANELS,
    AREA_PANELS,
};
use serde::Serialize;

use super::MEASURE_SAMPLES;

/// The surface's measures, area and stable set, in the order `surface --json` prints them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SurfaceNumbers {
    pub measures: Measures,
    pub area: f64,
    pub area_error: f64,
    pub mu: f64,
    pub stable_area: f64,
    pub stable_fraction: f64,
}

/// The measures, the area (converged to 1e-9) and the stable area at `mu`.
pub fn surface_numbers(surface: &Surface, kernels: &dyn SurfaceKernels, mu: f64) -> SurfaceNumbers {
    let area = area_converged(surface, kernels, 1e-9, AREA_MAX_PANELS);
    let stable = stable_area(surface, kernels, mu, AREA_PANELS);
    SurfaceNumbers {
        measures: measures(surface, kernels, MEASURE_SAMPLES),
        area: area.value,
        area_error: area.error,
        mu,
        stable_area: stable.value,
        stable_fraction: stable.value / area.value,
    }
}
