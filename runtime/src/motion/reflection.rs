//! Mirroring a trajectory at an end of the half-surface: both ends lie on the bilateral
//! symmetry plane x = 0 (the tilt turns about the x axis, so the plane stays x = 0). The 3-D
//! velocity is reflected across that plane, whose normal e_x the model's `axes` kernel gives in
//! its frame, and mapped back to (s', theta').

use crate::motion::boundary::State;
use crate::surface::kernel::SurfaceKernels;

/// The state after reflecting the velocity of `y` across the plane x = 0. `jets` holds the
/// kernels' inputs at y's s. On a surface that is mirror-symmetric about the plane the result
/// is (s, theta, -s', theta') and the kinetic energy is unchanged; otherwise the reflected
/// velocity is projected onto the tangent plane.
pub fn reflect(kernels: &dyn SurfaceKernels, jets: &[f64], y: &State) -> State {
    let [s, theta, sdot, thetadot] = *y;
    let tangents = kernels.tangents(jets, s, theta);
    let (ps, pt) = (tangents.ps, tangents.pt);
    let v: [f64; 3] = std::array::from_fn(|i| ps[i] * sdot + pt[i] * thetadot);
    let normal = kernels.axes(jets, s, theta)[0];
    let vn = dot(&v, &normal);
    let mirrored: [f64; 3] = std::array::from_fn(|i| v[i] - 2.0 * vn * normal[i]);
    // G q' = (P_s . v', P_theta . v').
    let metric = kernels.metric(jets, s, theta);
    let (b1, b2) = (dot(&ps, &mirrored), dot(&pt, &mirrored));
    let det = metric.g11 * metric.g22 - metric.g12 * metric.g12;
    [
        s,
        theta,
        (metric.g22 * b1 - metric.g12 * b2) / det,
        (metric.g11 * b2 - metric.g12 * b1) / det,
    ]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
