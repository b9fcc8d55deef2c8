// Generated from models/torus.model by peristome-codegen.
// Do not edit by hand.

/// Values of the symbols the kernels read (variables passed as arguments excluded).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Jets {
    /// `a`
    pub a: f64,
    /// `r`
    pub r: f64,
    /// `g`
    pub g: f64,
    /// `cos(phi)`
    pub _cos_phi: f64,
    /// `sin(phi)`
    pub _sin_phi: f64,
}
/// The fields of the inputs struct, in declaration order.
pub const INPUT_FIELDS: &[&str] = &["a", "r", "g", "_cos_phi", "_sin_phi"];
impl Jets {
    /// The inputs from values in [`INPUT_FIELDS`] order.
    #[inline]
    pub fn from_fields(v: &[f64; 5]) -> Jets {
        Jets {
            a: v[0],
            r: v[1],
            g: v[2],
            _cos_phi: v[3],
            _sin_phi: v[4],
        }
    }
    /// The values in [`INPUT_FIELDS`] order.
    #[inline]
    pub fn to_fields(&self) -> [f64; 5] {
        [self.a, self.r, self.g, self._cos_phi, self._sin_phi]
    }
}
/// [`Jets`] at eight points: each field holds one value per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct JetsLanes {
    /// `a` of each lane
    pub a: f64x8::F64x8,
    /// `r` of each lane
    pub r: f64x8::F64x8,
    /// `g` of each lane
    pub g: f64x8::F64x8,
    /// `cos(phi)` of each lane
    pub _cos_phi: f64x8::F64x8,
    /// `sin(phi)` of each lane
    pub _sin_phi: f64x8::F64x8,
}
impl JetsLanes {
    /// The inputs from values in [`INPUT_FIELDS`] order, one array of lanes each.
    #[inline(always)]
    pub fn from_fields(v: &[[f64; 8]; 5]) -> JetsLanes {
        JetsLanes {
            a: f64x8::F64x8(v[0]),
            r: f64x8::F64x8(v[1]),
            g: f64x8::F64x8(v[2]),
            _cos_phi: f64x8::F64x8(v[3]),
            _sin_phi: f64x8::F64x8(v[4]),
        }
    }
}
/// Outputs of [`position`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Position {
    pub p_t: f64,
    pub p_n: f64,
    pub p_b: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}
