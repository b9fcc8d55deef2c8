//! Re-checks a model's kernels against finite differences at random points of a surface: the
//! Cartesian axes for orthonormality, the tangents against central differences of the position, the metric against dot products of
//! those, the normal against their cross product, the accelerations against the Euler-Lagrange
//! equations built from central differences of the metric and the height, and the energy
//! against its definition. For a user who has just edited a model file.

use peristome_runtime::{Lcg, Surface, SurfaceKernels};
use serde::Serialize;

/// The worst relative error of one kernel and where it occurred.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Worst {
    pub kernel: &'static str,
    pub relative_error: f64,
    pub s: f64,
    pub theta: f64,
}

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn scale(a: V3, k: f64) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// A vector given by its frame components in Cartesian components, from the Cartesian axes
/// by their frame components (the model's `axes` kernel).
fn to_cartesian(axes: &[V3; 3], c: V3) -> V3 {
    axes.map(|e| dot(c, e))
}

/// The central-difference step in s at `s`: `h`, or less on a ribbed surface, where the rib
/// term cos(omega lambda)^m changes at the rate m omega alpha and central differences err by
/// about (m omega alpha h)^2; the step keeps that product at 1e-4.
fn step_in_s(surface: &Surface, s: f64, h: f64) -> f64 {
    match &surface.config.ribs {
        Some(r) if r.height != 0.0 => {
            let rate = f64::from(r.sharpness) * r.wavenumber * surface.curve.speed(s);
            h.min(1e-4 / rate.max(1e-300))
        }
        _ => h,
    }
}

