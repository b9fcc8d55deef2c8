//! The accel at eight points at once (`accel_lanes`, what the batched integrator calls) against
//! the scalar `accel` at each lane's point, and both against the portable accel with its
//! fallbacks: the same bits in every lane, for every model, every
//! instruction set this CPU runs, points on the presets' surfaces and far off them (jets
//! scaled, NaN, infinite and huge values in some lanes), and whatever the other lanes hold.

use peristome::kernels::{Elliptic, InstructionSet, Peristome, PeristomeExpanded, Torus};
use peristome::loaded::Loaded;
use peristome_runtime::{Lcg, SurfaceKernels, LANES};

use crate::support::lanes::{as_model, bits, in_lanes, point, Point};

/// Checks `$ty`'s `accel_lanes` against its scalar `accel` in every set, and both against
/// `$module`'s portable `accel_using` (whose sines and `exp` keep their fallbacks: no
/// `sincos::Speculative`), at `$trials` random groups of [`LANES`] points of the config
/// `$text`.
macro_rules! check_model {
    ($ty:ident, $module:ident, $label:expr, $text:expr, $trials:expr) => {{
        use peristome::generated::$module as k;
        let loaded = Loaded::from_text($text, $label).expect("the config loads");
        let kernels = loaded.kernels();
        assert_eq!(
            kernels.interface().name,
            peristome::kernels::$ty.interface().name
        );
        let (surface, _) = loaded.surface().expect("the surface prepares");
        let n = kernels.interface().inputs.len();
        let mut rng = Lcg(0x5eed ^ n as u64);
        let sets: Vec<InstructionSet> = InstructionSet::ALL
            .into_iter()
            .filter(|set| set.runs_here())
            .collect();
        assert!(sets.contains(&InstructionSet::Baseline));
        let scalar = |set: InstructionSet, p: &Point<4>| {
            let fields = p.jets.as_slice().try_into().unwrap();
            let [s, theta, sdot, thetadot] = p.state;
            let a = $ty::accel_with(set, fields, s, theta, sdot, thetadot).unwrap();
            [bits(a.sdd), bits(a.thetadd)]
        };
        let lanes = |set: InstructionSet, points: &[Point<4>; LANES]| {
            let (jets, [s, theta, sdot, thetadot]) = in_lanes(points);
            let fields = jets.as_slice().try_into().unwrap();
            let a = $ty::accel_lanes_with(set, fields, s, theta, sdot, thetadot).unwrap();
            let out: [[u64; 2]; LANES] =
                std::array::from_fn(|l| [bits(a.sdd.0[l]), bits(a.thetadd.0[l])]);
            out
        };
        let mut odd_lanes = 0;
        for trial in 0..$trials {
            let points: [Point<4>; LANES] = std::array::from_fn(|_| point(&surface, n, &mut rng));
            odd_lanes += points
                .iter()
                .filter(|p| !p.jets.iter().chain(&p.state).all(|v| v.abs() < 1.0e5))
                .count();
            let portable: Vec<[u64; 2]> = points
                .iter()
                .map(|p| {
                    let fields = p.jets.as_slice().try_into().unwrap();
                    let [s, theta, sdot, thetadot] = p.state;
                    let jets = k::Jets::from_fields(fields);
                    let a = k::accel_using(k::sincos::Portable, &jets, s, theta, sdot, thetadot);
                    [bits(a.sdd), bits(a.thetadd)]
                })
                .collect();
            for &set in &sets {
                let got = lanes(set, &points);
                for (lane, p) in points.iter().enumerate() {
                    assert_eq!(
                        got[lane],
                        portable[lane],
                        "{} ({}), {}, trial {trial}, lane {lane}: against the portable accel",
                        $label,
                        stringify!($ty),
                        set.name(),
                    );
                    assert_eq!(
                        got[lane],
                        scalar(set, p),
                        "{} ({}), {}, trial {trial}, lane {lane}: jets {:?}, state {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        p.jets,
                        p.state
                    );
                }
                // The same point in lane 0, lane 3 and the last lane (the others different;
                // the last in the second register of two): the same bits.
                let mut moved = points.clone();
                moved[3] = points[0].clone();
                moved[LANES - 1] = points[0].clone();
                let again = lanes(set, &moved);
                for lane in [3, LANES - 1] {
                    assert_eq!(
                        again[lane],
                        got[0],
                        "{}, {}, trial {trial}, lane {lane}",
                        $label,
                        set.name()
                    );
                }
                assert_eq!(
                    again[0],
                    got[0],
                    "{}, {}, trial {trial}",
                    $label,
                    set.name()
                );
            }
            // What the integrator calls: the trait's dispatched versions.
            let (jets, [s, theta, sdot, thetadot]) = in_lanes(&points);
            let out = kernels.accel_lanes(&jets, s, theta, sdot, thetadot);
            for (lane, p) in points.iter().enumerate() {
                let [s, theta, sdot, thetadot] = p.state;
                let want = kernels.accel(&p.jets, s, theta, sdot, thetadot);
                assert_eq!(
                    [bits(out[0][lane]), bits(out[1][lane])],
                    want.map(bits),
                    "{}, dispatched, trial {trial}, lane {lane}",
                    $label
                );
            }
        }
        assert!(
            odd_lanes > 0,
            "{}: some lanes must be far off the surface",
            $label
        );
    }};
}

#[test]
fn every_lane_of_the_peristome_accel_is_the_scalar_accel() {
    for name in ["example", "ribbed", "toothed", "raised"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        check_model!(Peristome, peristome, name, text, 150);
    }
}

#[test]
fn every_lane_of_the_other_models_accel_is_the_scalar_accel() {
    for name in ["example", "ribbed"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        check_model!(
            PeristomeExpanded,
            peristome_expanded,
            name,
            &as_model(text, "peristome_expanded"),
            150
        );
    }
    let elliptic = include_str!("../../presets/elliptic.toml");
    check_model!(Elliptic, elliptic, "elliptic", elliptic, 150);
    let torus = include_str!("../../presets/torus.toml");
    check_model!(Torus, torus, "torus", torus, 150);
}
