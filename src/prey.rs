//! Finite-sized prey (SI section 3): a bilaterally symmetric rigid body touching a circular
//! peristome cross-section (radius 1) at two points C1, C2, each at distance rho from the
//! centre of mass G, with half-angle alpha between G C1 and G C2. Closed forms for the critical
//! inclination theta_c, the friction mu_c above which the prey tumbles rather than slips, the
//! optimal size rho*, the small-mu expansion, the efficiency f and the gain G; and an
//! independent route: the static equilibrium solved directly, two Coulomb contacts with zero
//! net torque, as a small linear feasibility problem.
//!
//! The reference's eq. (23) prints `rho (mu^2 + 1)(cos(alpha) c - sin^2(alpha))` in the
//! denominator, with c = sqrt(1 - rho^2 sin^2(alpha)); the direct solve gives
//! `(mu^2 + 1)(rho cos(alpha) c - rho^2 sin^2(alpha)) = (mu^2 + 1) f(rho, alpha)`, which is
//! also what its own small-mu expansion (eq. 27) and efficiency function (eq. 28) imply. This
//! module implements the latter; `theta_c_as_printed` keeps the printed form for comparison.

use nalgebra::{Matrix3x4, Vector3, Vector4};

/// A prey of half-angle `alpha` and leg length `rho` (in peristome radii).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prey {
    pub alpha: f64,
    pub rho: f64,
}

/// A prey outside the model's domain.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PreyError {
    #[error("alpha must lie in (0, pi/2), got {0}")]
    Alpha(f64),
    #[error("rho must be positive with rho tan(alpha) <= 1 (legs that do not cut the surface), got rho = {rho}, rho tan(alpha) = {product}")]
    Rho { rho: f64, product: f64 },
    #[error("mu must be a non-negative number, got {0}")]
    Mu(f64),
}

impl Prey {
    /// A prey inside the domain 0 < alpha < pi/2, 0 < rho, rho tan(alpha) <= 1 (SI eq. 19).
    pub fn new(alpha: f64, rho: f64) -> Result<Prey, PreyError> {
        if !(alpha > 0.0 && alpha < std::f64::consts::FRAC_PI_2) {
            return Err(PreyError::Alpha(alpha));
        }
        let product = rho * alpha.tan();
        if !(rho > 0.0 && product <= 1.0 + 1e-12) {
            return Err(PreyError::Rho { rho, product });
        }
        Ok(Prey { alpha, rho })
    }

    /// c = sqrt(1 - rho^2 sin^2(alpha)): the height of the contacts above the circle's centre,
    /// along the prey's axis.
    fn c(&self) -> f64 {
        (1.0 - (self.rho * self.alpha.sin()).powi(2))
            .max(0.0)
            .sqrt()
    }

    /// The efficiency function f = rho cos(alpha) c - rho^2 sin^2(alpha) (SI eq. 28).
    pub fn efficiency(&self) -> f64 {
        let (s, c) = self.alpha.sin_cos();
        self.rho * c * self.c() - (self.rho * s).powi(2)
    }

    /// The slipping angle arctan(mu / (1 + (1 + mu^2) f)), whatever mu.
    fn slip_angle(&self, mu: f64) -> f64 {
        (mu / (1.0 + (1.0 + mu * mu) * self.efficiency())).atan()
    }

    /// The friction above which the prey is wedged: the friction cone at the lower contact C2
    /// contains the direction C1 -> C2, so the torque about C1 can always be balanced and no
    /// inclination up to pi/2 dislodges it. mu_w = c / (rho sin(alpha)).
    pub fn mu_wedge(&self) -> f64 {
        self.c() / (self.rho * self.alpha.sin())
    }

    /// The critical inclination: slipping below mu_c, tumbling (theta_c = alpha) between mu_c
    /// and mu_w, wedged (every inclination up to pi/2 holds) from mu_w on.
    pub fn theta_c(&self, mu: f64) -> f64 {
        if mu >= self.mu_wedge() {
            std::f64::consts::FRAC_PI_2
        } else if mu <= self.mu_c() {
            self.slip_angle(mu)
        } else {
            self.alpha
        }
    }

    /// The reference's eq. (23) as printed, for comparison (see the module notes).
    pub fn theta_c_as_printed(&self, mu: f64) -> f64 {
        let (s, c) = self.alpha.sin_cos();
        let d = 1.0 + self.rho * (mu * mu + 1.0) * (c * self.c() - s * s);
        (mu / d).atan()
    }

    /// mu_c: the friction at which the slipping angle reaches alpha, so that above it the
    /// prey tumbles first. The smaller root of tan(alpha) (1 + (1 + mu^2) f) = mu; infinite
    /// when there is none (the prey always slips first).
    pub fn mu_c(&self) -> f64 {
        let (t, f) = (self.alpha.tan(), self.efficiency());
        // t f mu^2 - mu + t (1 + f) = 0.
        let (a, b, c) = (t * f, -1.0, t * (1.0 + f));
        if a.abs() < 1e-300 {
            return -c / b;
        }
        let mut disc = b * b - 4.0 * a * c;
        // A double root (the slip angle just touches alpha, as at alpha = pi/4, rho = rho*)
        // may come out a rounding error below zero.
        if disc < 0.0 && disc > -1e-12 {
            disc = 0.0;
        }
        if disc < 0.0 {
            return f64::INFINITY;
        }
        // The smaller positive root, in the cancellation-free form.
        let q = -0.5 * (b - disc.sqrt());
        let roots = [q / a, c / q];
        roots
            .into_iter()
            .filter(|r| *r >= 0.0)
            .fold(f64::INFINITY, f64::min)
    }

