//! Frame algebra: with the Frenet rules, d/ds of a vector given in {T, N, B} must agree with
//! finite differences of the same vector in Cartesian coordinates, for a concrete plane curve.

use peristome_codegen::{Env, Model, Vector};

/// A tilted plane curve with its Frenet frame, a vector field over it and a fixed direction.
const MODEL: &str = "
let s = variable();
let phi = parameter();
let x = function(s);
let y = function(s);
let q = function(s);
let r = function(s);
let alpha = sqrt(diff(x, s).powi(2) + diff(y, s).powi(2));
let kappa = (diff(x, s) * diff(diff(y, s), s) - diff(diff(x, s), s) * diff(y, s)) / alpha.powi(3);
let [T, N, B] = frame(s, [[0.0, alpha * kappa, 0.0], [-alpha * kappa, 0.0, 0.0], [0.0, 0.0, 0.0]]);
let e_z = fixed(sin(phi) * diff(y, s) / alpha, sin(phi) * diff(x, s) / alpha, cos(phi));
let e_z_components = vector(sin(phi) * diff(y, s) / alpha, sin(phi) * diff(x, s) / alpha, cos(phi));
let V = q * T + r * N + q * r * B + sin(r) * e_z;
let dV = diff(V, s);
let ddV = diff(dV, s);
let d_e_z = diff(e_z_components, s);
let W = cross(T, N);
";

/// Ellipse x = a sin s, y = -b cos s and the fields q = sin 2s, r = exp(s / 3): jets by hand.
struct Curve {
    a: f64,
    b: f64,
    phi: f64,
}

impl Curve {
    fn jets(&self, s: f64) -> [[f64; 4]; 4] {
        let (a, b) = (self.a, self.b);
        let x = [a * s.sin(), a * s.cos(), -a * s.sin(), -a * s.cos()];
        let y = [-b * s.cos(), b * s.sin(), b * s.cos(), -b * s.sin()];
        let t = 2.0 * s;
        let q = [t.sin(), 2.0 * t.cos(), -4.0 * t.sin(), -8.0 * t.cos()];
        let e = (s / 3.0).exp();
        let r = [e, e / 3.0, e / 9.0, e / 27.0];
        [x, y, q, r]
    }

    /// The frame of docs/configs.md (with -y' in the first slot of N), in Cartesian coordinates.
    fn frame(&self, s: f64) -> [[f64; 3]; 3] {
        let [x, y, _, _] = self.jets(s);
        let al = x[1].hypot(y[1]);
        let (c, sn) = (self.phi.cos(), self.phi.sin());
        [
            [x[1] / al, c * y[1] / al, sn * y[1] / al],
            [-y[1] / al, c * x[1] / al, sn * x[1] / al],
            [0.0, -sn, c],
        ]
    }

    /// V(s) in Cartesian coordinates, computed without the DAG.
    fn field(&self, s: f64) -> [f64; 3] {
        let [_, _, q, r] = self.jets(s);
        let [t, n, b] = self.frame(s);
        let ez = [0.0, 0.0, 1.0];
        std::array::from_fn(|i| q[0] * t[i] + r[0] * n[i] + q[0] * r[0] * b[i] + r[0].sin() * ez[i])
    }
}

fn env(m: &Model, c: &Curve, s: f64) -> Env {
    let mut env = Env::new(&m.graph);
    let jets = c.jets(s);
    for (name, jet) in ["x", "y", "q", "r"].iter().zip(jets) {
        for (k, v) in jet.iter().enumerate() {
            let sym_name = format!("{name}{}", "'".repeat(k));
            if let Some(sym) = m.graph.symbol_named(&sym_name) {
                env.set(sym, *v);
            }
        }
    }
    env.set(m.variable("s").unwrap(), s);
    env.set(m.graph.symbol_named("phi").unwrap(), c.phi);
    env
}

fn cartesian(m: &Model, v: Vector, c: &Curve, s: f64) -> [f64; 3] {
    let comps = m.graph.eval_many(&v.c, &env(m, c, s));
    let f = c.frame(s);
    std::array::from_fn(|i| (0..3).map(|k| comps[k] * f[k][i]).sum())
}

fn curves() -> Vec<Curve> {
    vec![
        Curve {
            a: 1.0,
            b: 1.5,
            phi: 0.5,
        },
        Curve {
            a: 2.0,
            b: 0.7,
            phi: 1.2,
        },
        Curve {
            a: 0.8,
            b: 0.8,
            phi: 0.0,
        },
    ]
}

#[test]
fn derivative_of_frame_vector_matches_cartesian_finite_difference() {
    let mut m = Model::parse(MODEL, "frame").unwrap_or_else(|e| panic!("{e}"));
    let dv = m.vector("dV").unwrap();
    let ddv = m.vector("ddV").unwrap();
    let _ = &mut m;
    for c in curves() {
        for s in [0.2, 1.0, 1.7, 2.9] {
            let h = 1e-5;
            let (vp, vm, v0) = (c.field(s + h), c.field(s - h), c.field(s));
            let got = cartesian(&m, dv, &c, s);
            let got2 = cartesian(&m, ddv, &c, s);
            for i in 0..3 {
                let fd = (vp[i] - vm[i]) / (2.0 * h);
                assert!(
                    (got[i] - fd).abs() < 1e-8,
                    "dV[{i}] at s={s}: {} vs {fd}",
                    got[i]
                );
                let fd2 = (vp[i] - 2.0 * v0[i] + vm[i]) / (h * h);
                assert!(
                    (got2[i] - fd2).abs() < 1e-4,
                    "ddV[{i}] at s={s}: {} vs {fd2}",
                    got2[i]
                );
            }
        }
    }
}

#[test]
fn fixed_direction_is_e_z_and_its_components_are_consistent() {
    let m = Model::parse(MODEL, "frame").unwrap();
    let ez = m.vector("e_z").unwrap();
    let d = m.vector("d_e_z").unwrap();
    for c in curves() {
        for s in [0.3, 1.4, 2.5] {
            let e = cartesian(&m, ez, &c, s);
            for (i, want) in [0.0, 0.0, 1.0].iter().enumerate() {
                assert!((e[i] - want).abs() < 1e-14, "e_z[{i}] = {}", e[i]);
            }
            // Differentiating the declared components with the frame rules gives zero.
            let dz = m.graph.eval_many(&d.c, &env(&m, &c, s));
            assert!(dz.iter().all(|v| v.abs() < 1e-13), "{dz:?}");
        }
    }
}

#[test]
fn cross_product_of_frame_is_right_handed() {
    let m = Model::parse(MODEL, "frame").unwrap();
    let w = m.vector("W").unwrap();
    let b = m.vector("B").unwrap();
    assert_eq!(w.c, b.c, "T x N must be B symbolically");
    for c in curves() {
        let f = c.frame(0.9);
        let cross = [
            f[0][1] * f[1][2] - f[0][2] * f[1][1],
            f[0][2] * f[1][0] - f[0][0] * f[1][2],
            f[0][0] * f[1][1] - f[0][1] * f[1][0],
        ];
        for i in 0..3 {
            assert!((cross[i] - f[2][i]).abs() < 1e-14);
        }
    }
}

#[test]
fn non_antisymmetric_rates_are_rejected() {
    let src = "let s = variable();\nlet k = parameter();\nlet [T, N, B] = frame(s, [[0.0, k, 0.0], [k, 0.0, 0.0], [0.0, 0.0, 0.0]]);";
    let e = Model::parse(src, "bad.model").unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.message.contains("antisymmetric"), "{e}");
}
