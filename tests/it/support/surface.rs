//! Analytic test surfaces for the generated peristome kernels: an ellipse base curve and
//! parameter functions c0 + c1 sin(k s + d) whose jets are known exactly.

use peristome::generated::peristome::Jets;

/// `c0 + c1 sin(k s + d)` with its derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Wave {
    pub c0: f64,
    pub c1: f64,
    pub k: f64,
    pub d: f64,
}

impl Wave {
    pub fn constant(c: f64) -> Wave {
        Wave {
            c0: c,
            c1: 0.0,
            k: 0.0,
            d: 0.0,
        }
    }

    /// Value and first three derivatives at `s`.
    pub fn jet(&self, s: f64) -> [f64; 4] {
        let a = self.k * s + self.d;
        let (sn, cs) = a.sin_cos();
        let (c1, k) = (self.c1, self.k);
        [
            self.c0 + c1 * sn,
            c1 * k * cs,
            -c1 * k * k * sn,
            -c1 * k * k * k * cs,
        ]
    }
}

/// A complete parameter set of the peristome model.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    /// Ellipse x = a sin s, y = -b cos s.
    pub a: f64,
    pub b: f64,
    pub phi: f64,
    pub h2: Wave,
    pub r0: Wave,
    pub f: Wave,
    pub varphi: Wave,
    pub theta_rot: Wave,
    pub eps: f64,
    pub omega: f64,
    pub m: f64,
    pub g: f64,
}

impl Surface {
    /// Base-curve jets: x, y and three derivatives each.
    pub fn curve(&self, s: f64) -> ([f64; 4], [f64; 4]) {
        let (sn, cs) = s.sin_cos();
        let (a, b) = (self.a, self.b);
        (
            [a * sn, a * cs, -a * sn, -a * cs],
            [-b * cs, b * sn, b * cs, -b * sn],
        )
    }

    /// Speed of the base curve.
    pub fn alpha(&self, s: f64) -> f64 {
        let (x, y) = self.curve(s);
        x[1].hypot(y[1])
    }

    /// Arc length from s = 0, by 64-point composite Gauss-Legendre (exact to rounding here).
    pub fn lambda(&self, s: f64) -> f64 {
        const X: [f64; 4] = [
            -0.861136311594053,
            -0.339981043584856,
            0.339981043584856,
            0.861136311594053,
        ];
        const W: [f64; 4] = [
            0.347854845137454,
            0.652145154862546,
            0.652145154862546,
            0.347854845137454,
        ];
        let panels = 256;
        let h = s / panels as f64;
        (0..panels)
            .map(|i| {
                let mid = (i as f64 + 0.5) * h;
                X.iter()
                    .zip(W)
                    .map(|(x, w)| w * self.alpha(mid + 0.5 * h * x))
                    .sum::<f64>()
                    * 0.5
                    * h
            })
            .sum()
    }

    /// The jets the kernels read, at `s`.
    pub fn jets(&self, s: f64) -> Jets {
        let (x, y) = self.curve(s);
        let [h2, h2_d1, h2_d2, _] = self.h2.jet(s);
        let [r0, r0_d1, r0_d2, _] = self.r0.jet(s);
        let [f, f_d1, f_d2, _] = self.f.jet(s);
        let [varphi, varphi_d1, varphi_d2, _] = self.varphi.jet(s);
        let [th, th_d1, th_d2, _] = self.theta_rot.jet(s);
        Jets {
            x: x[0],
            y: y[0],
            x_d1: x[1],
            y_d1: y[1],
            x_d2: x[2],
            y_d2: y[2],
            x_d3: x[3],
            y_d3: y[3],
            _sin_phi: self.phi.sin(),
            _cos_phi: self.phi.cos(),
            h2,
            h2_d1,
            h2_d2,
            r0,
            r0_d1,
            r0_d2,
            f,
            f_d1,
            f_d2,
            varphi,
            varphi_d1,
            varphi_d2,
            Theta: th,
            Theta_d1: th_d1,
            Theta_d2: th_d2,
            eps: self.eps,
            omega: self.omega,
            m: self.m,
            g: self.g,
            lambda: self.lambda(s),
        }
    }

    /// The frame {T, N, B} at `s` in Cartesian coordinates, from the formulas of docs/configs.md.
    pub fn frame(&self, s: f64) -> [[f64; 3]; 3] {
        let (x, y) = self.curve(s);
        let al = x[1].hypot(y[1]);
        let (c, sn) = (self.phi.cos(), self.phi.sin());
        [
            [x[1] / al, c * y[1] / al, sn * y[1] / al],
            [-y[1] / al, c * x[1] / al, sn * x[1] / al],
            [0.0, -sn, c],
        ]
    }

    /// A frame-component vector at `s` in Cartesian coordinates.
    pub fn cartesian(&self, s: f64, v: [f64; 3]) -> [f64; 3] {
        let f = self.frame(s);
        std::array::from_fn(|i| v[0] * f[0][i] + v[1] * f[1][i] + v[2] * f[2][i])
    }
}

/// Fourth-order central difference of a vector function.
pub fn d4<const K: usize>(f: impl Fn(f64) -> [f64; K], x: f64, h: f64) -> [f64; K] {
    let (a, b, c, d) = (f(x + 2.0 * h), f(x + h), f(x - h), f(x - 2.0 * h));
    std::array::from_fn(|i| (-a[i] + 8.0 * b[i] - 8.0 * c[i] + d[i]) / (12.0 * h))
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
