//! The accel at four points at once (`accel_lanes`, what the batched integrator calls) against
//! the scalar `accel` at each lane's point: the same bits in every lane, for every model, every
//! instruction set this CPU runs, points on the presets' surfaces and far off them (jets
//! scaled, NaN, infinite and huge values in some lanes), and whatever the other lanes hold.

use peristome::kernels::{Elliptic, InstructionSet, Peristome, PeristomeExpanded, Torus};
use peristome::loaded::Loaded;
use peristome_runtime::{Lanes, Lcg, Surface, SurfaceKernels, LANES};

/// Values that stress every operation: NaN, infinities, huge and tiny, signed zeros, and
/// arguments past the sines' and the exponential's tabulated ranges.
const ODD: [f64; 10] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1.0e300,
    -1.0e-310,
    0.0,
    -0.0,
    2.0e5,
    -750.0,
    -3.0,
];

/// One lane's point: its jets and (s, theta, s', theta').
#[derive(Clone)]
struct Point {
    jets: Vec<f64>,
    state: [f64; 4],
}

/// A random point of `surface`: mostly on it (s within its knots, the jets it fills), some with
/// the jets scaled by up to 4 either way, some with one jet or coordinate an odd value.
fn point(surface: &Surface, n_inputs: usize, rng: &mut Lcg) -> Point {
    let (s1, sn) = (surface.s1(), surface.sn());
    let s = s1 + (sn - s1) * rng.next_f64();
    let mut jets = vec![0.0; n_inputs];
    surface.fill(s, &mut jets);
    let mut state = [
        s,
        -3.0 + 6.0 * rng.next_f64(),
        -4.0 + 8.0 * rng.next_f64(),
        -6.0 + 12.0 * rng.next_f64(),
    ];
    match rng.below(6) {
        0 => {
            for j in &mut jets {
                *j *= 0.25 + 3.75 * rng.next_f64();
            }
        }
        1 => jets[rng.below(n_inputs)] = ODD[rng.below(ODD.len())],
        2 => state[rng.below(4)] = ODD[rng.below(ODD.len())],
        _ => {}
    }
    Point { jets, state }
}

/// The bits of a value: NaNs too must agree to the payload.
fn bits(x: f64) -> u64 {
    x.to_bits()
}

/// Four points as the runtime passes them: `jets[slot][lane]`, and each coordinate by lane.
fn in_lanes(points: &[Point; LANES]) -> (Vec<Lanes>, [Lanes; 4]) {
    let n = points[0].jets.len();
    let jets = (0..n)
        .map(|slot| std::array::from_fn(|lane| points[lane].jets[slot]))
        .collect();
    let state = std::array::from_fn(|c| std::array::from_fn(|lane| points[lane].state[c]));
    (jets, state)
}

/// Checks `$ty`'s `accel_lanes` against its scalar `accel` in every set at `$trials` random
/// quadruples of points of the config `$text`.
macro_rules! check_model {
    ($ty:ident, $label:expr, $text:expr, $trials:expr) => {{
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
        let scalar = |set: InstructionSet, p: &Point| {
            let fields = p.jets.as_slice().try_into().unwrap();
            let [s, theta, sdot, thetadot] = p.state;
            let a = $ty::accel_with(set, fields, s, theta, sdot, thetadot).unwrap();
            [bits(a.sdd), bits(a.thetadd)]
        };
        let lanes = |set: InstructionSet, points: &[Point; LANES]| {
            let (jets, [s, theta, sdot, thetadot]) = in_lanes(points);
            let fields = jets.as_slice().try_into().unwrap();
            let a = $ty::accel_lanes_with(set, fields, s, theta, sdot, thetadot).unwrap();
            let out: [[u64; 2]; LANES] =
                std::array::from_fn(|l| [bits(a.sdd.0[l]), bits(a.thetadd.0[l])]);
            out
        };
        let mut odd_lanes = 0;
        for trial in 0..$trials {
            let points: [Point; LANES] = std::array::from_fn(|_| point(&surface, n, &mut rng));
            odd_lanes += points
                .iter()
                .filter(|p| !p.jets.iter().chain(&p.state).all(|v| v.abs() < 1.0e5))
                .count();
            for &set in &sets {
                let got = lanes(set, &points);
                for (lane, p) in points.iter().enumerate() {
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
                // The same point in lane 0 and lane 3 (the others different): the same bits.
                let mut moved = points.clone();
                moved[3] = points[0].clone();
                let again = lanes(set, &moved);
                assert_eq!(
                    again[3],
                    got[0],
                    "{}, {}, trial {trial}",
                    $label,
                    set.name()
                );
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

/// A peristome preset written for another model of the same surface.
fn as_model(text: &str, model: &str) -> String {
    text.replacen("\n[", &format!("\nmodel = \"{model}\"\n\n["), 1)
}

#[test]
fn every_lane_of_the_peristome_accel_is_the_scalar_accel() {
    for name in ["example", "ribbed", "toothed", "raised"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        check_model!(Peristome, name, text, 150);
    }
}

#[test]
fn every_lane_of_the_other_models_accel_is_the_scalar_accel() {
    for name in ["example", "ribbed"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        check_model!(
            PeristomeExpanded,
            name,
            &as_model(text, "peristome_expanded"),
            150
        );
    }
    let elliptic = include_str!("../../presets/elliptic.toml");
    check_model!(Elliptic, "elliptic", elliptic, 150);
    let torus = include_str!("../../presets/torus.toml");
    check_model!(Torus, "torus", torus, 150);
}
