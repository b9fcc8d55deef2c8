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
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn position(inp: &Jets, s: f64, theta: f64) -> Position {
    let v0 = theta.cos();
    let v1 = inp.r * v0;
    let v2 = v1 - inp.a;
    let v3 = theta.sin();
    let v4 = inp.r * v3;
    let v5 = s.sin();
    let v6 = -v5;
    let v7 = v2 * v6;
    let v8 = s.cos();
    let v9 = v8 * inp._cos_phi;
    let v10 = v2 * v9;
    let v11 = -inp._sin_phi;
    let v12 = v4 * v11;
    let v13 = v10 + v12;
    let v14 = v8 * inp._sin_phi;
    let v15 = v2 * v14;
    let v16 = v4 * inp._cos_phi;
    let v17 = v15 + v16;
    Position {
        p_t: 0.0,
        p_n: v2,
        p_b: v4,
        x: v7,
        y: v13,
        z: v17,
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
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn tangents(inp: &Jets, _s: f64, theta: f64) -> Tangents {
    let v0 = theta.cos();
    let v1 = inp.r * v0;
    let v2 = inp.a - v1;
    let v3 = theta.sin();
    let v4 = inp.r * v3;
    let v5 = -v4;
    Tangents {
        ps_t: v2,
        ps_n: 0.0,
        ps_b: 0.0,
        pt_t: 0.0,
        pt_n: v5,
        pt_b: v1,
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
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn metric(inp: &Jets, _s: f64, theta: f64) -> Metric {
    let v0 = theta.cos();
    let v1 = inp.r * v0;
    let v2 = inp.a - v1;
    let v3 = v2 * v2;
    let v4 = inp.r * inp.r;
    let v5 = inp.r * v2;
    let v6 = v5 * v5;
    let v7 = v6.sqrt();
    Metric {
        g11: v3,
        g12: 0.0,
        g22: v4,
        sqrt_det: v7,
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
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn normal(inp: &Jets, s: f64, theta: f64) -> Normal {
    let v0 = theta.cos();
    let v1 = inp.r * v0;
    let v2 = inp.a - v1;
    let v3 = inp.r * v2;
    let v4 = v3 * v3;
    let v5 = v4.sqrt();
    let v6 = 1.0 / v5;
    let v7 = v1 * v2;
    let v8 = v6 * v7;
    let v9 = -v8;
    let v10 = theta.sin();
    let v11 = v3 * v6;
    let v12 = v10 * v11;
    let v13 = -v12;
    let v14 = s.cos();
    let v15 = v14 * inp._sin_phi;
    let v16 = v7 * v15;
    let v17 = v3 * v10;
    let v18 = inp._cos_phi * v17;
    let v19 = v16 + v18;
    let v20 = v6 * v19;
    let v21 = -v20;
    let v22 = -v19;
    let v23 = v22 * v22;
    let v24 = v4 - v23;
    let v25 = v24.sqrt();
    let v26 = v22.abs();
    let v27 = 1.0 / v26;
    let v28 = v25 * v27;
    Normal {
        n_t: 0.0,
        n_n: v9,
        n_b: v13,
        ez_n: v21,
        friction: v28,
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
/// Cost: 28 ops: 4 add, 14 mul, 2 div, 1 neg, 3 pow, 2 cos, 2 sin.
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn accel(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Accel {
    let v0 = theta.sin();
    let v1 = theta.cos();
    let v2 = inp.r * v1;
    let v3 = inp.a - v2;
    let v4 = inp.r * v0;
    let v5 = v3 * v4;
    let v6 = sdot * v5;
    let v7 = thetadot * v6;
    let v8 = s.sin();
    let v9 = v8 * inp._sin_phi;
    let v10 = v3 * inp.g;
    let v11 = v9 * v10;
    let v12 = v7 * 2.0;
    let v13 = v11 + v12;
    let v14 = v3 * v3;
    let v15 = v13 / v14;
    let v16 = -v15;
    let v17 = sdot * sdot;
    let v18 = v5 * v17;
    let v19 = s.cos();
    let v20 = inp._sin_phi * v19;
    let v21 = v4 * v20;
    let v22 = v2 * inp._cos_phi;
    let v23 = v22 - v21;
    let v24 = inp.g * v23;
    let v25 = v18 - v24;
    let v26 = inp.r * inp.r;
    let v27 = v25 / v26;
    Accel { sdd: v16, thetadd: v27 }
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
/// Cost: 20 ops: 5 add, 10 mul, 0 div, 0 neg, 2 pow, 2 cos, 1 sin.
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn energy(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Energy {
    let v0 = theta.cos();
    let v1 = inp.r * v0;
    let v2 = inp.a - v1;
    let v3 = v2 * sdot;
    let v4 = v3 * v3;
    let v5 = inp.r * thetadot;
    let v6 = v5 * v5;
    let v7 = v1 - inp.a;
    let v8 = s.cos();
    let v9 = v8 * inp._sin_phi;
    let v10 = v7 * v9;
    let v11 = theta.sin();
    let v12 = inp.r * v11;
    let v13 = inp._cos_phi * v12;
    let v14 = v10 + v13;
    let v15 = inp.g * v14;
    let v16 = v4 * 0.5;
    let v17 = v6 * 0.5;
    let v18 = v15 + v16;
    let v19 = v17 + v18;
    Energy { e: v19 }
}
