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
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn position(inp: &Jets, s: f64, theta: f64) -> Position {
    let (sin0, cos0) = sincos::sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = v0 - inp.a;
    let v2 = inp.r * sin0[0];
    let v3 = -sin0[1];
    let v4 = v1 * v3;
    let v5 = cos0[1] * inp._cos_phi;
    let v6 = v1 * v5;
    let v7 = -inp._sin_phi;
    let v8 = v2 * v7;
    let v9 = v6 + v8;
    let v10 = cos0[1] * inp._sin_phi;
    let v11 = v1 * v10;
    let v12 = v2 * inp._cos_phi;
    let v13 = v11 + v12;
    Position {
        p_t: 0.0,
        p_n: v1,
        p_b: v2,
        x: v4,
        y: v9,
        z: v13,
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
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn tangents(inp: &Jets, _s: f64, theta: f64) -> Tangents {
    let (sin0, cos0) = sincos::sin_cos([theta]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = inp.r * sin0[0];
    let v3 = -v2;
    Tangents {
        ps_t: v1,
        ps_n: 0.0,
        ps_b: 0.0,
        pt_t: 0.0,
        pt_n: v3,
        pt_b: v0,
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
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn metric(inp: &Jets, _s: f64, theta: f64) -> Metric {
    let (_, cos0) = sincos::sin_cos([theta]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = v1 * v1;
    let v3 = inp.r * inp.r;
    let v4 = inp.r * v1;
    let v5 = v4 * v4;
    let v6 = v5.sqrt();
    Metric {
        g11: v2,
        g12: 0.0,
        g22: v3,
        sqrt_det: v6,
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
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn normal(inp: &Jets, s: f64, theta: f64) -> Normal {
    let (sin0, cos0) = sincos::sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = inp.r * v1;
    let v3 = v2 * v2;
    let v4 = v3.sqrt();
    let v5 = 1.0 / v4;
    let v6 = v0 * v1;
    let v7 = v5 * v6;
    let v8 = -v7;
    let v9 = v2 * v5;
    let v10 = sin0[0] * v9;
    let v11 = -v10;
    let v12 = cos0[1] * inp._sin_phi;
    let v13 = v6 * v12;
    let v14 = v2 * sin0[0];
    let v15 = inp._cos_phi * v14;
    let v16 = v13 + v15;
    let v17 = v5 * v16;
    let v18 = -v17;
    let v19 = v16 * v16;
    let v20 = v3 - v19;
    let v21 = v20.sqrt();
    let v22 = -v16;
    let v23 = v22.abs();
    let v24 = 1.0 / v23;
    let v25 = v21 * v24;
    Normal {
        n_t: 0.0,
        n_n: v8,
        n_b: v11,
        ez_n: v18,
        friction: v25,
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
#[inline(always)]
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn accel(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Accel {
    let (sin0, cos0) = sincos::sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = inp.r * sin0[0];
    let v3 = v1 * v2;
    let v4 = sdot * v3;
    let v5 = thetadot * v4;
    let v6 = sin0[1] * inp._sin_phi;
    let v7 = v1 * inp.g;
    let v8 = v6 * v7;
    let v9 = v5 * 2.0;
    let v10 = v8 + v9;
    let v11 = v1 * v1;
    let v12 = v10 / v11;
    let v13 = -v12;
    let v14 = sdot * sdot;
    let v15 = v3 * v14;
    let v16 = inp._sin_phi * cos0[1];
    let v17 = v2 * v16;
    let v18 = v0 * inp._cos_phi;
    let v19 = v17 - v18;
    let v20 = inp.g * v19;
    let v21 = v15 + v20;
    let v22 = inp.r * inp.r;
    let v23 = v21 / v22;
    Accel { sdd: v13, thetadd: v23 }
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
#[allow(
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::let_and_return,
    non_snake_case
)]
pub fn energy(inp: &Jets, s: f64, theta: f64, sdot: f64, thetadot: f64) -> Energy {
    let (sin0, cos0) = sincos::sin_cos([theta, s]);
    let v0 = inp.r * cos0[0];
    let v1 = inp.a - v0;
    let v2 = v1 * sdot;
    let v3 = v2 * v2;
    let v4 = inp.r * thetadot;
    let v5 = v4 * v4;
    let v6 = cos0[1] * inp._sin_phi;
    let v7 = v1 * v6;
    let v8 = inp.r * sin0[0];
    let v9 = inp._cos_phi * v8;
    let v10 = v7 - v9;
    let v11 = inp.g * v10;
    let v12 = v3 * 0.5;
    let v13 = v5 * 0.5;
    let v14 = v12 + v13;
    let v15 = v14 - v11;
    Energy { e: v15 }
}
mod sincos {
    //! Sine and cosine of several arguments at once, lane by lane, for the emitted kernels: one
    //! call in place of a libm call per argument, which keeps the kernel's registers live (a libm call
    //! spills every vector register) and lets the compiler run the lanes side by side.
    //!
    //! This file is compiled twice: as a module of the code generator (where its tests live) and,
    //! verbatim, as a private module of every generated file that calls it (see `emit.rs`), so that
    //! generated code stays self-contained.
    //!
    //! Method: fdlibm's (Sun Microsystems, 1993): the argument is reduced by the nearest multiple
    //! n pi/2, with pi/2 split in three parts of at most 33 bits (so n * part is exact for
    //! |n| < 2^20) and a fourth for the rest, so that the remainder is right to the last place
    //! even beside a multiple of pi/2; the sine and cosine of the remainder |r| <= pi/4 come from
    //! fdlibm's minimax polynomials `__kernel_sin` and `__kernel_cos` (without their correction
    //! for the remainder's own rounding); the quadrant n mod 4 swaps and negates them. Below
    //! |x| = 1e5 the result is within 2 units in the last place of libm's (tested); a lane beyond
    //! that, infinite or NaN is libm's own answer, and the other lanes do not depend on it.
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
    /// Beyond this the reduction loses accuracy (n * part is no longer exact); libm takes over.
    const LIMIT: f64 = 1.0e5;
    /// `(sin x, cos x)` for every lane of `x`.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    pub fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        if !x.iter().all(|v| v.abs() < LIMIT) {
            return sin_cos_mixed(x);
        }
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for i in 0..N {
            (sin[i], cos[i]) = reduced(x[i]);
        }
        (sin, cos)
    }
    /// Some lane is beyond [`LIMIT`], infinite or NaN: those lanes are libm's, the others as
    /// always (so that no lane depends on another).
    #[cold]
    #[inline(never)]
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
}