/// Checks `points` random points (and velocities) of `surface`; returns the worst relative
/// error of each kernel.
pub fn verify(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    points: usize,
    seed: u64,
) -> Vec<Worst> {
    let mut rng = Lcg(seed);
    let (s1, sn) = (surface.s1(), surface.sn());
    let g = surface.config.dynamics.gravity;
    let mut jets = vec![0.0; surface.len()];
    let mut at = |s: f64| -> Vec<f64> {
        surface.fill(s, &mut jets);
        jets.clone()
    };
    let names = ["axes", "tangents", "metric", "normal", "accel", "energy"];
    let mut worst: Vec<Worst> = names
        .iter()
        .map(|k| Worst {
            kernel: k,
            ..Worst::default()
        })
        .collect();
    let h_theta = 1e-5;
    for _ in 0..points {
        // Interior points, so that s +- h stays on the surface.
        let s = s1 + (sn - s1) * (0.02 + 0.96 * rng.next_f64());
        let (t1, t2) = surface.edges(s);
        let theta = t1 + (t2 - t1) * rng.next_f64();
        let (sd, td) = (2.0 * rng.next_f64() - 1.0, 2.0 * rng.next_f64() - 1.0);
        let h = step_in_s(surface, s, h_theta);
        let j0 = at(s);
        let (jp, jm) = (at(s + h), at(s - h));
        let pos = |j: &[f64], s: f64, t: f64| kernels.position(j, s, t).cartesian;
        let ps = scale(sub(pos(&jp, s + h, theta), pos(&jm, s - h, theta)), 0.5 / h);
        let pt = scale(
            sub(pos(&j0, s, theta + h_theta), pos(&j0, s, theta - h_theta)),
            0.5 / h_theta,
        );
        let fr = kernels.axes(&j0, s, theta);
        let tangents = kernels.tangents(&j0, s, theta);
        let mut record = |k: usize, error: f64| {
            if error.is_nan() || error > worst[k].relative_error {
                worst[k] = Worst {
                    kernel: names[k],
                    relative_error: error,
                    s,
                    theta,
                };
            }
        };
        // The axes are orthonormal and right-handed (e_x x e_y = e_z); whether they turn with
        // the frame as the model says is what the tangents' check below sees.
        let gram = (0..3)
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .map(|(i, k)| (dot(fr[i], fr[k]) - if i == k { 1.0 } else { 0.0 }).abs())
            .fold(0.0, f64::max);
        record(0, gram.max(norm(sub(cross(fr[0], fr[1]), fr[2]))));
        let e_s = norm(sub(to_cartesian(&fr, tangents.ps), ps)) / norm(ps);
        let e_t = norm(sub(to_cartesian(&fr, tangents.pt), pt)) / norm(pt);
        record(1, e_s.max(e_t));
        let m = kernels.metric(&j0, s, theta);
        let (g11, g12, g22) = (dot(ps, ps), dot(ps, pt), dot(pt, pt));
        let size = g11.max(g22);
        let e_m = [
            (m.g11 - g11),
            (m.g12 - g12),
            (m.g22 - g22),
            (m.sqrt_det - (g11 * g22 - g12 * g12).sqrt()),
        ]
        .iter()
        .map(|d| d.abs())
        .fold(0.0, f64::max)
            / size;
        record(2, e_m);
        let c = cross(ps, pt);
        let unit = scale(c, 1.0 / norm(c));
        let n = to_cartesian(&fr, kernels.normal(&j0, s, theta).n);
        record(3, norm(sub(n, unit)));
        // Euler-Lagrange from the metric and the height: G q'' = -(dG/dt) q' + (1/2) q'^T dG/dq q' - g dz/dq.
        let metric = |j: &[f64], s: f64, t: f64| {
            let m = kernels.metric(j, s, t);
            [[m.g11, m.g12], [m.g12, m.g22]]
        };
        let d = |a: [[f64; 2]; 2], b: [[f64; 2]; 2], h: f64| {
            let mut out = [[0.0; 2]; 2];
            for i in 0..2 {
                for k in 0..2 {
                    out[i][k] = (a[i][k] - b[i][k]) * 0.5 / h;
                }
            }
            out
        };
        let g_s = d(metric(&jp, s + h, theta), metric(&jm, s - h, theta), h);
        let g_t = d(
            metric(&j0, s, theta + h_theta),
            metric(&j0, s, theta - h_theta),
            h_theta,
        );
        let q = [sd, td];
        let quad = |a: [[f64; 2]; 2]| {
            q[0] * q[0] * a[0][0] + 2.0 * q[0] * q[1] * a[0][1] + q[1] * q[1] * a[1][1]
        };
        let z_s = (pos(&jp, s + h, theta)[2] - pos(&jm, s - h, theta)[2]) * 0.5 / h;
        let z_t =
            (pos(&j0, s, theta + h_theta)[2] - pos(&j0, s, theta - h_theta)[2]) * 0.5 / h_theta;
        let mut rhs = [0.0; 2];
        for (i, (grad, z)) in [(quad(g_s), z_s), (quad(g_t), z_t)].into_iter().enumerate() {
            let dgdt_q: f64 = (0..2)
                .map(|k| (g_s[i][k] * sd + g_t[i][k] * td) * q[k])
                .sum();
            rhs[i] = -dgdt_q + 0.5 * grad - g * z;
        }
        let gm = metric(&j0, s, theta);
        let det = gm[0][0] * gm[1][1] - gm[0][1] * gm[0][1];
        let expected = [
            (gm[1][1] * rhs[0] - gm[0][1] * rhs[1]) / det,
            (gm[0][0] * rhs[1] - gm[0][1] * rhs[0]) / det,
        ];
        let a = kernels.accel(&j0, s, theta, sd, td);
        let size = expected[0].abs().max(expected[1].abs()).max(1.0);
        record(
            4,
            (a[0] - expected[0]).abs().max((a[1] - expected[1]).abs()) / size,
        );
        let e = kernels.energy(&j0, s, theta, sd, td);
        let expected = 0.5 * quad(gm) + g * pos(&j0, s, theta)[2];
        record(5, (e - expected).abs() / expected.abs().max(1.0));
    }
    worst
}