/// The inputs [`position`] reads.
pub const POSITION_INPUTS: &[&str] = &["a", "r", "_cos_phi", "_sin_phi"];
/// Position: frame components (t, n, b) and Cartesian (x, y, z).
///
/// Cost: 18 ops: 3 add, 9 mul, 0 div, 2 neg, 0 pow, 2 cos, 2 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn position(inp: &Jets, s: f64, theta: f64) -> Position {
    position_using(sincos::Baseline::default(), inp, s, theta)
}
/// [`position`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn position_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    s: f64,
    theta: f64,
) -> Position {
    let (sin0, cos0) = lanes.sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = v0 - inp.a;
    let v2 = cos0[1] * inp._sin_phi;
    let v3 = v1 * v2;
    let v4 = inp.r * sin0[0];
    let v5 = v4 * inp._cos_phi;
    let v6 = v3 + v5;
    let v7 = -inp._sin_phi;
    let v8 = v4 * v7;
    let v9 = cos0[1] * inp._cos_phi;
    let v10 = v1 * v9;
    let v11 = v10 + v8;
    let v12 = -sin0[1];
    let v13 = v1 * v12;
    Position {
        p_t: 0.0,
        p_n: v1,
        p_b: v4,
        x: v13,
        y: v11,
        z: v6,
    }
}
/// Outputs of [`tangents`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Tangents {
    pub ps_t: f64,
    pub ps_n: f64,
    pub ps_b: f64,
    pub pt_t: f64,
    pub pt_n: f64,
    pub pt_b: f64,
}
/// The inputs [`tangents`] reads.
pub const TANGENTS_INPUTS: &[&str] = &["a", "r"];
/// Tangent vectors P_s and P_theta in frame components.
///
/// Cost: 6 ops: 1 add, 2 mul, 0 div, 1 neg, 0 pow, 1 cos, 1 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn tangents(inp: &Jets, _s: f64, theta: f64) -> Tangents {
    tangents_using(sincos::Baseline::default(), inp, _s, theta)
}
/// [`tangents`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn tangents_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    _s: f64,
    theta: f64,
) -> Tangents {
    let (sin0, cos0) = lanes.sin_cos([theta]);
    let v0 = inp.r * sin0[0];
    let v1 = -v0;
    let v2 = inp.r * cos0[0];
    let v3 = inp.a - v2;
    Tangents {
        ps_t: v3,
        ps_n: 0.0,
        ps_b: 0.0,
        pt_t: 0.0,
        pt_n: v1,
        pt_b: v2,
    }
}
/// Outputs of [`tangents`] at eight points, one value per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct TangentsLanes {
    pub ps_t: f64x8::F64x8,
    pub ps_n: f64x8::F64x8,
    pub ps_b: f64x8::F64x8,
    pub pt_t: f64x8::F64x8,
    pub pt_n: f64x8::F64x8,
    pub pt_b: f64x8::F64x8,
}
/// How many values [`tangents_free_of_arg1_using`] hands to [`tangents_lanes_of_arg1_from_using`].
pub const TANGENTS_FREE_OF_ARG1: usize = 0;
/// The part of [`tangents`] that does not read `theta` (see [`tangents_lanes_of_arg1_from_using`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case,
    unused_variables
)]
pub fn tangents_free_of_arg1_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    _s: f64,
) -> [f64; 0] {
    []
}
/// [`tangents`] at eight values of `theta`, one per lane, from the values [`tangents_free_of_arg1_using`] computed at the same inputs and shared arguments: each lane the kernel's bits.
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case,
    unused_variables
)]
pub fn tangents_lanes_of_arg1_from_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    free: &[f64; 0],
    _s: f64,
    theta: f64x8::F64x8,
) -> TangentsLanes {
    let (sin0, cos0) = lanes
        .sin_cos([
            theta.0[0],
            theta.0[1],
            theta.0[2],
            theta.0[3],
            theta.0[4],
            theta.0[5],
            theta.0[6],
            theta.0[7],
        ]);
    let v0 = f64x8::F64x8([
        cos0[0],
        cos0[1],
        cos0[2],
        cos0[3],
        cos0[4],
        cos0[5],
        cos0[6],
        cos0[7],
    ]);
    let v1 = f64x8::F64x8([
        sin0[0],
        sin0[1],
        sin0[2],
        sin0[3],
        sin0[4],
        sin0[5],
        sin0[6],
        sin0[7],
    ]);
    let v2 = inp.r * v1;
    let v3 = -v2;
    let v4 = inp.r * v0;
    let v5 = inp.a - v4;
    TangentsLanes {
        ps_t: v5,
        ps_n: f64x8::F64x8::splat(0.0),
        ps_b: f64x8::F64x8::splat(0.0),
        pt_t: f64x8::F64x8::splat(0.0),
        pt_n: v3,
        pt_b: v4,
    }
}
/// Outputs of [`axes`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Axes {
    pub ex_t: f64,
    pub ex_n: f64,
    pub ex_b: f64,
    pub ey_t: f64,
    pub ey_n: f64,
    pub ey_b: f64,
    pub ez_t: f64,
    pub ez_n: f64,
    pub ez_b: f64,
}
/// The inputs [`axes`] reads.
pub const AXES_INPUTS: &[&str] = &["_cos_phi", "_sin_phi"];
/// The Cartesian axes e_x, e_y, e_z by their frame components (t, n, b).
///
/// Cost: 8 ops: 0 add, 4 mul, 0 div, 2 neg, 0 pow, 1 cos, 1 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn axes(inp: &Jets, s: f64, _theta: f64) -> Axes {
    axes_using(sincos::Baseline::default(), inp, s, _theta)
}
/// [`axes`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn axes_using<L: sincos::SinCos>(lanes: L, inp: &Jets, s: f64, _theta: f64) -> Axes {
    let (sin0, cos0) = lanes.sin_cos([s]);
    let v0 = cos0[0] * inp._sin_phi;
    let v1 = sin0[0] * inp._sin_phi;
    let v2 = -inp._sin_phi;
    let v3 = cos0[0] * inp._cos_phi;
    let v4 = sin0[0] * inp._cos_phi;
    let v5 = -sin0[0];
    Axes {
        ex_t: cos0[0],
        ex_n: v5,
        ex_b: 0.0,
        ey_t: v4,
        ey_n: v3,
        ey_b: v2,
        ez_t: v1,
        ez_n: v0,
        ez_b: inp._cos_phi,
    }
}
/// Outputs of [`metric`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Metric {
    pub g11: f64,
    pub g12: f64,
    pub g22: f64,
    pub sqrt_det: f64,
}
/// The inputs [`metric`] reads.
pub const METRIC_INPUTS: &[&str] = &["a", "r"];
/// Metric G_ij and the area element sqrt(det G).
///
/// Cost: 8 ops: 1 add, 2 mul, 0 div, 0 neg, 4 pow, 1 cos.
#[inline(always)]
#[allow(non_snake_case)]
pub fn metric(inp: &Jets, _s: f64, theta: f64) -> Metric {
    metric_using(sincos::Baseline::default(), inp, _s, theta)
}
/// [`metric`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn metric_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    _s: f64,
    theta: f64,
) -> Metric {
    let (_, cos0) = lanes.sin_cos([theta]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = inp.r * v1;
    let v3 = v2 * v2;
    let v4 = v3.sqrt();
    let v5 = v1 * v1;
    let v6 = inp.r * inp.r;
    Metric {
        g11: v5,
        g12: 0.0,
        g22: v6,
        sqrt_det: v4,
    }
}
/// Outputs of [`metric`] at eight points, one value per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct MetricLanes {
    pub g11: f64x8::F64x8,
    pub g12: f64x8::F64x8,
    pub g22: f64x8::F64x8,
    pub sqrt_det: f64x8::F64x8,
}
/// How many values [`metric_free_of_arg1_using`] hands to [`metric_lanes_of_arg1_from_using`].
pub const METRIC_FREE_OF_ARG1: usize = 1;
/// The part of [`metric`] that does not read `theta` (see [`metric_lanes_of_arg1_from_using`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case,
    unused_variables
)]
pub fn metric_free_of_arg1_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    _s: f64,
) -> [f64; 1] {
    let v7 = inp.r * inp.r;
    [v7]
}
/// [`metric`] at eight values of `theta`, one per lane, from the values [`metric_free_of_arg1_using`] computed at the same inputs and shared arguments: each lane the kernel's bits.
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case,
    unused_variables
)]
pub fn metric_lanes_of_arg1_from_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    free: &[f64; 1],
    _s: f64,
    theta: f64x8::F64x8,
) -> MetricLanes {
    let v7 = free[0];
    let (_, cos0) = lanes
        .sin_cos([
            theta.0[0],
            theta.0[1],
            theta.0[2],
            theta.0[3],
            theta.0[4],
            theta.0[5],
            theta.0[6],
            theta.0[7],
        ]);
    let v0 = f64x8::F64x8([
        cos0[0],
        cos0[1],
        cos0[2],
        cos0[3],
        cos0[4],
        cos0[5],
        cos0[6],
        cos0[7],
    ]);
    let v1 = inp.r * v0;
    let v2 = inp.a - v1;
    let v3 = inp.r * v2;
    let v4 = v3 * v3;
    let v5 = v4.sqrt();
    let v6 = v2 * v2;
    MetricLanes {
        g11: v6,
        g12: f64x8::F64x8::splat(0.0),
        g22: f64x8::F64x8::splat(v7),
        sqrt_det: v5,
    }
}
/// Outputs of [`normal`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Normal {
    pub n_t: f64,
    pub n_n: f64,
    pub n_b: f64,
    pub ez_n: f64,
    pub friction: f64,
}
/// The inputs [`normal`] reads.
pub const NORMAL_INPUTS: &[&str] = &["a", "r", "_cos_phi", "_sin_phi"];
/// Unit normal n, e_z . n and the dry-friction ratio F/N.
///
/// Cost: 29 ops: 3 add, 12 mul, 2 div, 4 neg, 4 pow, 1 abs, 2 cos, 1 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn normal(inp: &Jets, s: f64, theta: f64) -> Normal {
    normal_using(sincos::Baseline::default(), inp, s, theta)
}
/// [`normal`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn normal_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    s: f64,
    theta: f64,
) -> Normal {
    let (sin0, cos0) = lanes.sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = v0 * v1;
    let v3 = inp.r * v1;
    let v4 = v3 * sin0[0];
    let v5 = inp._cos_phi * v4;
    let v6 = cos0[1] * inp._sin_phi;
    let v7 = v2 * v6;
    let v8 = v7 + v5;
    let v9 = v8 * v8;
    let v10 = v3 * v3;
    let v11 = v10 - v9;
    let v12 = v10.sqrt();
    let v13 = 1.0 / v12;
    let v14 = v3 * v13;
    let v15 = v13 * v2;
    let v16 = v13 * v8;
    let v17 = -v8;
    let v18 = v17.abs();
    let v19 = 1.0 / v18;
    let v20 = v11.sqrt();
    let v21 = v20 * v19;
    let v22 = sin0[0] * v14;
    let v23 = -v16;
    let v24 = -v22;
    let v25 = -v15;
    Normal {
        n_t: 0.0,
        n_n: v25,
        n_b: v24,
        ez_n: v23,
        friction: v21,
    }
}
/// Outputs of [`accel`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Accel {
    pub sdd: f64,
    pub thetadd: f64,
}
/// The inputs [`accel`] reads.
pub const ACCEL_INPUTS: &[&str] = &["a", "r", "g", "_cos_phi", "_sin_phi"];
/// Accelerations (s'', theta'') of a point mass on the frictionless surface.
///
/// Cost: 32 ops: 6 add, 16 mul, 2 div, 1 neg, 3 pow, 2 cos, 2 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn accel(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Accel {
    accel_using(sincos::Baseline::default(), inp, s, theta, sdot, thetadot)
}
/// [`accel`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn accel_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    s: f64,
    theta: f64,
    sdot: f64,
    thetadot: f64,
) -> Accel {
    let (sin0, cos0) = lanes.sin_cos([theta, s]);
    let v0 = inp._sin_phi * cos0[1];
    let v1 = inp.g * v0;
    let v2 = sdot * sdot;
    let v3 = inp.r * cos0[0];
    let v4 = inp.a - v3;
    let v5 = v4 * v2;
    let v6 = v5 + v1;
    let v7 = inp.g * inp._cos_phi;
    let v8 = thetadot * thetadot;
    let v9 = inp.r * sin0[0];
    let v10 = v9 * v8;
    let v11 = v10 - v7;
    let v12 = v3 * v8;
    let v13 = v6 - v12;
    let v14 = v3 * v11;
    let v15 = v9 * v13;
    let v16 = sdot * v9;
    let v17 = thetadot * v16;
    let v18 = v17 * 2.0;
    let v19 = sin0[1] * inp._sin_phi;
    let v20 = inp.g * v19;
    let v21 = v20 + v18;
    let v22 = v15 + v14;
    let v23 = 1.0 / v4;
    let v24 = v23 * v21;
    let v25 = inp.r * inp.r;
    let v26 = v22 / v25;
    let v27 = -v24;
    Accel { sdd: v27, thetadd: v26 }
}
/// Outputs of [`accel_lanes`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct AccelLanes {
    pub sdd: f64x8::F64x8,
    pub thetadd: f64x8::F64x8,
}
/// [`accel`] at eight points at once, one per lane: each lane performs the scalar kernel's operations in its order, so it equals [`accel`] at that lane's point to the bit.
///
/// Cost: 32 ops: 6 add, 16 mul, 2 div, 1 neg, 3 pow, 2 cos, 2 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn accel_lanes(
    inp: &JetsLanes,
    s: f64x8::F64x8,
    theta: f64x8::F64x8,
    sdot: f64x8::F64x8,
    thetadot: f64x8::F64x8,
) -> AccelLanes {
    accel_lanes_using(sincos::Baseline::default(), inp, s, theta, sdot, thetadot)
}
/// [`accel_lanes`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn accel_lanes_using<L: sincos::SinCos>(
    lanes: L,
    inp: &JetsLanes,
    s: f64x8::F64x8,
    theta: f64x8::F64x8,
    sdot: f64x8::F64x8,
    thetadot: f64x8::F64x8,
) -> AccelLanes {
    let (sin0, cos0) = f64x8::sin_cos::<_, 2, 16>(lanes, [theta, s]);
    let v0 = inp._sin_phi * cos0[1];
    let v1 = inp.g * v0;
    let v2 = sdot * sdot;
    let v3 = inp.r * cos0[0];
    let v4 = inp.a - v3;
    let v5 = v4 * v2;
    let v6 = v5 + v1;
    let v7 = inp.g * inp._cos_phi;
    let v8 = thetadot * thetadot;
    let v9 = inp.r * sin0[0];
    let v10 = v9 * v8;
    let v11 = v10 - v7;
    let v12 = v3 * v8;
    let v13 = v6 - v12;
    let v14 = v3 * v11;
    let v15 = v9 * v13;
    let v16 = sdot * v9;
    let v17 = thetadot * v16;
    let v18 = v17 * 2.0;
    let v19 = sin0[1] * inp._sin_phi;
    let v20 = inp.g * v19;
    let v21 = v20 + v18;
    let v22 = v15 + v14;
    let v23 = 1.0 / v4;
    let v24 = v23 * v21;
    let v25 = inp.r * inp.r;
    let v26 = v22 / v25;
    let v27 = -v24;
    AccelLanes {
        sdd: v27,
        thetadd: v26,
    }
}
/// Outputs of [`energy`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Energy {
    pub e: f64,
}
/// The inputs [`energy`] reads.
pub const ENERGY_INPUTS: &[&str] = &["a", "r", "g", "_cos_phi", "_sin_phi"];
/// Energy E = (1/2) q'^T G q' + g P_z (conserved along trajectories).
///
/// Cost: 19 ops: 4 add, 10 mul, 0 div, 0 neg, 2 pow, 2 cos, 1 sin.
#[inline(always)]
#[allow(non_snake_case)]
pub fn energy(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Energy {
    energy_using(sincos::Baseline::default(), inp, s, theta, sdot, thetadot)
}
/// [`energy`] with the sines and cosines computed by `lanes` (see [`sincos::SinCos`]).
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn energy_using<L: sincos::SinCos>(
    lanes: L,
    inp: &Jets,
    s: f64,
    theta: f64,
    sdot: f64,
    thetadot: f64,
) -> Energy {
    let (sin0, cos0) = lanes.sin_cos([theta, s]);
    let v0 = inp.r * sin0[0];
    let v1 = inp._cos_phi * v0;
    let v2 = inp.r * cos0[0];
    let v3 = inp.a - v2;
    let v4 = cos0[1] * inp._sin_phi;
    let v5 = v3 * v4;
    let v6 = v5 - v1;
    let v7 = v3 * sdot;
    let v8 = inp.r * thetadot;
    let v9 = v8 * v8;
    let v10 = v7 * v7;
    let v11 = v9 * 0.5;
    let v12 = v10 * 0.5;
    let v13 = v12 + v11;
    let v14 = inp.g * v6;
    let v15 = v13 - v14;
    Energy { e: v15 }
}
pub mod sincos {
    //! Sine and cosine of several arguments at once, for the emitted kernels: one call in place of
    //! a libm call per argument, which keeps the kernel's registers live (a libm call spills every
    //! vector register): lane by lane on any target, two lanes to a register with SSE2 (every
    //! x86-64 CPU), four with AVX2 or eight with AVX-512.
    //!
    //! This file is compiled twice: as a module of the crate `peristome-math` (its tests are the
    //! code generator's, in `codegen/tests/`) and, verbatim, as a module of every generated file
    //! (see `codegen/src/back/emit.rs`), so that generated code stays self-contained. A kernel is
    //! generic over [`SinCos`]; the caller picks the implementation.
    //!
    //! Method: fdlibm's (Sun Microsystems, 1993): the argument is reduced by the nearest multiple
    //! n pi/2, with pi/2 split in three parts of at most 33 bits (so n * part is exact for
    //! |n| < 2^20) and a fourth for the rest, so that the remainder is right to the last place
    //! even beside a multiple of pi/2; the sine and cosine of the remainder |r| <= pi/4 come from
    //! fdlibm's minimax polynomials `__kernel_sin` and `__kernel_cos` (without their correction
    //! for the remainder's own rounding); the quadrant n mod 4 swaps and negates them. Below
    //! |x| = 1e5 the result is within 2 units in the last place of libm's (tested); a lane beyond
    //! that, infinite or NaN is libm's own answer, and the other lanes do not depend on it. Every
    //! implementation performs the same operations in the same order (no fused multiply-add), so
    //! they agree to the bit (tested).
    /// How a kernel computes a batch of sines and cosines (and its exponentials: see
    /// [`Speculative`]).
    pub trait SinCos: Copy {
        /// The reduction's `(sin x, cos x)` in every lane of `x`, and whether every lane was below
        /// [`LIMIT`] (not for infinities and NaN), where they are the sine and cosine. Where it
        /// says no, some lane's values are not its sine and cosine.
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool);
        /// `(sin x, cos x)` for every lane of `x`: [`SinCos::sin_cos_reduced`]'s values when every
        /// lane is inside its range, else each lane on its own, libm's beyond the range (so that no
        /// lane depends on another).
        #[inline(always)]
        fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
            let (sin, cos, inside) = self.sin_cos_reduced(x);
            if inside { (sin, cos) } else { sin_cos_mixed(x) }
        }
        /// e^x (the kernels call it here, so that [`Speculative`] can note its range too). Every
        /// implementation keeps this default and the next (`Speculative` takes the fast path of
        /// this one, [`super::exp::exp_reduced`], whatever `L`).
        #[inline(always)]
        fn exp(self, x: f64) -> f64 {
            super::exp::exp(x)
        }
        /// e^x of every lane (the lane kernels' [`super::f64x8::exp`]).
        #[inline(always)]
        fn exp_lanes<const N: usize>(self, x: [f64; N]) -> [f64; N] {
            super::exp::exp_lanes(x)
        }
    }
    /// `L`'s sines, cosines and exponentials without their fallbacks to libm: each call notes in
    /// `in_range` whether its arguments were inside the ranges where the fast paths are tested
    /// ([`SinCos::sin_cos_reduced`], [`super::exp::exp_reduced`],
    /// [`super::exp::exp_lanes_reduced`]). A kernel computed with it stands only if `in_range` is
    /// still true after it; else its caller computes it again with `L`, whose fallbacks give those
    /// arguments libm's answers (and whatever the kernel wrote, such as jets, is written again).
    /// While it holds, every value is `L`'s to the bit; and the kernel has no call that it almost
    /// never makes (a call clobbers every vector register, so the compiler would keep the
    /// kernel's values on the stack around it).
    #[derive(Clone, Copy, Debug)]
    pub struct Speculative<'a, L> {
        lanes: L,
        in_range: &'a std::cell::Cell<bool>,
    }
    impl<'a, L: SinCos> Speculative<'a, L> {
        /// `lanes` noting into `in_range` (start it at true).
        #[inline(always)]
        pub fn new(lanes: L, in_range: &'a std::cell::Cell<bool>) -> Speculative<'a, L> {
            Speculative { lanes, in_range }
        }
        #[inline(always)]
        fn note(self, inside: bool) {
            self.in_range.set(self.in_range.get() & inside);
        }
    }
    impl<L: SinCos> SinCos for Speculative<'_, L> {
        #[inline(always)]
        fn sin_cos<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
            let (sin, cos, inside) = self.lanes.sin_cos_reduced(x);
            self.note(inside);
            (sin, cos)
        }
        #[inline(always)]
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            self.lanes.sin_cos_reduced(x)
        }
        #[inline(always)]
        fn exp(self, x: f64) -> f64 {
            let (e, inside) = super::exp::exp_reduced(x);
            self.note(inside);
            e
        }
        #[inline(always)]
        fn exp_lanes<const N: usize>(self, x: [f64; N]) -> [f64; N] {
            let (e, inside) = super::exp::exp_lanes_reduced(x);
            self.note(inside);
            e
        }
    }
    /// Lane by lane, on any target.
    #[derive(Clone, Copy, Debug, Default)]
    pub struct Portable;
    impl SinCos for Portable {
        #[inline(always)]
        #[allow(clippy::needless_range_loop)]
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            let mut sin = [0.0; N];
            let mut cos = [0.0; N];
            for i in 0..N {
                (sin[i], cos[i]) = reduced(x[i]);
            }
            (sin, cos, x.iter().all(|v| v.abs() < LIMIT))
        }
    }
    /// pi/2 in four parts: fdlibm's `pio2_1`, `pio2_2`, `pio2_3` (at most 33 significant bits)
    /// and `pio2_3t`, the rest.
    const PIO2: [f64; 4] = [
        1.5707963267341256,
        6.077100506303966e-11,
        2.0222662487111665e-21,
        8.4784276603689e-32,
    ];
    /// `__kernel_sin`'s coefficients of r^3, r^5, ..., r^13.
    const SIN: [f64; 6] = [
        -0.16666666666666632,
        0.00833333333332249,
        -0.0001984126982985795,
        2.7557313707070068e-06,
        -2.5050760253406863e-08,
        1.58969099521155e-10,
    ];
    /// `__kernel_cos`'s coefficients of r^4, r^6, ..., r^14.
    const COS: [f64; 6] = [
        0.0416666666666666,
        -0.001388888888887411,
        2.480158728947673e-05,
        -2.7557314351390663e-07,
        2.087572321298175e-09,
        -1.1359647557788195e-11,
    ];
    /// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer (ties to even)
    /// and leaves that integer in the low bits of the sum.
    const ROUND: f64 = 6755399441055744.0;
    /// The range where the reduction is tested (n below 2^16, well inside the |n| < 2^20 where
    /// n * part is exact); libm takes over beyond it.
    const LIMIT: f64 = 1.0e5;
    /// `(sin x, cos x)` for every lane of `x`, lane by lane (what [`Portable`] computes).
    #[inline(always)]
    pub fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        Portable.sin_cos(x)
    }
    /// Some lane is beyond [`LIMIT`], infinite or NaN: those lanes are libm's, the others as
    /// always (so that no lane depends on another). Returning arrays by value keeps the hot
    /// path's arrays out of memory.
    #[cold]
    #[inline(never)]
    #[allow(clippy::needless_range_loop)]
    fn sin_cos_mixed<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for i in 0..N {
            (sin[i], cos[i]) = if x[i].abs() < LIMIT {
                reduced(x[i])
            } else {
                x[i].sin_cos()
            };
        }
        (sin, cos)
    }
    /// `(sin x, cos x)` for |x| < [`LIMIT`].
    #[inline(always)]
    fn reduced(x: f64) -> (f64, f64) {
        let ax = x.abs();
        let t = ax * std::f64::consts::FRAC_2_PI + ROUND;
        let n = t - ROUND;
        let r = (((ax - n * PIO2[0]) - n * PIO2[1]) - n * PIO2[2]) - n * PIO2[3];
        let z = r * r;
        let w = z * z;
        let ps = SIN[1] + z * (SIN[2] + z * SIN[3]) + z * w * (SIN[4] + z * SIN[5]);
        let s = r + r * z * (SIN[0] + z * ps);
        let pc = z * (COS[0] + z * (COS[1] + z * COS[2]))
            + w * w * (COS[3] + z * (COS[4] + z * COS[5]));
        let half = 0.5 * z;
        let one_minus = 1.0 - half;
        let c = one_minus + (((1.0 - one_minus) - half) + z * pc);
        let q = t.to_bits();
        let (a, b) = if q & 1 == 1 { (c, s) } else { (s, c) };
        let sign_of_x = x.to_bits() & (1 << 63);
        (
            f64::from_bits(a.to_bits() ^ ((q & 2) << 62) ^ sign_of_x),
            f64::from_bits(b.to_bits() ^ ((q.wrapping_add(1) & 2) << 62)),
        )
    }
    /// The widest implementation every CPU of the target runs: [`Sse2`] on x86-64, [`Portable`]
    /// elsewhere. The kernels without an explicit choice use it.
    #[cfg(target_arch = "x86_64")]
    pub type Baseline = Sse2;
    /// The widest implementation every CPU of the target runs: [`Sse2`] on x86-64, [`Portable`]
    /// elsewhere. The kernels without an explicit choice use it.
    #[cfg(not(target_arch = "x86_64"))]
    pub type Baseline = Portable;
    /// Two lanes to a 128-bit register: SSE2, which every x86-64 CPU has.
    #[cfg(target_arch = "x86_64")]
    #[derive(Clone, Copy, Debug, Default)]
    pub struct Sse2;
    #[cfg(target_arch = "x86_64")]
    impl SinCos for Sse2 {
        #[inline(always)]
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m128d, N>(x) }
        }
    }
    /// Four lanes to a 256-bit register; a value of this type is proof that the CPU runs AVX2.
    #[cfg(target_arch = "x86_64")]
    #[derive(Clone, Copy, Debug)]
    pub struct Avx2(());
    #[cfg(target_arch = "x86_64")]
    impl Avx2 {
        /// `Some` if this CPU runs AVX2.
        pub fn new() -> Option<Avx2> {
            std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
        }
        /// # Safety
        /// The CPU must run AVX2 (for instance: the caller is compiled for it and only called
        /// where it runs).
        #[inline(always)]
        pub unsafe fn new_unchecked() -> Avx2 {
            Avx2(())
        }
    }
    #[cfg(target_arch = "x86_64")]
    impl SinCos for Avx2 {
        #[inline(always)]
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m256d, N>(x) }
        }
    }
    /// Eight lanes to a 512-bit register; a value of this type is proof that the CPU runs AVX-512 F.
    #[cfg(target_arch = "x86_64")]
    #[derive(Clone, Copy, Debug)]
    pub struct Avx512(());
    #[cfg(target_arch = "x86_64")]
    impl Avx512 {
        /// `Some` if this CPU runs AVX-512 F.
        pub fn new() -> Option<Avx512> {
            std::arch::is_x86_feature_detected!("avx512f").then_some(Avx512(()))
        }
        /// # Safety
        /// The CPU must run AVX-512 F (for instance: the caller is compiled for it and only called
        /// where it runs).
        #[inline(always)]
        pub unsafe fn new_unchecked() -> Avx512 {
            Avx512(())
        }
    }
    #[cfg(target_arch = "x86_64")]
    impl SinCos for Avx512 {
        #[inline(always)]
        fn sin_cos_reduced<const N: usize>(
            self,
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            unsafe { vector::reduced_in_registers::<std::arch::x86_64::__m512d, N>(x) }
        }
    }
    /// [`reduced`] for a register of lanes at once, operation for operation, over the register
    /// types of [`Sse2`], [`Avx2`] and [`Avx512`].
    #[cfg(target_arch = "x86_64")]
    mod vector {
        use super::{COS, LIMIT, PIO2, ROUND, SIN};
        use std::arch::x86_64::*;
        /// A register of doubles and the operations [`sin_cos_and_range`] needs; every method needs
        /// the CPU to run the register's instruction set (the callers' promise).
        pub(super) trait Register: Copy {
            const LANES: usize;
            /// The first `LANES` values of `x` (zero beyond its end), from registers: a load of
            /// an array filled just before would stall on its stores.
            unsafe fn from_lanes(x: &[f64]) -> Self;
            unsafe fn to_lanes(self, out: &mut [f64]);
            unsafe fn splat(c: f64) -> Self;
            unsafe fn add(self, b: Self) -> Self;
            unsafe fn sub(self, b: Self) -> Self;
            unsafe fn mul(self, b: Self) -> Self;
            unsafe fn and(self, b: Self) -> Self;
            unsafe fn and_not(self, b: Self) -> Self;
            unsafe fn xor(self, b: Self) -> Self;
            /// Whether every lane is below `limit` (false for NaN).
            unsafe fn all_below(self, limit: f64) -> bool;
            /// Per lane: `b` where the low bit of `q`'s lane is set, else `a`.
            unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self;
            /// Per lane: the lane's bit 1 moved to the sign bit.
            unsafe fn bit1_to_sign(q: Self) -> Self;
            /// Per lane: the lane plus one, as an integer.
            unsafe fn plus_one(q: Self) -> Self;
        }
        /// The reduction's values of `x`, `R::LANES` lanes at a time, and whether every lane was
        /// below [`LIMIT`] (see [`super::SinCos::sin_cos_reduced`]).
        ///
        /// # Safety
        /// The CPU must run `R`'s instruction set.
        #[inline(always)]
        pub(super) unsafe fn reduced_in_registers<R: Register, const N: usize>(
            x: [f64; N],
        ) -> ([f64; N], [f64; N], bool) {
            let mut sin = [0.0; N];
            let mut cos = [0.0; N];
            let mut inside = true;
            for start in (0..N).step_by(R::LANES) {
                let end = (start + R::LANES).min(N);
                let (s, c, all_below) = sin_cos_and_range(R::from_lanes(&x[start..end]));
                s.to_lanes(&mut sin[start..end]);
                c.to_lanes(&mut cos[start..end]);
                inside &= all_below;
            }
            (sin, cos, inside)
        }
        /// The reduction's `(sin x, cos x)` lane by lane, and whether every lane is below
        /// [`LIMIT`] (where they are the sine and cosine).
        #[inline(always)]
        unsafe fn sin_cos_and_range<R: Register>(x: R) -> (R, R, bool) {
            let k = |c| R::splat(c);
            let sign_bit = k(-0.0);
            let ax = sign_bit.and_not(x);
            let inside = ax.all_below(LIMIT);
            let t = ax.mul(k(std::f64::consts::FRAC_2_PI)).add(k(ROUND));
            let n = t.sub(k(ROUND));
            let r = ax
                .sub(n.mul(k(PIO2[0])))
                .sub(n.mul(k(PIO2[1])))
                .sub(n.mul(k(PIO2[2])))
                .sub(n.mul(k(PIO2[3])));
            let z = r.mul(r);
            let w = z.mul(z);
            let ps = k(SIN[1])
                .add(z.mul(k(SIN[2]).add(z.mul(k(SIN[3])))))
                .add(z.mul(w).mul(k(SIN[4]).add(z.mul(k(SIN[5])))));
            let s = r.add(r.mul(z).mul(k(SIN[0]).add(z.mul(ps))));
            let pc = z
                .mul(k(COS[0]).add(z.mul(k(COS[1]).add(z.mul(k(COS[2]))))))
                .add(
                    w.mul(w).mul(k(COS[3]).add(z.mul(k(COS[4]).add(z.mul(k(COS[5])))))),
                );
            let half = k(0.5).mul(z);
            let one_minus = k(1.0).sub(half);
            let c = one_minus.add(k(1.0).sub(one_minus).sub(half).add(z.mul(pc)));
            let a = R::select_odd(t, s, c);
            let b = R::select_odd(t, c, s);
            let sin = a.xor(R::bit1_to_sign(t)).xor(sign_bit.and(x));
            let cos = b.xor(R::bit1_to_sign(R::plus_one(t)));
            (sin, cos, inside)
        }
        impl Register for __m128d {
            const LANES: usize = 2;
            #[inline(always)]
            unsafe fn from_lanes(x: &[f64]) -> Self {
                let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
                _mm_set_pd(at(1), at(0))
            }
            #[inline(always)]
            unsafe fn to_lanes(self, out: &mut [f64]) {
                let mut all = [0.0; 2];
                _mm_storeu_pd(all.as_mut_ptr(), self);
                out.copy_from_slice(&all[..out.len()]);
            }
            #[inline(always)]
            unsafe fn splat(c: f64) -> Self {
                _mm_set1_pd(c)
            }
            #[inline(always)]
            unsafe fn add(self, b: Self) -> Self {
                _mm_add_pd(self, b)
            }
            #[inline(always)]
            unsafe fn sub(self, b: Self) -> Self {
                _mm_sub_pd(self, b)
            }
            #[inline(always)]
            unsafe fn mul(self, b: Self) -> Self {
                _mm_mul_pd(self, b)
            }
            #[inline(always)]
            unsafe fn and(self, b: Self) -> Self {
                _mm_and_pd(self, b)
            }
            #[inline(always)]
            unsafe fn and_not(self, b: Self) -> Self {
                _mm_andnot_pd(self, b)
            }
            #[inline(always)]
            unsafe fn xor(self, b: Self) -> Self {
                _mm_xor_pd(self, b)
            }
            #[inline(always)]
            unsafe fn all_below(self, limit: f64) -> bool {
                _mm_movemask_pd(_mm_cmplt_pd(self, _mm_set1_pd(limit))) == 0b11
            }
            #[inline(always)]
            unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
                let low = _mm_and_si128(_mm_castpd_si128(q), _mm_set1_epi64x(1));
                let odd = _mm_castsi128_pd(_mm_sub_epi64(_mm_setzero_si128(), low));
                _mm_or_pd(_mm_and_pd(odd, b), _mm_andnot_pd(odd, a))
            }
            #[inline(always)]
            unsafe fn bit1_to_sign(q: Self) -> Self {
                let bit = _mm_and_si128(_mm_castpd_si128(q), _mm_set1_epi64x(2));
                _mm_castsi128_pd(_mm_slli_epi64::<62>(bit))
            }
            #[inline(always)]
            unsafe fn plus_one(q: Self) -> Self {
                _mm_castsi128_pd(_mm_add_epi64(_mm_castpd_si128(q), _mm_set1_epi64x(1)))
            }
        }
        impl Register for __m256d {
            const LANES: usize = 4;
            #[inline(always)]
            unsafe fn from_lanes(x: &[f64]) -> Self {
                let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
                _mm256_set_pd(at(3), at(2), at(1), at(0))
            }
            #[inline(always)]
            unsafe fn to_lanes(self, out: &mut [f64]) {
                let mut all = [0.0; 4];
                _mm256_storeu_pd(all.as_mut_ptr(), self);
                out.copy_from_slice(&all[..out.len()]);
            }
            #[inline(always)]
            unsafe fn splat(c: f64) -> Self {
                _mm256_set1_pd(c)
            }
            #[inline(always)]
            unsafe fn add(self, b: Self) -> Self {
                _mm256_add_pd(self, b)
            }
            #[inline(always)]
            unsafe fn sub(self, b: Self) -> Self {
                _mm256_sub_pd(self, b)
            }
            #[inline(always)]
            unsafe fn mul(self, b: Self) -> Self {
                _mm256_mul_pd(self, b)
            }
            #[inline(always)]
            unsafe fn and(self, b: Self) -> Self {
                _mm256_and_pd(self, b)
            }
            #[inline(always)]
            unsafe fn and_not(self, b: Self) -> Self {
                _mm256_andnot_pd(self, b)
            }
            #[inline(always)]
            unsafe fn xor(self, b: Self) -> Self {
                _mm256_xor_pd(self, b)
            }
            #[inline(always)]
            unsafe fn all_below(self, limit: f64) -> bool {
                _mm256_movemask_pd(
                    _mm256_cmp_pd::<_CMP_LT_OQ>(self, _mm256_set1_pd(limit)),
                ) == 0b1111
            }
            #[inline(always)]
            unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
                let one = _mm256_set1_epi64x(1);
                let low = _mm256_and_si256(_mm256_castpd_si256(q), one);
                _mm256_blendv_pd(a, b, _mm256_castsi256_pd(_mm256_cmpeq_epi64(low, one)))
            }
            #[inline(always)]
            unsafe fn bit1_to_sign(q: Self) -> Self {
                let bit = _mm256_and_si256(
                    _mm256_castpd_si256(q),
                    _mm256_set1_epi64x(2),
                );
                _mm256_castsi256_pd(_mm256_slli_epi64::<62>(bit))
            }
            #[inline(always)]
            unsafe fn plus_one(q: Self) -> Self {
                _mm256_castsi256_pd(
                    _mm256_add_epi64(_mm256_castpd_si256(q), _mm256_set1_epi64x(1)),
                )
            }
        }
        impl Register for __m512d {
            const LANES: usize = 8;
            #[inline(always)]
            unsafe fn from_lanes(x: &[f64]) -> Self {
                let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
                _mm512_set_pd(at(7), at(6), at(5), at(4), at(3), at(2), at(1), at(0))
            }
            #[inline(always)]
            unsafe fn to_lanes(self, out: &mut [f64]) {
                let mut all = [0.0; 8];
                _mm512_storeu_pd(all.as_mut_ptr(), self);
                out.copy_from_slice(&all[..out.len()]);
            }
            #[inline(always)]
            unsafe fn splat(c: f64) -> Self {
                _mm512_set1_pd(c)
            }
            #[inline(always)]
            unsafe fn add(self, b: Self) -> Self {
                _mm512_add_pd(self, b)
            }
            #[inline(always)]
            unsafe fn sub(self, b: Self) -> Self {
                _mm512_sub_pd(self, b)
            }
            #[inline(always)]
            unsafe fn mul(self, b: Self) -> Self {
                _mm512_mul_pd(self, b)
            }
            #[inline(always)]
            unsafe fn and(self, b: Self) -> Self {
                _mm512_castsi512_pd(
                    _mm512_and_si512(_mm512_castpd_si512(self), _mm512_castpd_si512(b)),
                )
            }
            #[inline(always)]
            unsafe fn and_not(self, b: Self) -> Self {
                _mm512_castsi512_pd(
                    _mm512_andnot_si512(
                        _mm512_castpd_si512(self),
                        _mm512_castpd_si512(b),
                    ),
                )
            }
            #[inline(always)]
            unsafe fn xor(self, b: Self) -> Self {
                _mm512_castsi512_pd(
                    _mm512_xor_si512(_mm512_castpd_si512(self), _mm512_castpd_si512(b)),
                )
            }
            #[inline(always)]
            unsafe fn all_below(self, limit: f64) -> bool {
                _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self, _mm512_set1_pd(limit)) == 0xff
            }
            #[inline(always)]
            unsafe fn select_odd(q: Self, a: Self, b: Self) -> Self {
                let odd = _mm512_test_epi64_mask(
                    _mm512_castpd_si512(q),
                    _mm512_set1_epi64(1),
                );
                _mm512_mask_blend_pd(odd, a, b)
            }
            #[inline(always)]
            unsafe fn bit1_to_sign(q: Self) -> Self {
                let bit = _mm512_and_si512(_mm512_castpd_si512(q), _mm512_set1_epi64(2));
                _mm512_castsi512_pd(_mm512_slli_epi64::<62>(bit))
            }
            #[inline(always)]
            unsafe fn plus_one(q: Self) -> Self {
                _mm512_castsi512_pd(
                    _mm512_add_epi64(_mm512_castpd_si512(q), _mm512_set1_epi64(1)),
                )
            }
        }
    }
}
pub mod exp {
    //! The exponential for the emitted kernels, inline: a libm call spills every live vector
    //! register of the kernel around it, and an inline exp keeps them.
    //!
    //! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math` (tested
    //! there) and verbatim as a module of every generated file.
    //!
    //! Method (the table-driven scheme of Tang, ACM TOMS 1989, with 128 entries): x = (n + k/128)
    //! ln 2 + r with k in 0..128 and |r| <= ln 2 / 256; then e^x = 2^n 2^(k/128) e^r, where 2^(k/128)
    //! is a tabulated double plus a relative tail and e^r - 1 is its Taylor polynomial to r^5
    //! (truncation below 1e-18 relative). Below |x| = 700 the result is within 1 unit in the last
    //! place of libm's (tested); beyond that, for infinities and NaN it is libm's.
    /// ln 2 / 128 in two parts, the first of 36 significant bits (so m * part is exact for
    /// |m| < 2^17, which |x| < [`LIMIT`] ensures).
    const LN2_BY_128: [f64; 2] = [0.005415212348111709, 1.2864023111638346e-14];
    /// 128 / ln 2.
    const BY_LN2_128: f64 = 184.6649652337873;
    /// The double nearest 2^(k/128) (from `tools/exp_table.py`, 300-bit arithmetic).
    #[allow(clippy::approx_constant)]
    const SCALE: [f64; 128] = [
        1.0,
        1.0054299011128027,
        1.0108892860517005,
        1.016378314910953,
        1.0218971486541166,
        1.0274459491187637,
        1.0330248790212284,
        1.0386341019613787,
        1.0442737824274138,
        1.0499440858006872,
        1.0556451783605572,
        1.061377227289262,
        1.0671404006768237,
        1.0729348675259756,
        1.0787607977571199,
        1.0846183622133092,
        1.0905077326652577,
        1.0964290818163769,
        1.102382583307841,
        1.1083684117236787,
        1.1143867425958924,
        1.1204377524096067,
        1.1265216186082418,
        1.1326385195987192,
        1.1387886347566916,
        1.1449721444318042,
        1.1511892299529827,
        1.1574400736337511,
        1.1637248587775775,
        1.1700437696832502,
        1.1763969916502812,
        1.182784710984341,
        1.189207115002721,
        1.1956643920398273,
        1.202156731452703,
        1.2086843236265816,
        1.215247359980469,
        1.2218460329727576,
        1.22848053610687,
        1.2351510639369334,
        1.241857812073484,
        1.2486009771892048,
        1.255380757024691,
        1.2621973503942507,
        1.2690509571917332,
        1.275941778396392,
        1.2828700160787783,
        1.2898358734066657,
        1.2968395546510096,
        1.3038812651919358,
        1.3109612115247644,
        1.318079601266064,
        1.3252366431597413,
        1.3324325470831615,
        1.339667524053303,
        1.3469417862329458,
        1.3542555469368927,
        1.3616090206382248,
        1.3690024229745905,
        1.3764359707545302,
        1.383909881963832,
        1.3914243757719262,
        1.3989796725383112,
        1.4065759938190154,
        1.4142135623730951,
        1.4218926021691656,
        1.42961333839197,
        1.4373759974489824,
        1.4451808069770467,
        1.4530279958490526,
        1.460917794180647,
        1.4688504333369818,
        1.4768261459394993,
        1.4848451658727524,
        1.4929077282912648,
        1.5010140696264256,
        1.5091644275934228,
        1.5173590411982147,
        1.5255981507445384,
        1.533881997840956,
        1.5422108254079407,
        1.550584877685,
        1.559004400237837,
        1.567469639965553,
        1.5759808451078865,
        1.5845382652524937,
        1.593142151342267,
        1.6017927556826934,
        1.6104903319492543,
        1.6192351351948637,
        1.6280274218573478,
        1.6368674497669644,
        1.645755478153965,
        1.6546917676561943,
        1.6636765803267364,
        1.6727101796415966,
        1.681792830507429,
        1.6909247992693053,
        1.7001063537185235,
        1.709337763100463,
        1.718619298122478,
        1.7279512309618377,
        1.7373338352737062,
        1.746767386199169,
        1.7562521603732995,
        1.7657884359332727,
        1.7753764925265212,
        1.785016611318935,
        1.7947090750031072,
        1.804454167806624,
        1.8142521755003989,
        1.8241033854070534,
        1.8340080864093424,
        1.843966568958626,
        1.8539791250833855,
        1.864046048397789,
        1.8741676341103,
        1.8843441790323345,
        1.8945759815869656,
        1.9048633418176741,
        1.9152065613971474,
        1.925605943636125,
        1.9360617934922943,
        1.9465744175792332,
        1.9571441241754002,
        1.9677712232331759,
        1.978456026387951,
        1.9891988469672663,
    ];
    /// 2^(k/128) / SCALE[k] - 1, rounded.
    const TAIL: [f64; 128] = [
        0.0,
        9.447885451727066e-17,
        -1.507066976926039e-17,
        -5.679155082825012e-17,
        4.9997448722726326e-17,
        -4.823683599994895e-17,
        7.357846871247418e-18,
        5.773230223741951e-17,
        8.189317638195515e-17,
        5.326891139980878e-17,
        1.6665881442326747e-18,
        -1.128113245461828e-17,
        -7.402825309426177e-17,
        -3.578659767309563e-18,
        -6.170654745608695e-17,
        2.919139999949279e-17,
        -2.7939114859515733e-17,
        -5.399285355184285e-17,
        4.776959425256223e-17,
        -7.927701432338473e-17,
        9.341710609905046e-17,
        -5.534520675707472e-17,
        4.585670326662351e-17,
        2.8582430411116143e-17,
        7.826573258636076e-17,
        4.053626906769216e-17,
        2.823784425951061e-17,
        -7.882802262487991e-17,
        3.2904726646008416e-17,
        -1.5792094703347882e-18,
        4.721368121170128e-17,
        1.3045277096919659e-17,
        3.3484623336251524e-17,
        3.8611199774925664e-17,
        5.527550048505249e-17,
        -3.927184172445234e-17,
        -6.346552106729483e-17,
        -8.684417614865944e-17,
        -1.5456342819397733e-17,
        -8.70763476495455e-17,
        3.750854201303127e-17,
        -6.616854503526488e-17,
        -5.346099009198751e-18,
        -2.443726321015018e-17,
        2.1023049675215714e-18,
        7.771067937501065e-17,
        1.3357510088834541e-17,
        6.938291696959204e-17,
        1.9572585293112036e-17,
        6.632256961675804e-17,
        -5.478069123926778e-17,
        -4.140839310392624e-17,
        -2.1571477251208752e-17,
        -3.8287766552120535e-17,
        6.663804589232195e-17,
        2.3936187400285282e-17,
        5.68648095791174e-17,
        1.1264523354521684e-18,
        7.007875046906994e-17,
        -5.0119214278381254e-17,
        -4.8923067513522756e-17,
        -3.5260089953269434e-17,
        -6.872303720902018e-17,
        5.001446664133532e-18,
        -6.835808657661922e-17,
        -1.1307344092910212e-17,
        -8.416011634717156e-18,
        -2.9247977035436566e-17,
        -2.092304381843353e-17,
        -3.9778645875427124e-17,
        -3.833464968654295e-17,
        5.763611164480894e-17,
        -2.3591094770850053e-17,
        7.260074661098575e-17,
        9.50689710108796e-18,
        -4.272956133839906e-17,
        -6.735219232374683e-17,
        -2.8396044410430936e-17,
        -7.226635472101257e-17,
        5.786121003395918e-17,
        5.1548301170786783e-17,
        -9.416257568878152e-18,
        2.4253985766689806e-17,
        -6.604314051707707e-17,
        -6.432131775424189e-18,
        -1.2204007601863921e-17,
        -6.336161863401293e-17,
        -3.7800879246373815e-17,
        1.5341410053603723e-17,
        1.2932855580427452e-17,
        -4.123367330661149e-17,
        4.703083974463456e-17,
        -6.152602891550265e-17,
        5.827849326195279e-17,
        3.540948262646183e-17,
        -3.2741571320938764e-17,
        4.875160526227062e-17,
        -5.718569790077838e-17,
        -4.719539664590972e-18,
        -5.773451958805706e-17,
        -1.0772487078934056e-17,
        -6.221808618533911e-17,
        1.821405440362259e-17,
        -6.155536546227639e-17,
        1.685487290628973e-17,
        5.3581249177694816e-17,
        3.621615935336894e-17,
        8.588379527574144e-18,
        1.01562190116415e-17,
        -2.869134889187244e-17,
        -5.495118966122005e-17,
        -5.56965572431627e-17,
        1.790126907604513e-17,
        -3.2211766346200164e-17,
        5.265370768556274e-17,
        3.5089866402403033e-17,
        -3.266924100901318e-17,
        -4.3657593008079375e-17,
        1.7963932659833022e-17,
        3.4300925275214166e-17,
        -5.545065618639427e-17,
        -5.149009745457733e-17,
        5.336805878514151e-17,
        3.498978661192973e-17,
        4.5784915277060095e-17,
        -5.241934575393899e-17,
        2.0414278897578303e-17,
        4.124842848606488e-18,
    ];
    /// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer (ties to even)
    /// and leaves that integer in the low bits of the sum.
    const ROUND: f64 = 6755399441055744.0;
    /// A margin inside the range where 2^n stays normal (down to about -708) and e^x finite (up
    /// to about 709.8); libm takes over beyond it.
    const LIMIT: f64 = 700.0;
    /// e^x.
    #[inline(always)]
    pub fn exp(x: f64) -> f64 {
        if x.abs() < LIMIT { tabulated(x) } else { beyond(x) }
    }
    /// [`exp`] without the fallback to libm: the table's value, and whether |x| was below
    /// [`LIMIT`] (not for infinities and NaN), where it is [`exp`]'s to the bit.
    #[inline(always)]
    pub fn exp_reduced(x: f64) -> (f64, bool) {
        (tabulated(x), x.abs() < LIMIT)
    }
    /// [`exp_lanes`] without the fallback to libm: [`tabulated_lanes`], and whether every lane was
    /// below [`LIMIT`] (not for infinities and NaN), where it is `exp_lanes`'s to the bit.
    #[inline(always)]
    pub fn exp_lanes_reduced<const N: usize>(x: [f64; N]) -> ([f64; N], bool) {
        (tabulated_lanes(x), x.iter().all(|v| v.abs() < LIMIT))
    }
    /// [`exp`] of every lane: when every lane is below [`LIMIT`], [`tabulated`]'s operations on
    /// every lane ([`tabulated_lanes`]), else [`exp`] lane by lane.
    #[inline(always)]
    pub fn exp_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
        let mut out = [0.0; N];
        if x.iter().all(|v| v.abs() < LIMIT) {
            out = tabulated_lanes(x);
        } else {
            for (o, &x) in out.iter_mut().zip(&x) {
                *o = exp(x);
            }
        }
        out
    }
    /// e^x for |x| < [`LIMIT`]: x = m ln 2 / 128 + r.
    #[inline(always)]
    fn tabulated(x: f64) -> f64 {
        let t = x * BY_LN2_128 + ROUND;
        let m = t - ROUND;
        let r = (x - m * LN2_BY_128[0]) - m * LN2_BY_128[1];
        let bits = t.to_bits().wrapping_sub(ROUND.to_bits());
        let k = (bits & 127) as usize;
        let n = (bits as i64) >> 7;
        let scale = f64::from_bits(SCALE[k].to_bits().wrapping_add((n as u64) << 52));
        let r2 = r * r;
        let em1 = r + r2 * (0.5 + r * (1.0 / 6.0))
            + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
        scale + scale * (TAIL[k] + em1)
    }
    /// [`tabulated`] of every lane, its operations split into one loop per step (so that the
    /// compiler vectorises all but the table reads): the same operations on each lane in the
    /// same order.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn tabulated_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
        let mut t = [0.0; N];
        let mut r = [0.0; N];
        for i in 0..N {
            t[i] = x[i] * BY_LN2_128 + ROUND;
            let m = t[i] - ROUND;
            r[i] = (x[i] - m * LN2_BY_128[0]) - m * LN2_BY_128[1];
        }
        let mut scale = [0.0; N];
        let mut tail = [0.0; N];
        for i in 0..N {
            let bits = t[i].to_bits().wrapping_sub(ROUND.to_bits());
            let k = (bits & 127) as usize;
            let n = (bits as i64) >> 7;
            scale[i] = f64::from_bits(SCALE[k].to_bits().wrapping_add((n as u64) << 52));
            tail[i] = TAIL[k];
        }
        let mut out = [0.0; N];
        for i in 0..N {
            let r = r[i];
            let r2 = r * r;
            let em1 = r + r2 * (0.5 + r * (1.0 / 6.0))
                + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
            out[i] = scale[i] + scale[i] * (tail[i] + em1);
        }
        out
    }
    /// |x| >= [`LIMIT`], infinite or NaN.
    #[cold]
    #[inline(never)]
    fn beyond(x: f64) -> f64 {
        x.exp()
    }
    /// The table: `(SCALE, TAIL)`, for tests.
    pub fn table() -> (&'static [f64; 128], &'static [f64; 128]) {
        (&SCALE, &TAIL)
    }
}
pub mod powi {
    //! Whole powers with an exponent known only at run time (`c^(m-2)` for a model's integer
    //! parameter m), inline: `f64::powi` with a variable exponent is a call, which spills every
    //! live vector register of the kernel around it.
    //!
    //! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math` (tested
    //! there) and verbatim as a module of every generated file.
    /// x^n by squaring and multiplying from the exponent's lowest bit, the order of
    /// `compiler-builtins`' `__powidf2` (what `f64::powi` calls), so the results are the same to
    /// the bit (tested).
    #[inline(always)]
    pub fn powi(x: f64, n: i32) -> f64 {
        let mut e = n.unsigned_abs();
        let mut base = x;
        let mut r = 1.0;
        loop {
            if e & 1 == 1 {
                r *= base;
            }
            e >>= 1;
            if e == 0 {
                break;
            }
            base *= base;
        }
        if n < 0 { 1.0 / r } else { r }
    }
}
pub mod f64x8 {
    //! Eight f64 lanes, for the emitted kernels that advance eight points at once
    //! (`*_lanes_using`): every operation is the scalar one lane by lane (element-wise `+ - * /`,
    //! `sqrt`, negation; never a fused multiply-add), so each lane's result is the scalar kernel's
    //! to the bit, and LLVM turns the element-wise array operations into one 512-bit instruction
    //! where the caller is compiled for AVX-512 (two 256-bit ones for AVX2, four for SSE2).
    //! Eight, not four: the lane kernels are bound by their dependency chains, and eight
    //! independent lanes in one chain cut its cost a lane by 40 % (BENCHMARKS.md, "2026-12-24:
    //! issue 18, fifth round"). Hand-written: the portable SIMD crates either need nightly
    //! (`std::simd`) or do not promise the element-wise IEEE operations with no contraction.
    //!
    //! Like `sincos.rs`, this file is compiled twice: as a module of the crate `peristome-math`
    //! (tested there) and verbatim as a module of every generated file, beside `sincos`, `exp` and
    //! `powi`.
    use std::ops::{Add, Div, Mul, Neg, Sub};
    /// The number of lanes: one AVX-512 register of f64.
    pub const LANES: usize = 8;
    /// `[e(0), ..., e(7)]` with `$lane` bound to each lane's index, written out: a lane function
    /// applied over `iter_mut()` stays a loop of calls at the tests' `opt-level = 1` (with that and
    /// the operators over `iter_mut().zip`, the README's help examples took 80 s there, not 20 s).
    macro_rules! each_lane {
        ($lane:ident => $e:expr) => {
            [{ let $lane = 0; $e }, { let $lane = 1; $e }, { let $lane = 2; $e }, { let
            $lane = 3; $e }, { let $lane = 4; $e }, { let $lane = 5; $e }, { let $lane =
            6; $e }, { let $lane = 7; $e },]
        };
    }
    const _: () = assert!(LANES == 8, "`each_lane` writes out eight lanes");
    /// One f64 per lane.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    #[repr(transparent)]
    pub struct F64x8(pub [f64; LANES]);
    impl F64x8 {
        /// `x` in every lane.
        #[inline(always)]
        pub fn splat(x: f64) -> F64x8 {
            F64x8([x; LANES])
        }
        /// `f` lane by lane.
        #[inline(always)]
        pub fn map(self, f: impl Fn(f64) -> f64) -> F64x8 {
            let a = self.0;
            F64x8(each_lane!(l => f(a[l])))
        }
        /// `f(self, other)` lane by lane.
        #[inline(always)]
        pub fn map2(self, other: F64x8, f: impl Fn(f64, f64) -> f64) -> F64x8 {
            let (a, b) = (self.0, other.0);
            F64x8(each_lane!(l => f(a[l], b[l])))
        }
        /// The square root of every lane (correctly rounded, like `f64::sqrt`).
        #[inline(always)]
        pub fn sqrt(self) -> F64x8 {
            self.map(f64::sqrt)
        }
        /// `powi::powi` of every lane, its exponent the lane of `n` cast to `i32`: the same
        /// multiplications in the same order in each lane (squaring and multiplying from the
        /// exponent's lowest bit); a lane whose exponent has run out of bits only squares its base
        /// further, which its result never reads.
        #[inline(always)]
        #[allow(clippy::needless_range_loop)]
        pub fn powi(self, n: F64x8) -> F64x8 {
            let n = n.0;
            let mut m = [0i32; LANES];
            for i in 0..LANES {
                m[i] = n[i] as i32;
            }
            let n = m;
            let mut e = [0u32; LANES];
            for i in 0..LANES {
                e[i] = n[i].unsigned_abs();
            }
            let mut base = self.0;
            let mut r = [1.0; LANES];
            loop {
                for i in 0..LANES {
                    r[i] = if e[i] & 1 == 1 { r[i] * base[i] } else { r[i] };
                    e[i] >>= 1;
                }
                if e == [0; LANES] {
                    break;
                }
                for b in &mut base {
                    *b *= *b;
                }
            }
            for i in 0..LANES {
                if n[i] < 0 {
                    r[i] = 1.0 / r[i];
                }
            }
            F64x8(r)
        }
    }
    impl From<f64> for F64x8 {
        #[inline(always)]
        fn from(x: f64) -> F64x8 {
            F64x8::splat(x)
        }
    }
    /// `(sin x, cos x)` of every lane of `K` values by `lanes`, as one call over their
    /// `N = LANES K` lanes (so that an implementation filling whole registers sees them all); each
    /// lane's result does not depend on the others (see [`super::sincos`]).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    pub fn sin_cos<L: super::sincos::SinCos, const K: usize, const N: usize>(
        lanes: L,
        x: [F64x8; K],
    ) -> ([F64x8; K], [F64x8; K]) {
        const { assert!(N == LANES * K, "N is the number of lanes of K values") };
        let mut flat = [0.0; N];
        for (k, v) in x.iter().enumerate() {
            flat[LANES * k..LANES * (k + 1)].copy_from_slice(&v.0);
        }
        let (sin, cos) = super::sincos::SinCos::sin_cos(lanes, flat);
        let mut s = [F64x8::default(); K];
        let mut c = [F64x8::default(); K];
        for k in 0..K {
            s[k].0.copy_from_slice(&sin[LANES * k..LANES * (k + 1)]);
            c[k].0.copy_from_slice(&cos[LANES * k..LANES * (k + 1)]);
        }
        (s, c)
    }
    /// `exp::exp` of every lane, as `lanes` computes it ([`super::sincos::SinCos::exp_lanes`]): the
    /// same operations as the scalar function lane by lane (see [`super::exp::exp_lanes`]).
    #[inline(always)]
    pub fn exp<L: super::sincos::SinCos>(lanes: L, x: F64x8) -> F64x8 {
        F64x8(lanes.exp_lanes(x.0))
    }
    macro_rules! binary {
        ($trait:ident, $method:ident, $op:tt, $assign:tt) => {
            impl $trait for F64x8 { type Output = F64x8; #[inline(always)] fn $method
            (self, b : F64x8) -> F64x8 { let mut a = self.0; for l in 0..LANES { a[l]
            $assign b.0[l]; } F64x8(a) } } impl $trait < f64 > for F64x8 { type Output =
            F64x8; #[inline(always)] fn $method (self, b : f64) -> F64x8 { self $op
            F64x8::splat(b) } } impl $trait < F64x8 > for f64 { type Output = F64x8;
            #[inline(always)] fn $method (self, b : F64x8) -> F64x8 { F64x8::splat(self)
            $op b } }
        };
    }
    binary!(Add, add, +, +=);
    binary!(Sub, sub, -, -=);
    binary!(Mul, mul, *, *=);
    binary!(Div, div, /, /=);
    impl Neg for F64x8 {
        type Output = F64x8;
        #[inline(always)]
        fn neg(self) -> F64x8 {
            self.map(|x| -x)
        }
    }
}

