//! The integrator's right-hand side, `SurfaceKernels::rhs` (the jets at s and the accel in one
//! function per instruction set, run without libm's fallbacks and again with them when an
//! argument was outside their ranges), against the jets filled on their own and the portable
//! accel with its fallbacks: the same bits (a NaN as one value) for every model, every
//! instruction set this CPU runs, points on the presets' surfaces and far off them (theta huge,
//! infinite or NaN in some points; s beyond the knots).

use std::cell::Cell;

use peristome::kernels::{Elliptic, InstructionSet, Peristome, PeristomeExpanded, Torus};
use peristome::loaded::Loaded;
use peristome_runtime::{Lcg, SurfaceKernels};

use crate::support::lanes::{as_model, bits, point, Point};

/// Checks `$ty`'s `rhs` in every set (and through the trait) against `$module`'s portable
/// `accel_using` at `$trials` random points of the config `$text`; returns at how many of them
/// some argument was past the fast paths' ranges (so that the exact copy ran), as
/// `sincos::Speculative` over the portable functions notes it.
macro_rules! check_model {
    ($ty:ident, $module:ident, $label:expr, $text:expr, $trials:expr) => {{
        use peristome::generated::$module as k;
        let loaded = Loaded::from_text($text, $label).expect("the config loads");
        let kernels = loaded.kernels();
        assert_eq!(kernels.interface().name, $ty.interface().name);
        let (surface, _) = loaded.surface().expect("the surface prepares");
        let n = kernels.interface().inputs.len();
        let mut rng = Lcg(0x5eed ^ n as u64);
        let mut jets = vec![0.0; n];
        let mut reference_jets = vec![0.0; n];
        // Each call starts from jets that are NaN but for the constants, so that each must fill
        // them itself.
        let refill = |jets: &mut Vec<f64>| {
            jets.fill(f64::NAN);
            surface.fill_constants(jets);
        };
        let mut far = 0;
        for trial in 0..$trials {
            let p: Point<4> = point(&surface, n, &mut rng);
            let [s, mut theta, sdot, thetadot] = p.state;
            // Every fifth point far off: exp's range (f theta past 700, where f is not 0) or
            // the sine's (past 1e5), or no number at all.
            let odd = [1.0e4, -3.0e4, 2.0e5, -1.0e300, f64::INFINITY, f64::NAN];
            if trial % 5 == 0 {
                theta = odd[(trial / 5) % odd.len()];
            }
            surface.fill(s, &mut reference_jets);
            let fields: &[f64; k::INPUT_FIELDS.len()] =
                reference_jets.as_slice().try_into().unwrap();
            let inputs = k::Jets::from_fields(fields);
            let portable = k::accel_using(k::sincos::Portable, &inputs, s, theta, sdot, thetadot);
            let want = [bits(portable.sdd), bits(portable.thetadd)];
            let in_range = Cell::new(true);
            let speculative = k::sincos::Speculative::new(k::sincos::Portable, &in_range);
            let _ = k::accel_using(speculative, &inputs, s, theta, sdot, thetadot);
            far += usize::from(!in_range.get());
            let at = format!(
                "{} ({}), trial {trial}: (s, theta, sdot, thetadot) = {:?}",
                $label,
                stringify!($ty),
                [s, theta, sdot, thetadot]
            );
            let filled: Vec<u64> = reference_jets.iter().map(|&v| bits(v)).collect();
            for set in InstructionSet::ALL
                .into_iter()
                .filter(|set| set.runs_here())
            {
                refill(&mut jets);
                let out: &mut [f64; k::INPUT_FIELDS.len()] =
                    jets.as_mut_slice().try_into().unwrap();
                let a = $ty::rhs_with(set, &surface, out, s, theta, sdot, thetadot).unwrap();
                assert_eq!([bits(a.sdd), bits(a.thetadd)], want, "{at}, {}", set.name());
                // The jets it left are the ones filled on their own.
                let left: Vec<u64> = jets.iter().map(|&v| bits(v)).collect();
                assert_eq!(left, filled, "{at}, {}: the jets", set.name());
            }
            refill(&mut jets);
            let [sdd, thetadd] = kernels.rhs(&surface, &mut jets, s, theta, sdot, thetadot);
            assert_eq!([bits(sdd), bits(thetadd)], want, "{at}, through the trait");
            let left: Vec<u64> = jets.iter().map(|&v| bits(v)).collect();
            assert_eq!(left, filled, "{at}, through the trait: the jets");
        }
        far
    }};
}

/// Asserts that some of a model's `trials` points, but not most, reached its exact copy.
fn some_fell_back(far: usize, trials: usize, what: &str) {
    assert!(
        far >= trials / 20 && far < trials / 2,
        "{what}: {far} of {trials} points past the fast paths' ranges"
    );
}

#[test]
fn the_right_hand_side_is_the_jets_then_the_portable_accel_on_every_model() {
    for name in ["example", "ribbed", "toothed"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        some_fell_back(
            check_model!(Peristome, peristome, name, text, 200),
            200,
            name,
        );
        let expanded = &as_model(text, "peristome_expanded");
        let far = check_model!(PeristomeExpanded, peristome_expanded, name, expanded, 60);
        some_fell_back(far, 60, name);
    }
    let elliptic = include_str!("../../presets/elliptic.toml");
    let far = check_model!(Elliptic, elliptic, "elliptic", elliptic, 100);
    some_fell_back(far, 100, "elliptic");
    let torus = include_str!("../../presets/torus.toml");
    some_fell_back(
        check_model!(Torus, torus, "torus", torus, 100),
        100,
        "torus",
    );
}
