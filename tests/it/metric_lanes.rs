//! The metric and the tangents at eight values of theta at one s, split as the area's
//! quadrature and the fold check call them (`metric_free_at_s` then `metric_lanes_from`, the
//! same for the tangents), against the scalar kernels at each lane's point: the same bits in
//! every lane (every NaN as one, see [`bits`]), for every model and every instruction set this
//! CPU runs; and the area by lanes against the scalar route, to the bit, on every preset.

use peristome::kernels::{Elliptic, InstructionSet, Peristome, PeristomeExpanded, Torus};
use peristome::loaded::Loaded;
use peristome_runtime::{
    area, area_converged, area_converged_scalar, area_scalar, Lanes, Lcg, SurfaceKernels,
    AREA_MAX_PANELS, LANES,
};

use crate::support::lanes::{as_model, bits, point, Point};

/// The bits of each lane `lane` of `N` lane values, every NaN as one.
fn lane_bits<const N: usize>(values: [Lanes; N], lane: usize) -> [u64; N] {
    values.map(|c| bits(c[lane]))
}

/// Checks `$ty`'s split metric and tangents against its scalar `metric` and `tangents` in every
/// set (and the trait's dispatched versions) at `$trials` random points of the config `$text`:
/// lane 0's s and jets, and the points' thetas.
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
        let mut rng = Lcg(0xa4ea ^ n as u64);
        let sets: Vec<InstructionSet> = InstructionSet::ALL
            .into_iter()
            .filter(|set| set.runs_here())
            .collect();
        assert!(sets.contains(&InstructionSet::Baseline));
        let mut odd = 0;
        for trial in 0..$trials {
            let points: [Point<2>; LANES] = std::array::from_fn(|_| point(&surface, n, &mut rng));
            let (at_jets, at_s) = (points[0].jets.as_slice(), points[0].state[0]);
            let theta: Lanes = std::array::from_fn(|lane| points[lane].state[1]);
            let ordinary = |v: &f64| v.abs() < 1.0e5;
            odd += usize::from(!at_jets.iter().chain([&at_s]).all(ordinary))
                + theta.iter().filter(|t| !ordinary(t)).count();
            let fields = at_jets.try_into().unwrap();
            for &set in &sets {
                let free = $ty::metric_free_with(set, fields, at_s).unwrap();
                let m = $ty::metric_lanes_from_with(set, fields, &free, at_s, theta).unwrap();
                let free = $ty::tangents_free_with(set, fields, at_s).unwrap();
                let t = $ty::tangents_lanes_from_with(set, fields, &free, at_s, theta).unwrap();
                for lane in 0..LANES {
                    let want = $ty::metric_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        lane_bits([m.g11.0, m.g12.0, m.g22.0, m.sqrt_det.0], lane),
                        [want.g11, want.g12, want.g22, want.sqrt_det].map(bits),
                        "{} ({}), {}, metric, trial {trial}, lane {lane}: s {at_s}, theta {:?}, \
                         jets {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        theta,
                        at_jets
                    );
                    let want = $ty::tangents_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        lane_bits(
                            [t.ps_t.0, t.ps_n.0, t.ps_b.0, t.pt_t.0, t.pt_n.0, t.pt_b.0],
                            lane
                        ),
                        [want.ps_t, want.ps_n, want.ps_b, want.pt_t, want.pt_n, want.pt_b]
                            .map(bits),
                        "{} ({}), {}, tangents, trial {trial}, lane {lane}: s {at_s}, theta {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        theta
                    );
                }
            }
            // What the trait dispatches.
            let (mut free_m, mut free_t) = (Vec::new(), Vec::new());
            kernels.metric_free_at_s(at_jets, at_s, &mut free_m);
            kernels.tangents_free_at_s(at_jets, at_s, &mut free_t);
            let m = kernels.metric_lanes_from(at_jets, at_s, &free_m, theta);
            let t = kernels.tangents_lanes_from(at_jets, at_s, &free_t, theta);
            for lane in 0..LANES {
                let want = kernels.metric(at_jets, at_s, theta[lane]);
                assert_eq!(
                    lane_bits([m.g11, m.g12, m.g22, m.sqrt_det], lane),
                    [want.g11, want.g12, want.g22, want.sqrt_det].map(bits),
                    "{}, dispatched metric, trial {trial}, lane {lane}",
                    $label
                );
                let want = kernels.tangents(at_jets, at_s, theta[lane]);
                assert_eq!(
                    (lane_bits(t.ps, lane), lane_bits(t.pt, lane)),
                    (want.ps.map(bits), want.pt.map(bits)),
                    "{}, dispatched tangents, trial {trial}, lane {lane}",
                    $label
                );
            }
        }
        assert!(
            odd > 0,
            "{}: some points must be far off the surface",
            $label
        );
    }};
}

#[test]
fn every_lane_of_the_metric_is_the_scalar_metric() {
    for name in ["example", "ribbed", "toothed", "raised"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        check_model!(Peristome, name, text, 100);
    }
    for name in ["example", "ribbed"] {
        let (_, text) = peristome::presets::by_name(name).unwrap();
        let text = as_model(text, "peristome_expanded");
        check_model!(PeristomeExpanded, name, &text, 100);
    }
    let elliptic = include_str!("../../presets/elliptic.toml");
    check_model!(Elliptic, "elliptic", elliptic, 100);
    let torus = include_str!("../../presets/torus.toml");
    check_model!(Torus, "torus", torus, 100);
}

#[test]
fn the_area_by_lanes_is_the_scalar_area_to_the_bit_on_every_preset() {
    let mut names = 0;
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/presets")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let label = path.display().to_string();
        let loaded = Loaded::from_text(&text, &label).expect("the preset loads");
        let kernels = loaded.kernels();
        let (surface, _) = loaded.surface().expect("the surface prepares");
        // As a capture computes it (ribs removed), and on the surface itself.
        for surface in [surface.without_ribs(), surface] {
            let lanes = area_converged(&surface, kernels, 1e-9, AREA_MAX_PANELS);
            let scalar = area_converged_scalar(&surface, kernels, 1e-9, AREA_MAX_PANELS);
            assert!(lanes.value > 0.0, "{label}: {lanes:?}");
            assert_eq!(
                [lanes.value.to_bits(), lanes.error.to_bits()],
                [scalar.value.to_bits(), scalar.error.to_bits()],
                "{label}: {lanes:?} against {scalar:?}"
            );
            // An odd number of panels and a larger even one (each panel's 8 nodes one call).
            for panels in [5, 16] {
                let (lanes, scalar) = (
                    area(&surface, kernels, panels),
                    area_scalar(&surface, kernels, panels),
                );
                assert_eq!(
                    [lanes.value.to_bits(), lanes.error.to_bits()],
                    [scalar.value.to_bits(), scalar.error.to_bits()],
                    "{label}, {panels} panels: {lanes:?} against {scalar:?}"
                );
            }
        }
        names += 1;
    }
    assert_eq!(names, 9, "every preset");
}
