//! Finite-sized prey: the closed forms against a direct solve of the two-contact equilibrium
//! (force and torque balance with a Coulomb cone at each contact) over the whole domain
//! rho tan(alpha) <= 1, on every side of mu_c and mu_w, and the reference's headline figures.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use peristome::prey::{equilibrium_exists, gain, rho_star, theta_c_direct, Prey};
use peristome_runtime::Lcg;

/// Random cases from a generator.
trait Case {
    /// A random prey in the domain and a friction coefficient over six decades.
    fn case(&mut self) -> (Prey, f64);
}

impl Case for Lcg {
    fn case(&mut self) -> (Prey, f64) {
        let alpha = 0.02 + 1.5 * self.next_f64();
        let rho = (0.01 + 0.99 * self.next_f64()) / alpha.tan();
        (
            Prey::new(alpha, rho).unwrap(),
            10f64.powf(-3.0 + 4.0 * self.next_f64()),
        )
    }
}

#[test]
fn the_closed_forms_agree_with_the_direct_solve_everywhere() {
    let mut rng = Lcg(3);
    let mut regimes = [0usize; 3];
    for _ in 0..2000 {
        let (p, mu) = rng.case();
        let (direct, closed) = (theta_c_direct(&p, mu), p.theta_c(mu));
        assert!(
            (direct - closed).abs() < 1e-8,
            "{p:?} mu = {mu}: direct {direct} closed {closed}"
        );
        let regime = if mu >= p.mu_wedge() {
            2
        } else if mu > p.mu_c() {
            1
        } else {
            0
        };
        regimes[regime] += 1;
    }
    // Slipping, tumbling and wedged prey were all tested.
    assert!(regimes.iter().all(|n| *n >= 50), "{regimes:?}");
}

#[test]
fn both_sides_of_mu_c_and_mu_w_agree() {
    let mut rng = Lcg(17);
    let mut checked = 0;
    while checked < 200 {
        let (p, _) = rng.case();
        for edge in [p.mu_c(), p.mu_wedge()] {
            if !edge.is_finite() {
                continue;
            }
            for mu in [edge * (1.0 - 1e-6), edge * (1.0 + 1e-6)] {
                let (direct, closed) = (theta_c_direct(&p, mu), p.theta_c(mu));
                assert!(
                    (direct - closed).abs() < 1e-8,
                    "{p:?} mu = {mu}: {direct} vs {closed}"
                );
            }
            checked += 1;
        }
    }
}

#[test]
fn the_equilibria_form_an_interval_of_inclinations() {
    let mut rng = Lcg(29);
    for _ in 0..100 {
        let (p, mu) = rng.case();
        let critical = theta_c_direct(&p, mu);
        for k in 0..=40 {
            let theta = FRAC_PI_2 * k as f64 / 40.0;
            if (theta - critical).abs() < 1e-9 {
                continue;
            }
            assert_eq!(
                equilibrium_exists(&p, theta, mu),
                theta < critical,
                "{p:?} mu {mu} theta {theta}"
            );
        }
    }
}

#[test]
fn the_printed_eq_23_is_not_what_the_mechanics_give() {
    // At alpha = 0.7, rho = 0.5, mu = 0.1 the direct solve gives 0.0791448; the printed form
    // (rho instead of rho^2 on sin^2(alpha)) gives 0.0862847.
    let p = Prey::new(0.7, 0.5).unwrap();
    let direct = theta_c_direct(&p, 0.1);
    assert!((direct - p.theta_c(0.1)).abs() < 1e-12);
    assert!((p.theta_c_as_printed(0.1) - direct).abs() > 5e-3);
    // The printed mu_c (eq. 24) is one root of slip angle = alpha, not always the smaller.
    let q = Prey::new(1.2, 0.3).unwrap();
    assert!((q.mu_c_squared_as_printed().sqrt() - q.mu_c()).abs() > 1.0);
    assert!((p.mu_c_squared_as_printed().sqrt() - p.mu_c()).abs() < 1e-9);
}

#[test]
fn small_mu_expansion_holds_to_third_order() {
    let mut rng = Lcg(41);
    for _ in 0..200 {
        let (p, _) = rng.case();
        for mu in [1e-2, 3e-3, 1e-3] {
            let error = (p.theta_c(mu) - p.theta_c_small_mu(mu)).abs();
            assert!(error <= 2.0 * mu.powi(3), "{p:?} mu {mu}: error {error}");
        }
    }
}

/// The maximiser of f over the allowed rho by golden-section search.
fn best_rho(alpha: f64) -> f64 {
    let (mut a, mut b) = (0.0, 1.0 / alpha.tan());
    let f = |rho: f64| Prey::new(alpha, rho).map_or(f64::NEG_INFINITY, |p| p.efficiency());
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn the_optimal_size_and_the_gain() {
    // rho*(pi/4) = sqrt(1 - 1/sqrt(2)) ~ 0.54, and a 3 - 2 sqrt(2) ~ 17% gain for mu << 1.
    let star = rho_star(FRAC_PI_4);
    assert!((star - (1.0 - 1.0 / 2f64.sqrt()).sqrt()).abs() < 1e-15);
    assert!((star - 0.5412).abs() < 1e-4);
    assert!((gain(FRAC_PI_4) - (3.0 - 2.0 * 2f64.sqrt())).abs() < 1e-15);
    for k in 1..30 {
        let alpha = 1.5 * k as f64 / 30.0;
        // rho* maximises f (so minimises theta_c), whatever mu.
        assert!(
            (rho_star(alpha) - best_rho(alpha)).abs() < 1e-6,
            "alpha {alpha}"
        );
        // The gain against the point mass (rho -> 0: tan(theta_c) = mu), by the direct solve
        // at small mu; a tiny prey solved directly is the point mass too.
        let mu = 1e-5;
        let at_star = theta_c_direct(&Prey::new(alpha, rho_star(alpha)).unwrap(), mu);
        let point_mass = mu.atan();
        let tiny = theta_c_direct(&Prey::new(alpha, 1e-9).unwrap(), mu);
        assert!((tiny - point_mass).abs() < 1e-12, "alpha {alpha}: {tiny}");
        assert!(
            ((1.0 - at_star / point_mass) - gain(alpha)).abs() < 1e-6,
            "alpha {alpha}: {} vs {}",
            1.0 - at_star / point_mass,
            gain(alpha)
        );
    }
}

#[test]
fn prey_outside_the_domain_is_refused() {
    assert!(Prey::new(0.0, 0.5).is_err());
    assert!(Prey::new(FRAC_PI_2, 0.5).is_err());
    assert!(Prey::new(FRAC_PI_4, 1.01).is_err());
    assert!(Prey::new(FRAC_PI_4, -0.1).is_err());
    assert!(Prey::new(FRAC_PI_4, 1.0).is_ok());
}
