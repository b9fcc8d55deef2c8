//! The metric at four points at once (`metric_lanes`) and at four values of theta at one s
//! (`metric_lanes_at_s`, what the area's quadrature calls), and the tangents at four values of
//! theta at one s (`tangents_lanes_at_s`, what the fold check calls with the metric), against
//! the scalar kernels at each lane's point: the same bits in every lane, for every model and
//! every instruction set this CPU runs; and the area by lanes against the scalar route, to the
//! bit, on every preset.

use peristome::kernels::{Elliptic, InstructionSet, Peristome, PeristomeExpanded, Torus};
use peristome::loaded::Loaded;
use peristome_runtime::{
    area, area_converged, area_converged_scalar, area_scalar, Lcg, SurfaceKernels, AREA_MAX_PANELS,
    LANES,
};

use crate::support::lanes::{in_lanes, point, Point};

/// Checks `$ty`'s `metric_lanes` against its scalar `metric` in every set (and the trait's
/// dispatched versions) at `$trials` random quadruples of points of the config `$text`; every
/// other trial the four points share one s and its jets, as in the area's quadrature.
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
        let bits = |m: [f64; 4]| m.map(f64::to_bits);
        let mut odd_lanes = 0;
        for trial in 0..$trials {
            let mut points: [Point<2>; LANES] =
                std::array::from_fn(|_| point(&surface, n, &mut rng));
            if trial % 2 == 1 {
                for lane in 1..LANES {
                    points[lane].jets = points[0].jets.clone();
                    points[lane].state[0] = points[0].state[0];
                }
            }
            odd_lanes += points
                .iter()
                .filter(|p| !p.jets.iter().chain(&p.state).all(|v| v.abs() < 1.0e5))
                .count();
            let (jets, [s, theta]) = in_lanes(&points);
            let fields = jets.as_slice().try_into().unwrap();
            for &set in &sets {
                let m = $ty::metric_lanes_with(set, fields, s, theta).unwrap();
                for (lane, p) in points.iter().enumerate() {
                    let want = $ty::metric_with(
                        set,
                        p.jets.as_slice().try_into().unwrap(),
                        p.state[0],
                        p.state[1],
                    )
                    .unwrap();
                    assert_eq!(
                        bits([
                            m.g11.0[lane],
                            m.g12.0[lane],
                            m.g22.0[lane],
                            m.sqrt_det.0[lane]
                        ]),
                        bits([want.g11, want.g12, want.g22, want.sqrt_det]),
                        "{} ({}), {}, trial {trial}, lane {lane}: jets {:?}, state {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        p.jets,
                        p.state
                    );
                }
            }
            // Four values of theta at lane 0's s and jets (what the area's quadrature calls).
            let (at_jets, at_s) = (points[0].jets.as_slice(), points[0].state[0]);
            for &set in &sets {
                let fields = at_jets.try_into().unwrap();
                let m = $ty::metric_lanes_at_s_with(set, fields, at_s, theta).unwrap();
                for lane in 0..LANES {
                    let want = $ty::metric_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        bits([
                            m.g11.0[lane],
                            m.g12.0[lane],
                            m.g22.0[lane],
                            m.sqrt_det.0[lane]
                        ]),
                        bits([want.g11, want.g12, want.g22, want.sqrt_det]),
                        "{} ({}), {}, at one s, trial {trial}, lane {lane}: s {at_s}, theta {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        theta
                    );
                }
            }
            // The tangents at the same four thetas (what the fold check calls with the metric).
            fn tbits<const N: usize>(t: [[f64; LANES]; N], lane: usize) -> [u64; N] {
                t.map(|c| c[lane].to_bits())
            }
            for &set in &sets {
                let fields = at_jets.try_into().unwrap();
                let t = $ty::tangents_lanes_at_s_with(set, fields, at_s, theta).unwrap();
                for lane in 0..LANES {
                    let want = $ty::tangents_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        tbits([t.ps_t.0, t.ps_n.0, t.ps_b.0], lane),
                        [want.ps_t, want.ps_n, want.ps_b].map(f64::to_bits),
                        "{} ({}), {}, P_s at one s, trial {trial}, lane {lane}: s {at_s}, theta {:?}",
                        $label,
                        stringify!($ty),
                        set.name(),
                        theta
                    );
                    assert_eq!(
                        tbits([t.pt_t.0, t.pt_n.0, t.pt_b.0], lane),
                        [want.pt_t, want.pt_n, want.pt_b].map(f64::to_bits),
                        "{} ({}), {}, P_theta at one s, trial {trial}, lane {lane}",
                        $label,
                        stringify!($ty),
                        set.name()
                    );
                }
            }
            // Split in two (what does not read theta once per s, then four thetas from it), as
            // the area and the fold check call them, in every set and dispatched.
            for &set in &sets {
                let fields = at_jets.try_into().unwrap();
                let free = $ty::metric_free_with(set, fields, at_s).unwrap();
                let m = $ty::metric_lanes_from_with(set, fields, &free, at_s, theta).unwrap();
                let free = $ty::tangents_free_with(set, fields, at_s).unwrap();
                let t = $ty::tangents_lanes_from_with(set, fields, &free, at_s, theta).unwrap();
                for lane in 0..LANES {
                    let want = $ty::metric_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        bits([m.g11.0[lane], m.g12.0[lane], m.g22.0[lane], m.sqrt_det.0[lane]]),
                        bits([want.g11, want.g12, want.g22, want.sqrt_det]),
                        "{} ({}), {}, metric from the free part, trial {trial}, lane {lane}",
                        $label,
                        stringify!($ty),
                        set.name()
                    );
                    let want = $ty::tangents_with(set, fields, at_s, theta[lane]).unwrap();
                    assert_eq!(
                        tbits([t.ps_t.0, t.ps_n.0, t.ps_b.0, t.pt_t.0, t.pt_n.0, t.pt_b.0], lane),
                        [want.ps_t, want.ps_n, want.ps_b, want.pt_t, want.pt_n, want.pt_b]
                            .map(f64::to_bits),
                        "{} ({}), {}, tangents from the free part, trial {trial}, lane {lane}",
                        $label,
                        stringify!($ty),
                        set.name()
                    );
                }
            }
            let (mut free_m, mut free_t) = (Vec::new(), Vec::new());
            kernels.metric_free_at_s(at_jets, at_s, &mut free_m);
            kernels.tangents_free_at_s(at_jets, at_s, &mut free_t);
            let m = kernels.metric_lanes_from(at_jets, at_s, &free_m, theta);
            let t = kernels.tangents_lanes_from(at_jets, at_s, &free_t, theta);
            for lane in 0..LANES {
                let want = kernels.metric(at_jets, at_s, theta[lane]);
                assert_eq!(
                    bits([m.g11[lane], m.g12[lane], m.g22[lane], m.sqrt_det[lane]]),
                    bits([want.g11, want.g12, want.g22, want.sqrt_det]),
                    "{}, dispatched metric from the free part, trial {trial}, lane {lane}",
                    $label
                );
                let want = kernels.tangents(at_jets, at_s, theta[lane]);
                assert_eq!(
                    (tbits(t.ps, lane), tbits(t.pt, lane)),
                    (want.ps.map(f64::to_bits), want.pt.map(f64::to_bits)),
                    "{}, dispatched tangents from the free part, trial {trial}, lane {lane}",
                    $label
                );
            }
            let t = kernels.tangents_lanes_at_s(at_jets, at_s, theta);
            for lane in 0..LANES {
                let want = kernels.tangents(at_jets, at_s, theta[lane]);
                assert_eq!(
                    (tbits(t.ps, lane), tbits(t.pt, lane)),
                    (want.ps.map(f64::to_bits), want.pt.map(f64::to_bits)),
                    "{}, dispatched tangents at one s, trial {trial}, lane {lane}",
                    $label
                );
            }
            let m = kernels.metric_lanes_at_s(at_jets, at_s, theta);
            for lane in 0..LANES {
                let want = kernels.metric(at_jets, at_s, theta[lane]);
                assert_eq!(
                    bits([m.g11[lane], m.g12[lane], m.g22[lane], m.sqrt_det[lane]]),
                    bits([want.g11, want.g12, want.g22, want.sqrt_det]),
                    "{}, dispatched at one s, trial {trial}, lane {lane}",
                    $label
                );
            }
            // What the trait dispatches for points anywhere.
            let m = kernels.metric_lanes(&jets, s, theta);
            for (lane, p) in points.iter().enumerate() {
                let want = kernels.metric(&p.jets, p.state[0], p.state[1]);
                assert_eq!(
                    bits([m.g11[lane], m.g12[lane], m.g22[lane], m.sqrt_det[lane]]),
                    bits([want.g11, want.g12, want.g22, want.sqrt_det]),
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
            // An odd number of panels: a panel's 8 nodes straddle two calls of four.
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
