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
/// Outputs of [`position`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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
/// Cost: 22 ops: 3 add, 11 mul, 0 div, 2 neg, 0 pow, 3 cos, 3 sin.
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
    let v7 = v6 * v2;
    let v8 = s.cos();
    let v9 = inp.phi.cos();
    let v10 = v8 * v9;
    let v11 = v10 * v2;
    let v12 = inp.phi.sin();
    let v13 = -v12;
    let v14 = inp.r * v13;
    let v15 = v14 * v3;
    let v16 = v11 + v15;
    let v17 = v8 * v12;
    let v18 = v17 * v2;
    let v19 = inp.r * v9;
    let v20 = v19 * v3;
    let v21 = v18 + v20;
    Position {
        p_t: 0.0,
        p_n: v2,
        p_b: v4,
        x: v7,
        y: v16,
        z: v21,
    }
}
/// Outputs of [`tangents`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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
/// Cost: 7 ops: 1 add, 2 mul, 0 div, 0 neg, 3 pow, 1 cos.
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
    let v5 = v3 * v4;
    let v6 = v5.sqrt();
    Metric {
        g11: v3,
        g12: 0.0,
        g22: v4,
        sqrt_det: v6,
    }
}
/// Outputs of [`normal`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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
/// Cost: 33 ops: 3 add, 12 mul, 4 div, 3 neg, 5 pow, 1 abs, 3 cos, 2 sin.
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
    let v3 = v1 * v2;
    let v4 = v2 * v2;
    let v5 = inp.r * inp.r;
    let v6 = v4 * v5;
    let v7 = v6.sqrt();
    let v8 = v3 / v7;
    let v9 = -v8;
    let v10 = theta.sin();
    let v11 = inp.r * v10;
    let v12 = v11 * v2;
    let v13 = v12 / v7;
    let v14 = -v13;
    let v15 = s.cos();
    let v16 = inp.phi.sin();
    let v17 = v15 * v16;
    let v18 = inp.r * v17;
    let v19 = v18 * v0;
    let v20 = v19 * v2;
    let v21 = inp.phi.cos();
    let v22 = inp.r * v21;
    let v23 = v22 * v10;
    let v24 = v23 * v2;
    let v25 = -v20;
    let v26 = v25 - v24;
    let v27 = v26 / v7;
    let v28 = v26 * v26;
    let v29 = v6 - v28;
    let v30 = v29.sqrt();
    let v31 = v26.abs();
    let v32 = v30 / v31;
    Normal {
        n_t: 0.0,
        n_n: v9,
        n_b: v14,
        ez_n: v27,
        friction: v32,
    }
}
/// Outputs of [`accel`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Accel {
    pub sdd: f64,
    pub thetadd: f64,
}
/// The inputs [`accel`] reads.
pub const ACCEL_INPUTS: &[&str] = &["a", "r", "phi", "g"];
/// Accelerations (s'', theta'') of a point mass on the frictionless surface.
///
/// Cost: 36 ops: 5 add, 18 mul, 2 div, 2 neg, 3 pow, 3 cos, 3 sin.
#[inline]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn accel(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Accel {
    let v0 = 2.0 * inp.r;
    let v1 = theta.sin();
    let v2 = v0 * v1;
    let v3 = theta.cos();
    let v4 = inp.r * v3;
    let v5 = inp.a - v4;
    let v6 = v2 * v5;
    let v7 = v6 * sdot;
    let v8 = v7 * thetadot;
    let v9 = s.sin();
    let v10 = inp.phi.sin();
    let v11 = v9 * v10;
    let v12 = inp.g * v11;
    let v13 = v4 - inp.a;
    let v14 = v12 * v13;
    let v15 = v8 - v14;
    let v16 = v5 * v5;
    let v17 = v15 / v16;
    let v18 = -v17;
    let v19 = inp.r * v1;
    let v20 = v19 * v5;
    let v21 = sdot * sdot;
    let v22 = v20 * v21;
    let v23 = s.cos();
    let v24 = v23 * v10;
    let v25 = inp.r * v24;
    let v26 = v25 * v1;
    let v27 = inp.phi.cos();
    let v28 = inp.r * v27;
    let v29 = v28 * v3;
    let v30 = v29 - v26;
    let v31 = inp.g * v30;
    let v32 = v31 - v22;
    let v33 = inp.r * inp.r;
    let v34 = v32 / v33;
    let v35 = -v34;
    Accel { sdd: v18, thetadd: v35 }
}
/// Outputs of [`energy`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    pub e: f64,
}
/// The inputs [`energy`] reads.
pub const ENERGY_INPUTS: &[&str] = &["a", "r", "phi", "g"];
/// Energy E = (1/2) q'^T G q' + g P_z (conserved along trajectories).
///
/// Cost: 23 ops: 5 add, 9 mul, 0 div, 0 neg, 4 pow, 3 cos, 2 sin.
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
    let v3 = v2 * v2;
    let v4 = sdot * sdot;
    let v5 = v3 * v4;
    let v6 = inp.r * inp.r;
    let v7 = thetadot * thetadot;
    let v8 = v6 * v7;
    let v9 = v5 + v8;
    let v10 = 0.5 * v9;
    let v11 = s.cos();
    let v12 = inp.phi.sin();
    let v13 = v11 * v12;
    let v14 = v1 - inp.a;
    let v15 = v13 * v14;
    let v16 = inp.phi.cos();
    let v17 = inp.r * v16;
    let v18 = theta.sin();
    let v19 = v17 * v18;
    let v20 = v15 + v19;
    let v21 = inp.g * v20;
    let v22 = v10 + v21;
    Energy { e: v22 }
}
