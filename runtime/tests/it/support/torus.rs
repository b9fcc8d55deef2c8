//! A hand-written torus kernel and its model config, for runtime tests that need a surface with
//! a known metric: G11 = (R - r cos theta)^2, G12 = 0, G22 = r^2.

use peristome_runtime::{
    Input, Interface, Metric, ModelConfig, Normal, Position, SurfaceKernels, Tangents,
};

/// A hand-written torus kernel: the base curve is a circle of radius R = |(x, y)|, the tube
/// radius is r0; no tilt, flare or rotation.
pub struct Torus;

impl Torus {
    fn parts(jets: &[f64], theta: f64) -> (f64, f64, f64) {
        let (r, x, y) = (jets[0], jets[1], jets[2]);
        let big = x.hypot(y);
        (big, r, big - r * theta.cos())
    }
}

/// What the hand-written torus reads: r0, x and y at s. It declares the peristome's functions
/// so that the peristome's configs fit it.
pub static INTERFACE: Interface = Interface {
    name: "hand-written torus",
    inputs: &[
        Input::Jet {
            function: "r0",
            order: 0,
        },
        Input::Jet {
            function: "x",
            order: 0,
        },
        Input::Jet {
            function: "y",
            order: 0,
        },
    ],
    functions: &[
        "x", "y", "h2", "r0", "f", "varphi", "Theta", "theta1", "theta2",
    ],
    constants: &[],
    idle_when_zero: &[],
};

impl SurfaceKernels for Torus {
    fn interface(&self) -> &'static Interface {
        &INTERFACE
    }
    fn axes(&self, jets: &[f64], s: f64, _theta: f64) -> [[f64; 3]; 3] {
        // The circle (x, y) = R (sin s, -cos s) untilted: e_x = (x', -y', 0) / R.
        let _ = jets;
        [
            [s.cos(), -s.sin(), 0.0],
            [s.sin(), s.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ]
    }
    fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position {
        let (_, r, d) = Torus::parts(jets, theta);
        Position {
            frame: [
                0.0,
                r * theta.cos() - d - r * theta.cos(),
                r * (theta.sin() - 1.0),
            ],
            cartesian: [d * s.sin(), -d * s.cos(), r * (theta.sin() - 1.0)],
        }
    }
    fn tangents(&self, jets: &[f64], _s: f64, theta: f64) -> Tangents {
        let (_, r, d) = Torus::parts(jets, theta);
        Tangents {
            ps: [d, 0.0, 0.0],
            pt: [0.0, -r * theta.sin(), r * theta.cos()],
        }
    }
    fn metric(&self, jets: &[f64], _s: f64, theta: f64) -> Metric {
        let (_, r, d) = Torus::parts(jets, theta);
        Metric {
            g11: d * d,
            g12: 0.0,
            g22: r * r,
            sqrt_det: d * r,
        }
    }
    fn normal(&self, _jets: &[f64], _s: f64, theta: f64) -> Normal {
        let nz = -theta.sin();
        Normal {
            n: [0.0, -theta.cos(), nz],
            ez_n: nz,
            friction: (1.0 - nz * nz).sqrt() / nz.abs(),
        }
    }
    fn accel(&self, jets: &[f64], _s: f64, theta: f64, sd: f64, td: f64) -> [f64; 2] {
        let (_, r, d) = Torus::parts(jets, theta);
        [
            -2.0 * r * theta.sin() * td * sd / d,
            (d * theta.sin() * sd * sd - theta.cos()) / r,
        ]
    }
    fn energy(&self, jets: &[f64], _s: f64, theta: f64, sd: f64, td: f64) -> f64 {
        let (_, r, d) = Torus::parts(jets, theta);
        0.5 * (d * d * sd * sd + r * r * td * td) + r * (theta.sin() - 1.0)
    }
}

/// A torus config with knots `knots` and constant edges theta1, theta2; `extra` is appended.
pub fn config_with(big: f64, r: f64, knots: &[f64], edges: (f64, f64), extra: &str) -> ModelConfig {
    let list = |v: f64| {
        let items: Vec<String> = knots.iter().map(|_| format!("{v:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let s: Vec<String> = knots.iter().map(|k| format!("{k:?}")).collect();
    let text = format!(
        "name = \"torus\"\n[base_curve]\nkind = \"ellipse\"\na = {big:?}\nb = {big:?}\n[parameters]\n\
         s = [{}]\nh2 = {}\nr0 = {}\nf = {}\nvarphi = {}\nTheta = {}\ntheta1 = {}\ntheta2 = {}\n{extra}",
        s.join(", "),
        list(0.0),
        list(r),
        list(0.0),
        list(0.0),
        list(0.0),
        list(edges.0),
        list(edges.1),
    );
    ModelConfig::parse(&text, "torus.toml").unwrap()
}

pub fn config(big: f64, r: f64, ribs: &str) -> ModelConfig {
    let text = format!(
        "name = \"torus\"\n[base_curve]\nkind = \"ellipse\"\na = {big}\nb = {big}\n[parameters]\n\
         s = [0.0, 1.5, 3.141592653589793]\nh2 = [0.0, 0.0, 0.0]\nr0 = [{r}, {r}, {r}]\n\
         f = [0.0, 0.0, 0.0]\nvarphi = [0.0, 0.0, 0.0]\nTheta = [0.0, 0.0, 0.0]\n\
         theta1 = [-1.0, -1.0, -1.0]\ntheta2 = [2.0, 2.0, 2.0]\n{ribs}"
    );
    ModelConfig::parse(&text, "torus.toml").unwrap()
}