    /// The reference's eq. (24) as printed: mu_c^2 as a ratio (for comparison).
    pub fn mu_c_squared_as_printed(&self) -> f64 {
        let (s, c) = self.alpha.sin_cos();
        let (s2, c2) = (2.0 * self.alpha).sin_cos();
        let rho = self.rho;
        let num = s + rho * s2 * self.c() + rho * rho * s * c2;
        let den = c * c / s - rho * s2 * self.c() - rho * rho * s * c2;
        num / den
    }

    /// The small-mu expansion mu / (1 + f) of theta_c (SI eq. 27).
    pub fn theta_c_small_mu(&self, mu: f64) -> f64 {
        mu / (1.0 + self.efficiency())
    }
}

/// The size that minimises theta_c at half-angle alpha (SI eq. 26).
pub fn rho_star(alpha: f64) -> f64 {
    let csc = 1.0 / alpha.sin();
    (csc * (csc - 1.0) / 2.0).sqrt()
}

/// The relative gain 1 - theta_c(rho*) / theta_c(rho -> 0) for mu << 1:
/// (1 - sin(alpha)) / (1 + sin(alpha)).
pub fn gain(alpha: f64) -> f64 {
    let s = alpha.sin();
    (1.0 - s) / (1.0 + s)
}

/// The direct route: whether the prey, inclined by theta, can rest with friction mu. Unknowns
/// are the normal and tangential reactions (N1, T1, N2, T2); force and torque balance are three
/// linear equations, so the solutions form a line, and the question is whether the line meets
/// the cone N_i >= 0, |T_i| <= mu N_i. Geometry in the prey's frame (e_theta, e_r), circle
/// centred at the origin: C1,2 = (-+ rho sin(alpha), c), G = (0, c + rho cos(alpha)), unit
/// normals n_i = C_i, tangents t1 = (c, rho sin(alpha)), t2 = (c, -rho sin(alpha)), weight
/// (sin(theta), -cos(theta)).
// Hand-written: a 4-unknown feasibility question is an interval intersection on one line;
// an LP crate would hide that it is exact.
pub fn equilibrium_exists(prey: &Prey, theta: f64, mu: f64) -> bool {
    let (s, c) = (prey.rho * prey.alpha.sin(), prey.c());
    let rc = prey.rho * prey.alpha.cos();
    let n1 = [-s, c];
    let n2 = [s, c];
    let t1 = [c, s];
    let t2 = [c, -s];
    let arm1 = [-s, -rc]; // C1 - G
    let arm2 = [s, -rc]; // C2 - G
                         // Torques about G, divided by rho (the balance is = 0, so the scale is free) to keep the
                         // rows comparable for small prey.
    let torque = |arm: [f64; 2], v: [f64; 2]| (arm[0] * v[1] - arm[1] * v[0]) / prey.rho;
    let a = Matrix3x4::new(
        n1[0],
        t1[0],
        n2[0],
        t2[0],
        n1[1],
        t1[1],
        n2[1],
        t2[1],
        torque(arm1, n1),
        torque(arm1, t1),
        torque(arm2, n2),
        torque(arm2, t2),
    );
    let b = Vector3::new(-theta.sin(), theta.cos(), 0.0);
    // A particular solution (least squares via SVD) and the null direction.
    let svd = a.svd(true, true);
    let Ok(x0) = svd.solve(&b, 1e-14) else {
        return false;
    };
    if (a * x0 - b).norm() > 1e-9 {
        return false;
    }
    let null = null_vector(&a);
    // Each constraint g . x >= 0 on x = x0 + t z is an interval bound on t.
    let constraints = [
        Vector4::new(1.0, 0.0, 0.0, 0.0),
        Vector4::new(0.0, 0.0, 1.0, 0.0),
        Vector4::new(mu, -1.0, 0.0, 0.0),
        Vector4::new(mu, 1.0, 0.0, 0.0),
        Vector4::new(0.0, 0.0, mu, -1.0),
        Vector4::new(0.0, 0.0, mu, 1.0),
    ];
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let tolerance = 1e-13 * (1.0 + x0.norm());
    for g in constraints {
        let (value, slope) = (g.dot(&x0), g.dot(&null));
        if slope.abs() < 1e-15 {
            if value < -tolerance {
                return false;
            }
        } else if slope > 0.0 {
            lo = lo.max(-value / slope);
        } else {
            hi = hi.min(-value / slope);
        }
    }
    lo <= hi + tolerance
}

/// A unit vector spanning the null space of a full-rank 3 x 4 matrix (signed minors).
fn null_vector(a: &Matrix3x4<f64>) -> Vector4<f64> {
    let minor = |skip: usize| {
        let cols: Vec<usize> = (0..4).filter(|&j| j != skip).collect();
        let m = nalgebra::Matrix3::from_fn(|i, j| a[(i, cols[j])]);
        m.determinant()
    };
    let z = Vector4::new(minor(0), -minor(1), minor(2), -minor(3));
    z / z.norm()
}

/// The largest inclination with an equilibrium, by bisection on [0, pi/2] of
/// [`equilibrium_exists`] (which holds on an interval [0, theta_c]).
pub fn theta_c_direct(prey: &Prey, mu: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    if equilibrium_exists(prey, hi, mu) {
        return hi;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if equilibrium_exists(prey, mid, mu) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    lo
}
