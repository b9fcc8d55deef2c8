//! Every kernel of a surface model at one point of a model config (what `peristome probe`
//! prints, and the Python package's `Surface.probe`).

use peristome_runtime::Surface;
use serde::Serialize;

use crate::loaded::Loaded;

/// Every kernel at one point and velocity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Probe {
    pub config: String,
    pub model: String,
    pub s: f64,
    pub theta: f64,
    pub sdot: f64,
    pub thetadot: f64,
    pub theta1: f64,
    pub theta2: f64,
    /// P in frame components (T, N, B) and Cartesian (x, y, z).
    pub p_frame: [f64; 3],
    pub p_cartesian: [f64; 3],
    pub g11: f64,
    pub g12: f64,
    pub g22: f64,
    pub sqrt_det_g: f64,
    /// Unit normal in frame components.
    pub normal: [f64; 3],
    pub ez_dot_n: f64,
    pub friction_ratio: f64,
    pub sdd: f64,
    pub thetadd: f64,
    pub energy: f64,
}

/// The kernels of `loaded`'s model at (s, theta) with velocity (sdot, thetadot) on `surface`
/// (a surface of `loaded`, not checked for folds: a probe is how one looks at a doubtful
/// surface). Fails when s is outside the knots.
pub fn probe(
    loaded: &Loaded,
    surface: &Surface,
    s: f64,
    theta: f64,
    sdot: f64,
    thetadot: f64,
) -> anyhow::Result<Probe> {
    let file = &loaded.file;
    let kernels = loaded.kernels();
    let knots = &surface.config.parameters.s;
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    anyhow::ensure!(
        (lo..=hi).contains(&s),
        "--s {s} is outside the surface: the knots of {file} run from {lo} to {hi}"
    );
    // Off the edges the formulas still evaluate, but the point is not on the peristome:
    // refused like a trajectory's start.
    let (t1, t2) = surface.edges(s);
    anyhow::ensure!(
        (t1..=t2).contains(&theta),
        "--theta {theta} is outside the surface: at s = {s} it runs from theta1 = {t1} to \
         theta2 = {t2}"
    );
    let mut jets = vec![0.0; surface.len()];
    surface.fill(s, &mut jets);
    let t = theta;
    let p = kernels.position(&jets, s, t);
    let m = kernels.metric(&jets, s, t);
    let n = kernels.normal(&jets, s, t);
    let [sdd, thetadd] = kernels.accel(&jets, s, t, sdot, thetadot);
    Ok(Probe {
        config: file.clone(),
        model: loaded.model.name.to_string(),
        s,
        theta: t,
        sdot,
        thetadot,
        theta1: surface.edges(s).0,
        theta2: surface.edges(s).1,
        p_frame: p.frame,
        p_cartesian: p.cartesian,
        g11: m.g11,
        g12: m.g12,
        g22: m.g22,
        sqrt_det_g: m.sqrt_det,
        normal: n.n,
        ez_dot_n: n.ez_n,
        friction_ratio: n.friction,
        sdd,
        thetadd,
        energy: kernels.energy(&jets, s, t, sdot, thetadot),
    })
}
