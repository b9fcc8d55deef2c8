//! The generated peristome kernels against independent routes: finite differences of the
//! position kernel (P_s, P_theta, G_ij, n), of the Lagrangian built from the metric and position
//! kernels (the accelerations), and the torus special case in closed form.

use crate::support;

use peristome::generated::peristome as k;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use support::surface::{cross, d4, dot, Surface, Wave};

fn wave(c0: f64, c1: f64) -> impl Strategy<Value = Wave> {
    (-c1..=c1, 0.5..2.5f64, 0.0..6.3f64).prop_map(move |(a, k, d)| Wave { c0, c1: a, k, d })
}

/// Random surfaces: smooth or ribbed, with parameters in the range the reference uses.
fn surfaces() -> impl Strategy<Value = Surface> {
    (
        (0.8..1.5f64, 1.0..2.0f64, 0.0..1.2f64),
        (
            wave(0.05, 0.04),
            wave(0.15, 0.03),
            wave(0.2, 0.2),
            wave(0.0, 0.1),
            wave(0.0, 0.2),
        ),
        prop_oneof![Just(0.0), 0.003..0.02f64],
        (10.0..60.0f64, 1u8..=6),
    )
        .prop_map(
            |((a, b, phi), (h2, r0, f, varphi, theta_rot), eps, (omega, m))| Surface {
                a,
                b,
                phi,
                h2,
                r0,
                f,
                varphi,
                theta_rot,
                eps,
                omega,
                m: f64::from(m),
                g: 1.0,
            },
        )
}

fn position(surf: &Surface, s: f64, theta: f64) -> [f64; 3] {
    let p = k::position(&surf.jets(s), s, theta);
    [p.x, p.y, p.z]
}

