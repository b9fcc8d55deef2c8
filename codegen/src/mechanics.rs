//! Point-mass mechanics on a parametric surface P(u, v) written over a moving frame: tangents,
//! metric, normal, dry-friction ratio, Euler-Lagrange accelerations and energy, as kernels.
//!
//! The model must bind two variables (the first two declared: u, then v), a vector `P`, fixed
//! vectors `e_x`, `e_y`, `e_z` (the Cartesian axes, gravity along `-e_z`) and a scalar `g`.
//! The accelerations come from the tangential part of Newton's law, with the second derivatives
//! of `P` (the Christoffel terms of the first kind as `P_i . P_jk`).

use crate::back::emit::{Kernel, Module};
use crate::expr::frame::Vector;
use crate::expr::node::{Id, SymId};
use crate::expr::simplify::Simplifier;
use crate::front::model::Model;

/// A model that lacks what the mechanics needs.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SurfaceError {
    #[error("the model declares {0} variable(s); a surface needs two, `let s = variable(); let theta = variable();`")]
    Variables(usize),
    #[error("the model has no frame; declare one with `let [T, N, B] = frame(s, rates);`")]
    NoFrame,
    #[error("the model must define `{0}` as a vector")]
    MissingVector(&'static str),
    #[error("`{0}` must be declared with `fixed(..)`: it is a constant direction")]
    NotFixed(&'static str),
    #[error("the model must define the scalar `{0}`")]
    MissingScalar(&'static str),
}

/// The derived quantities of a surface model, all simplified, before emission.
#[derive(Clone, Debug)]
pub struct Surface {
    pub u: SymId,
    pub v: SymId,
    /// Velocity symbols `udot`, `vdot` (parameters created for the accelerations).
    pub u_dot: SymId,
    pub v_dot: SymId,
    pub position: Vector,
    pub cartesian: [Id; 3],
    /// The Cartesian axes e_x, e_y, e_z by their frame components, as the model declares
    /// them.
    pub axes: [Vector; 3],
    pub p_u: Vector,
    pub p_v: Vector,
    pub g11: Id,
    pub g12: Id,
    pub g22: Id,
    pub sqrt_det: Id,
    /// `P_u x P_v`, not normalised.
    pub cross: Vector,
    pub normal: Vector,
    pub ez_n: Id,
    pub friction: Id,
    /// The Euler-Lagrange right-hand sides `-Gamma_i - g dP_z/dq_i` (before the 2x2 solve).
    pub rhs: [Id; 2],
    pub accel: [Id; 2],
    pub energy: Id,
}

fn vector(model: &Model, name: &'static str) -> Result<Vector, SurfaceError> {
    model.vector(name).ok_or(SurfaceError::MissingVector(name))
}

/// A Cartesian axis: a vector whose derivatives in both variables vanish.
fn axis(
    model: &mut Model,
    name: &'static str,
    frame: &crate::expr::frame::Frame,
    vars: [SymId; 2],
) -> Result<Vector, SurfaceError> {
    let v = vector(model, name)?;
    for w in vars {
        let d = model.graph.vdiff(v, w, frame);
        if d.c.iter().any(|&c| model.graph.as_num(c) != Some(0.0)) {
            return Err(SurfaceError::NotFixed(name));
        }
    }
    Ok(v)
}

impl Surface {
    /// Derives every quantity from the model's `P`, `e_x`, `e_y`, `e_z` and `g`.
    pub fn derive(model: &mut Model) -> Result<Surface, SurfaceError> {
        let vars = model.variables();
        if vars.len() != 2 {
            return Err(SurfaceError::Variables(vars.len()));
        }
        let (u, v) = (vars[0], vars[1]);
        let frame = model.frame.clone().ok_or(SurfaceError::NoFrame)?;
        let p = vector(model, "P")?;
        let axes = [
            axis(model, "e_x", &frame, [u, v])?,
            axis(model, "e_y", &frame, [u, v])?,
            axis(model, "e_z", &frame, [u, v])?,
        ];
        let grav = model.scalar("g").ok_or(SurfaceError::MissingScalar("g"))?;
        let names = [
            format!("{}dot", model.graph.symbol(u).name),
            format!("{}dot", model.graph.symbol(v).name),
        ];
        let g = &mut model.graph;
        let u_dot = g.parameter(&names[0]);
        let v_dot = g.parameter(&names[1]);
        // One simplifier for everything: what is committed is computed anyway, so later
        // choices are costed against it (tangents before the metric, the metric before its
        // derivatives).
        let mut simp = Simplifier::new();
        let position = Vector::new(p.c.map(|c| simp.simplify(g, c)));
        let p_u = g.vdiff(position, u, &frame);
        let p_u = Vector::new(p_u.c.map(|c| simp.simplify(g, c)));
        let p_v = g.vdiff(position, v, &frame);
        let p_v = Vector::new(p_v.c.map(|c| simp.simplify(g, c)));
        for c in p_u.c.iter().chain(&p_v.c) {
            simp.commit(g, *c);
        }
        let mut s = |g: &mut crate::expr::graph::Graph, x: Id| {
            let x = simp.simplify(g, x);
            simp.commit(g, x);
            x
        };
        let cartesian = axes.map(|a| {
            let d = g.dot(position, a);
            s(g, d)
        });
        let g11 = g.dot(p_u, p_u);
        let g11 = s(g, g11);
        let g12 = g.dot(p_u, p_v);
        let g12 = s(g, g12);
        let g22 = g.dot(p_v, p_v);
        let g22 = s(g, g22);
        let cross = g.cross(p_u, p_v);
        let cross = Vector::new(cross.c.map(|c| s(g, c)));
        let a = g.mul(&[g11, g22]);
        let b = g.pown(g12, 2.0);
        let det = g.sub(a, b);
        let det = s(g, det);
        let sqrt_det = g.sqrt(det);
        let inv = g.pown(sqrt_det, -1.0);
        let normal = g.vscale(inv, cross);
        let ez_cross = g.dot(axes[2], cross);
        let ez_cross = s(g, ez_cross);
        let ez_n = g.mul(&[ez_cross, inv]);
        // F/N = sqrt(1 - (e_z.n)^2) / |e_z.n| = sqrt(det - (e_z.c)^2) / |e_z.c| with c = P_u x P_v.
        let ez_c2 = g.pown(ez_cross, 2.0);
        let tangential = g.sub(det, ez_c2);
        let tangential = g.sqrt(tangential);
        let abs = g.call1(crate::expr::node::Func::Abs, ez_cross);
        let friction = g.div(tangential, abs);

        let pz = cartesian[2];
        // The tangential part of Newton's law: with q = (u, v) and r = P(q), r'' = P_i q_i'' + a
        // where a = P_uu u'^2 + 2 P_uv u'v' + P_vv v'^2, and the normal force has no tangential
        // component, so P_i . (P_j q_j'' + a + g e_z) = 0: G q'' = r with r_i = -P_i . (a + g e_z).
        // (These dot products are the Christoffel terms of the first kind plus gravity's
        // gradient; taken from the second derivatives they need fewer operations than from
        // derivatives of the metric: 321 against 380 on the peristome.)
        let (ud, vd) = (g.sym(u_dot), g.sym(v_dot));
        let ud2 = g.pown(ud, 2.0);
        let vd2 = g.pown(vd, 2.0);
        let udvd = g.mul(&[ud, vd]);
        let two = g.num(2.0);
        let mut second = |g: &mut crate::expr::graph::Graph, t: Vector, w: SymId| {
            let d = g.vdiff(t, w, &frame);
            Vector::new(d.c.map(|c| s(g, c)))
        };
        let p_uu = second(g, p_u, u);
        let p_uv = second(g, p_u, v);
        let p_vv = second(g, p_v, v);
        let two_udvd = g.mul(&[two, udvd]);
        let a_uu = g.vscale(ud2, p_uu);
        let a_uv = g.vscale(two_udvd, p_uv);
        let a_vv = g.vscale(vd2, p_vv);
        let gravity = g.vscale(grav, axes[2]);
        let a = g.vadd(a_uu, a_uv);
        let a = g.vadd(a, a_vv);
        let w = g.vadd(a, gravity);
        let r1 = g.dot(p_u, w);
        let r1 = g.neg(r1);
        let r2 = g.dot(p_v, w);
        let r2 = g.neg(r2);
        // The 2x2 solve in closed form.
        let inv_det = g.pown(det, -1.0);
        let t1 = g.mul(&[g22, r1]);
        let t2 = g.mul(&[g12, r2]);
        let n1 = g.sub(t1, t2);
        let t3 = g.mul(&[g11, r2]);
        let t4 = g.mul(&[g12, r1]);
        let n2 = g.sub(t3, t4);
        let accel = [g.mul(&[n1, inv_det]), g.mul(&[n2, inv_det])];
        // E = (1/2) q'^T G q' + g P_z
        let k1 = g.mul(&[g11, ud2]);
        let k2 = g.mul(&[two, g12, udvd]);
        let k3 = g.mul(&[g22, vd2]);
        let kinetic = g.add(&[k1, k2, k3]);
        let half = g.num(0.5);
        let kinetic = g.mul(&[half, kinetic]);
        let potential = g.mul(&[grav, pz]);
        let energy = g.add(&[kinetic, potential]);
        // Common factors out, output by output, each costed against those before it.
        let mut fac = Simplifier::new();
        let mut f = |g: &mut crate::expr::graph::Graph, x: Id| {
            let y = fac.factor(g, x);
            fac.commit(g, y);
            y
        };
        let p_u = Vector::new(p_u.c.map(|c| f(g, c)));
        let p_v = Vector::new(p_v.c.map(|c| f(g, c)));
        let [g11, g12, g22, sqrt_det] = [g11, g12, g22, sqrt_det].map(|x| f(g, x));
        let cross = Vector::new(cross.c.map(|c| f(g, c)));
        let normal = Vector::new(normal.c.map(|c| f(g, c)));
        let [ez_n, friction] = [ez_n, friction].map(|x| f(g, x));
        let rhs = [r1, r2].map(|x| f(g, x));
        let accel = accel.map(|x| f(g, x));
        let energy = f(g, energy);
        let position = Vector::new(position.c.map(|c| f(g, c)));
        let cartesian = cartesian.map(|x| f(g, x));
        Ok(Surface {
            u,
            v,
            u_dot,
            v_dot,
            position,
            cartesian,
            axes,
            p_u,
            p_v,
            g11,
            g12,
            g22,
            sqrt_det,
            cross,
            normal,
            ez_n,
            friction,
            rhs,
            accel,
            energy,
        })
    }

    /// The kernels the runtime calls, in one module.
    pub fn module(&self, header: &str) -> Module {
        let pos = [self.u, self.v];
        let vel = [self.u, self.v, self.u_dot, self.v_dot];
        let comps = |prefix: &str, x: &Vector| -> Vec<(String, Id)> {
            ["t", "n", "b"]
                .iter()
                .zip(x.c)
                .map(|(k, c)| (format!("{prefix}_{k}"), c))
                .collect()
        };
        let kernel =
            |name: &str, ty: &str, doc: &str, args: &[SymId], outputs: Vec<(String, Id)>| Kernel {
                name: name.into(),
                output_type: ty.into(),
                doc: doc.into(),
                args: args.to_vec(),
                outputs,
                // The batched integrator calls accel at eight points at once.
                lanes: name == "accel",
                // The area's quadrature (the metric) and the fold check (the tangents and the
                // metric): eight thetas at one s.
                lanes_of: matches!(name, "metric" | "tangents").then_some(self.v),
            };
        let mut position = comps("p", &self.position);
        position.extend(
            ["x", "y", "z"]
                .iter()
                .zip(self.cartesian)
                .map(|(k, c)| (k.to_string(), c)),
        );
        let mut tangents = comps("ps", &self.p_u);
        tangents.extend(comps("pt", &self.p_v));
        let mut normal = comps("n", &self.normal);
        normal.push(("ez_n".into(), self.ez_n));
        normal.push(("friction".into(), self.friction));
        Module {
            header: header.into(),
            input_type: "Jets".into(),
            kernels: vec![
                kernel(
                    "position",
                    "Position",
                    "Position: frame components (t, n, b) and Cartesian (x, y, z).",
                    &pos,
                    position,
                ),
                kernel(
                    "tangents",
                    "Tangents",
                    "Tangent vectors P_s and P_theta in frame components.",
                    &pos,
                    tangents,
                ),
                kernel(
                    "axes",
                    "Axes",
                    "The Cartesian axes e_x, e_y, e_z by their frame components (t, n, b).",
                    &pos,
                    ["x", "y", "z"]
                        .iter()
                        .zip(&self.axes)
                        .flat_map(|(axis, e)| comps(&format!("e{axis}"), e))
                        .collect(),
                ),
                kernel(
                    "metric",
                    "Metric",
                    "Metric G_ij and the area element sqrt(det G).",
                    &pos,
                    vec![
                        ("g11".into(), self.g11),
                        ("g12".into(), self.g12),
                        ("g22".into(), self.g22),
                        ("sqrt_det".into(), self.sqrt_det),
                    ],
                ),
                kernel(
                    "normal",
                    "Normal",
                    "Unit normal n, e_z . n and the dry-friction ratio F/N.",
                    &pos,
                    normal,
                ),
                kernel(
                    "accel",
                    "Accel",
                    "Accelerations (s'', theta'') of a point mass on the frictionless surface.",
                    &vel,
                    vec![
                        ("sdd".into(), self.accel[0]),
                        ("thetadd".into(), self.accel[1]),
                    ],
                ),
                kernel(
                    "energy",
                    "Energy",
                    "Energy E = (1/2) q'^T G q' + g P_z (conserved along trajectories).",
                    &vel,
                    vec![("e".into(), self.energy)],
                ),
            ],
        }
    }

    /// The eight quantities of the op-count target (G11, G12, G22, the three components of
    /// P_s x P_theta, the two Euler-Lagrange right-hand sides), as one kernel for counting.
    pub fn target_kernel(&self) -> Kernel {
        let mut outputs = vec![
            ("g11".to_string(), self.g11),
            ("g12".to_string(), self.g12),
            ("g22".to_string(), self.g22),
        ];
        outputs.extend(
            ["c_t", "c_n", "c_b"]
                .iter()
                .zip(self.cross.c)
                .map(|(k, c)| (k.to_string(), c)),
        );
        outputs.push(("rhs1".into(), self.rhs[0]));
        outputs.push(("rhs2".into(), self.rhs[1]));
        Kernel {
            name: "target".into(),
            output_type: "Target".into(),
            doc: "The op-count target set.".into(),
            args: vec![self.u, self.v, self.u_dot, self.v_dot],
            outputs,
            lanes: false,
            lanes_of: None,
        }
    }
}