/// What the kernels read and what the model declares, as typed data: the runtime fills
/// the inputs from [`interface::INPUTS`] and checks configs against the declarations.
pub mod interface {
    /// One input of the kernels.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Input {
        /// Derivative `order` of the declared function `function` of s.
        Jet { function: &'static str, order: u32 },
        /// The arc length of the base curve (x(s), y(s)).
        ArcLength,
        /// A declared scalar.
        Constant(&'static str),
        /// The sine of a declared scalar, computed once per surface.
        Sin(&'static str),
        /// The cosine of a declared scalar, computed once per surface.
        Cos(&'static str),
    }
    /// A scalar the model declares.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct Constant {
        pub name: &'static str,
        /// Declared with `integer_parameter()`: a whole number.
        pub integer: bool,
    }
    /// The inputs, in the order of `INPUT_FIELDS`.
    pub const INPUTS: &[Input] = &[
        Input::Constant("a"),
        Input::Constant("r"),
        Input::Constant("g"),
        Input::Cos("phi"),
        Input::Sin("phi"),
    ];
    /// The functions of s the model declares, in declaration order.
    pub const FUNCTIONS: &[&str] = &[];
    /// The scalars the model declares, in declaration order.
    pub const CONSTANTS: &[Constant] = &[
        Constant {
            name: "a",
            integer: false,
        },
        Constant {
            name: "r",
            integer: false,
        },
        Constant {
            name: "phi",
            integer: false,
        },
        Constant {
            name: "g",
            integer: false,
        },
    ];
    /// (input index, scalar): the input that no kernel reads while the scalar is 0.
    pub const IDLE_WHEN_ZERO: &[(usize, &str)] = &[];
}