/// Compares generated values with finite differences taken at steps h and h/2: the allowed
/// error is `rel` (relative to the largest magnitude) plus twice the differences' own change
/// between the two steps, which bounds their truncation error (steep ribs need it).
fn check_against_differences<const K: usize>(
    generated: &[f64; K],
    names: &[&str; K],
    by_differences: impl Fn(f64) -> [f64; K],
    rel: f64,
) -> Result<(), TestCaseError> {
    let (coarse, fine) = (by_differences(2e-4), by_differences(1e-4));
    let scale = 1.0 + fine.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..K {
        let allowed = rel * scale + 2.0 * (coarse[i] - fine[i]).abs();
        prop_assert!(
            (generated[i] - fine[i]).abs() <= allowed,
            "{}: generated {} vs differences {} (allowed {allowed:e})",
            names[i],
            generated[i],
            fine[i]
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn cartesian_position_matches_frame_components(surf in surfaces(), s in 0.05..3.1f64, theta in -1.3..2.3f64) {
        let p = k::position(&surf.jets(s), s, theta);
        let c = surf.cartesian(s, [p.p_t, p.p_n, p.p_b]);
        for (a, b) in c.iter().zip([p.x, p.y, p.z]) {
            prop_assert!((a - b).abs() < 1e-13);
        }
    }

    #[test]
    fn tangents_metric_and_normal_match_finite_differences(surf in surfaces(), s in 0.05..3.1f64, theta in -1.3..2.3f64) {
        let jets = surf.jets(s);
        let t = k::tangents(&jets, s, theta);
        let m = k::metric(&jets, s, theta);
        let n = k::normal(&jets, s, theta);
        let ps = surf.cartesian(s, [t.ps_t, t.ps_n, t.ps_b]);
        let pt = surf.cartesian(s, [t.pt_t, t.pt_n, t.pt_b]);
        let nc = surf.cartesian(s, [n.n_t, n.n_n, n.n_b]);
        let generated = [ps[0], ps[1], ps[2], pt[0], pt[1], pt[2], m.g11, m.g12, m.g22, m.sqrt_det, nc[0], nc[1], nc[2], n.friction];
        let names = ["P_s.x", "P_s.y", "P_s.z", "P_theta.x", "P_theta.y", "P_theta.z", "G11", "G12", "G22", "sqrt det G", "n.x", "n.y", "n.z", "F/N"];
        // The same quantities from finite differences of the position kernel alone.
        let by_differences = |h: f64| -> [f64; 14] {
            let ps = d4(|u| position(&surf, u, theta), s, h);
            let pt = d4(|v| position(&surf, s, v), theta, h);
            let c = cross(ps, pt);
            let area = dot(c, c).sqrt();
            let nz = c[2] / area;
            [ps[0], ps[1], ps[2], pt[0], pt[1], pt[2], dot(ps, ps), dot(ps, pt), dot(pt, pt), area,
             c[0] / area, c[1] / area, nz, (1.0 - nz * nz).sqrt() / nz.abs()]
        };
        check_against_differences(&generated, &names, by_differences, 1e-8)?;
    }

    #[test]
    fn accelerations_solve_the_euler_lagrange_equations(surf in surfaces(), s in 0.05..3.1f64, theta in -1.3..2.3f64, sd in -1.0..1.0f64, td in -1.0..1.0f64) {
        // d/dt (G q') - (1/2) q'^T dG/dq q' + g dz/dq = 0, with dG/dq and dz/dq by finite
        // differences of the metric and position kernels:
        // G q'' = (1/2) q'^T G_i q' - (G_s s' + G_theta theta') q' - g z_i.
        let metric = |u: f64, v: f64| {
            let m = k::metric(&surf.jets(u), u, v);
            [m.g11, m.g12, m.g22]
        };
        let by_differences = |h: f64| -> [f64; 2] {
            let gs = d4(|u| metric(u, theta), s, h);
            let gt = d4(|v| metric(s, v), theta, h);
            let zs = d4(|u| [position(&surf, u, theta)[2]], s, h)[0];
            let zt = d4(|v| [position(&surf, s, v)[2]], theta, h)[0];
            let [g11, g12, g22] = metric(s, theta);
            let quad = |d: [f64; 3]| d[0] * sd * sd + 2.0 * d[1] * sd * td + d[2] * td * td;
            let gdot: [f64; 3] = std::array::from_fn(|i| gs[i] * sd + gt[i] * td);
            let r1 = 0.5 * quad(gs) - (gdot[0] * sd + gdot[1] * td) - surf.g * zs;
            let r2 = 0.5 * quad(gt) - (gdot[1] * sd + gdot[2] * td) - surf.g * zt;
            let det = g11 * g22 - g12 * g12;
            [(g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det]
        };
        let a = k::accel(&surf.jets(s), s, theta, sd, td);
        check_against_differences(&[a.sdd, a.thetadd], &["s''", "theta''"], by_differences, 1e-7)?;
        let [g11, g12, g22] = metric(s, theta);
        let e = k::energy(&surf.jets(s), s, theta, sd, td).e;
        let want = 0.5 * (g11 * sd * sd + 2.0 * g12 * sd * td + g22 * td * td) + surf.g * position(&surf, s, theta)[2];
        prop_assert!((e - want).abs() < 1e-12 * (1.0 + want.abs()));
    }

    #[test]
    fn frame_is_orthonormal_and_right_handed(surf in surfaces(), s in 0.0..3.2f64) {
        let [t, n, b] = surf.frame(s);
        for (u, v, want) in [(t, t, 1.0), (n, n, 1.0), (b, b, 1.0), (t, n, 0.0), (t, b, 0.0), (n, b, 0.0)] {
            prop_assert!((dot(u, v) - want).abs() < 1e-14);
        }
        let txn = cross(t, n);
        for i in 0..3 {
            prop_assert!((txn[i] - b[i]).abs() < 1e-14);
        }
    }
}

/// A circular base curve, no tilt, no flare, no rotation, constant radius, no ribs: a torus.
fn torus(radius: f64, tube: f64) -> Surface {
    let zero = Wave::constant(0.0);
    Surface {
        a: radius,
        b: radius,
        phi: 0.0,
        h2: zero,
        r0: Wave::constant(tube),
        f: zero,
        varphi: zero,
        theta_rot: zero,
        eps: 0.0,
        omega: 40.0,
        m: 4.0,
        g: 1.0,
    }
}

#[test]
fn torus_special_case_matches_closed_forms() {
    let (big, r) = (1.3, 0.2);
    let surf = torus(big, r);
    for s in [0.1, 0.9, 2.0, 3.0] {
        for theta in [-1.2f64, -0.3, 0.4, 1.5, 2.2] {
            for (sd, td) in [(0.0, 0.0), (0.7, -0.4), (-0.3, 1.1)] {
                let jets = surf.jets(s);
                // N points to the axis: distance from the axis D = R - r cos(theta).
                let d = big - r * theta.cos();
                let m = k::metric(&jets, s, theta);
                assert!((m.g11 - d * d).abs() < 1e-13, "G11 {} vs {}", m.g11, d * d);
                assert!(m.g12.abs() < 1e-13);
                assert!((m.g22 - r * r).abs() < 1e-13);
                // n = P_s x P_theta / |.|: -(cos theta N + sin theta B) with P_s = D T.
                let n = k::normal(&jets, s, theta);
                assert!(n.n_t.abs() < 1e-13);
                assert!((n.n_n + theta.cos()).abs() < 1e-13, "n_n {}", n.n_n);
                assert!((n.n_b + theta.sin()).abs() < 1e-13, "n_b {}", n.n_b);
                // L = (D^2 s'^2 + r^2 theta'^2) / 2 - g r (sin theta - 1).
                let a = k::accel(&jets, s, theta, sd, td);
                let sdd = -2.0 * r * theta.sin() * td * sd / d;
                let tdd = (d * theta.sin() * sd * sd - surf.g * theta.cos()) / r;
                assert!((a.sdd - sdd).abs() < 1e-12, "s'' {} vs {sdd}", a.sdd);
                assert!(
                    (a.thetadd - tdd).abs() < 1e-11,
                    "theta'' {} vs {tdd}",
                    a.thetadd
                );
            }
        }
    }
}

#[test]
fn torus_model_file_agrees_with_the_peristome_special_case() {
    use peristome::generated::torus as t;
    let (big, r) = (1.1, 0.25);
    let surf = torus(big, r);
    let inputs = t::Jets {
        a: big,
        r,
        _sin_phi: 0.0,
        _cos_phi: 1.0,
        g: 1.0,
    };
    for s in [0.2, 1.7] {
        for theta in [-0.8, 0.5, 2.0] {
            let a = k::accel(&surf.jets(s), s, theta, 0.3, -0.6);
            let b = t::accel(&inputs, s, theta, 0.3, -0.6);
            assert!((a.sdd - b.sdd).abs() < 1e-12 && (a.thetadd - b.thetadd).abs() < 1e-12);
            let (ma, mb) = (
                k::metric(&surf.jets(s), s, theta),
                t::metric(&inputs, s, theta),
            );
            assert!((ma.g11 - mb.g11).abs() < 1e-12 && (ma.g22 - mb.g22).abs() < 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The integrator's accel runs the kernel compiled for this CPU's widest instruction set;
    /// with no fused multiply-add formed and every sine implementation doing the portable
    /// lanes' operations, every version this CPU runs must give the results of the portable
    /// kernel (sines lane by lane, no target features) to the bit.
    #[test]
    fn every_instruction_set_gives_the_portable_kernels_bits(
        surf in surfaces(),
        s in 0.0..6.0f64,
        theta in -1.5..1.5f64,
        sdot in -2.0..2.0f64,
        thetadot in -3.0..3.0f64,
    ) {
        use peristome::kernels::{InstructionSet, Peristome};
        let jets = surf.jets(s);
        let fields = jets.to_fields();
        let portable = k::accel_using(
            peristome::generated::peristome::sincos::Portable,
            &jets,
            s,
            theta,
            sdot,
            thetadot,
        );
        let bits = |a: k::Accel| (a.sdd.to_bits(), a.thetadd.to_bits());
        for set in InstructionSet::ALL {
            if let Some(a) = Peristome::accel_with(set, &fields, s, theta, sdot, thetadot) {
                prop_assert_eq!(bits(a), bits(portable), "{}", set.name());
            }
        }
        let dispatched = Peristome::dispatched_accel(&fields, s, theta, sdot, thetadot);
        prop_assert_eq!(bits(dispatched), bits(portable));
        prop_assert_eq!(bits(k::accel(&jets, s, theta, sdot, thetadot)), bits(portable));
        // The metric (the area's and the fold check's kernel) likewise.
        let portable = k::metric_using(
            peristome::generated::peristome::sincos::Portable,
            &jets,
            s,
            theta,
        );
        let bits = |m: k::Metric| [m.g11, m.g12, m.g22, m.sqrt_det].map(f64::to_bits);
        for set in InstructionSet::ALL {
            if let Some(m) = Peristome::metric_with(set, &fields, s, theta) {
                prop_assert_eq!(bits(m), bits(portable), "metric, {}", set.name());
            }
        }
        prop_assert_eq!(bits(Peristome::dispatched_metric(&fields, s, theta)), bits(portable));
        prop_assert_eq!(bits(k::metric(&jets, s, theta)), bits(portable));
        // The energy (each trajectory's at its start and end) likewise.
        let portable = k::energy_using(
            peristome::generated::peristome::sincos::Portable,
            &jets,
            s,
            theta,
            sdot,
            thetadot,
        );
        for set in InstructionSet::ALL {
            if let Some(e) = Peristome::energy_with(set, &fields, s, theta, sdot, thetadot) {
                prop_assert_eq!(e.e.to_bits(), portable.e.to_bits(), "energy, {}", set.name());
            }
        }
        let dispatched = Peristome::dispatched_energy(&fields, s, theta, sdot, thetadot);
        prop_assert_eq!(dispatched.e.to_bits(), portable.e.to_bits());
        // The tangents (the fold check's other kernel) likewise.
        let portable = k::tangents_using(
            peristome::generated::peristome::sincos::Portable,
            &jets,
            s,
            theta,
        );
        let bits = |t: k::Tangents| [t.ps_t, t.ps_n, t.ps_b, t.pt_t, t.pt_n, t.pt_b].map(f64::to_bits);
        for set in InstructionSet::ALL {
            if let Some(t) = Peristome::tangents_with(set, &fields, s, theta) {
                prop_assert_eq!(bits(t), bits(portable), "tangents, {}", set.name());
            }
        }
        prop_assert_eq!(bits(Peristome::dispatched_tangents(&fields, s, theta)), bits(portable));
        prop_assert_eq!(bits(k::tangents(&jets, s, theta)), bits(portable));
    }
}
