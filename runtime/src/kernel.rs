//! The kernel trait: what the runtime needs from a generated surface model. Generated code
//! implements it (in the root crate); the runtime never sees generated code.

/// Position on the surface: components in the frame {T, N, B} and Cartesian (x, y, z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    pub frame: [f64; 3],
    pub cartesian: [f64; 3],
}

/// The tangent vectors P_s and P_theta (frame components).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents {
    pub ps: [f64; 3],
    pub pt: [f64; 3],
}

/// The metric G_ij and the area element sqrt(det G).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metric {
    pub g11: f64,
    pub g12: f64,
    pub g22: f64,
    pub sqrt_det: f64,
}

/// The unit normal (frame components), e_z . n and the dry-friction ratio F/N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normal {
    pub n: [f64; 3],
    pub ez_n: f64,
    pub friction: f64,
}

/// A generated surface model. `jets` holds the values named by [`SurfaceKernels::inputs`], in
/// that order, at the point's s.
pub trait SurfaceKernels: Sync {
    /// The names of the inputs the kernels read: functions of s and their derivatives
    /// (`r0`, `r0_d1`, `x_d3`), the arc length `lambda`, and constants (`phi`, `eps`, `g`).
    fn inputs(&self) -> &'static [&'static str];
    fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position;
    fn tangents(&self, jets: &[f64], s: f64, theta: f64) -> Tangents;
    fn metric(&self, jets: &[f64], s: f64, theta: f64) -> Metric;
    fn normal(&self, jets: &[f64], s: f64, theta: f64) -> Normal;
    /// (s'', theta'') of a point mass on the frictionless surface.
    fn accel(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> [f64; 2];
    /// The energy E = (1/2) q'^T G q' + g P_z.
    fn energy(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> f64;
}
