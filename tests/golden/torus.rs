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
    /// `phi`
    pub phi: f64,
    /// `g`
    pub g: f64,
}
/// The fields of the inputs struct, in declaration order.
pub const INPUT_FIELDS: &[&str] = &["a", "r", "phi", "g"];
impl Jets {
    /// The inputs from values in [`INPUT_FIELDS`] order.
    #[inline]
    pub fn from_fields(v: &[f64; 4]) -> Jets {
        Jets {
            a: v[0],
            r: v[1],
            phi: v[2],
            g: v[3],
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
pub const POSITION_INPUTS: &[&str] = &["a", "r", "phi"];
/// Position: frame components (t, n, b) and Cartesian (x, y, z).
///
/// Cost: 20 ops: 3 add, 9 mul, 0 div, 2 neg, 0 pow, 3 cos, 3 sin.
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
    let v9 = inp.phi.cos();
    let v10 = v8 * v9;
    let v11 = v2 * v10;
    let v12 = inp.phi.sin();
    let v13 = -v12;
    let v14 = v4 * v13;
    let v15 = v11 + v14;
    let v16 = v8 * v12;
    let v17 = v2 * v16;
    let v18 = v4 * v9;
    let v19 = v17 + v18;
    Position {
        p_t: 0.0,
        p_n: v2,
        p_b: v4,
        x: v7,
        y: v15,
        z: v19,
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
pub const NORMAL_INPUTS: &[&str] = &["a", "r", "phi"];
/// Unit normal n, e_z . n and the dry-friction ratio F/N.
///
/// Cost: 31 ops: 3 add, 12 mul, 2 div, 4 neg, 4 pow, 1 abs, 3 cos, 2 sin.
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
    let v15 = inp.phi.sin();
    let v16 = v14 * v15;
    let v17 = v7 * v16;
    let v18 = inp.phi.cos();
    let v19 = v3 * v10;
    let v20 = v18 * v19;
    let v21 = v17 + v20;
    let v22 = v6 * v21;
    let v23 = -v22;
    let v24 = -v21;
    let v25 = v24 * v24;
    let v26 = v4 - v25;
    let v27 = v26.sqrt();
    let v28 = v24.abs();
    let v29 = 1.0 / v28;
    let v30 = v27 * v29;
    Normal {
        n_t: 0.0,
        n_n: v9,
        n_b: v13,
        ez_n: v23,
        friction: v30,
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
pub const ACCEL_INPUTS: &[&str] = &["a", "r", "phi", "g"];
/// Accelerations (s'', theta'') of a point mass on the frictionless surface.
///
/// Cost: 30 ops: 4 add, 14 mul, 2 div, 1 neg, 3 pow, 3 cos, 3 sin.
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
    let v9 = inp.phi.sin();
    let v10 = v8 * v9;
    let v11 = v3 * inp.g;
    let v12 = v10 * v11;
    let v13 = v7 * 2.0;
    let v14 = v12 + v13;
    let v15 = v3 * v3;
    let v16 = v14 / v15;
    let v17 = -v16;
    let v18 = sdot * sdot;
    let v19 = v5 * v18;
    let v20 = s.cos();
    let v21 = v9 * v20;
    let v22 = v4 * v21;
    let v23 = inp.phi.cos();
    let v24 = v2 * v23;
    let v25 = v24 - v22;
    let v26 = inp.g * v25;
    let v27 = v19 - v26;
    let v28 = inp.r * inp.r;
    let v29 = v27 / v28;
    Accel { sdd: v17, thetadd: v29 }
}
/// Outputs of [`energy`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Energy {
    pub e: f64,
}
/// The inputs [`energy`] reads.
pub const ENERGY_INPUTS: &[&str] = &["a", "r", "phi", "g"];
/// Energy E = (1/2) q'^T G q' + g P_z (conserved along trajectories).
///
/// Cost: 22 ops: 5 add, 10 mul, 0 div, 0 neg, 2 pow, 3 cos, 2 sin.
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
    let v7 = s.cos();
    let v8 = inp.phi.sin();
    let v9 = v7 * v8;
    let v10 = v1 - inp.a;
    let v11 = v9 * v10;
    let v12 = inp.phi.cos();
    let v13 = theta.sin();
    let v14 = inp.r * v12;
    let v15 = v13 * v14;
    let v16 = v11 + v15;
    let v17 = inp.g * v16;
    let v18 = v4 * 0.5;
    let v19 = v6 * 0.5;
    let v20 = v17 + v18;
    let v21 = v19 + v20;
    Energy { e: v21 }
}
