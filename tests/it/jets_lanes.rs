//! The jets of 8 points at once (`fill_varying_lanes`, for the lane-batched integrator) equal
//! the scalar `fill_varying` at each lane's s to the bit, on every preset and on a base curve
//! through points, at random s and at the awkward ones (knots, ends, beyond them, NaN), in
//! every lane position, in the dispatched (AVX2 where the CPU has it) and the baseline copy,
//! with at most 4 pieces (the presets) and more (the example on 7 knots).

use std::f64::consts::PI;

use peristome::loaded::Loaded;
use peristome_runtime::{Lanes, Surface, LANES};
use proptest::prelude::*;

/// Every preset's surface, and the example's with its ellipse replaced by a curve through
/// points (the quintic splines' lanes).
fn surfaces() -> Vec<(String, Surface)> {
    let mut texts: Vec<(String, String)> = peristome::presets::ALL
        .iter()
        .map(|(name, _, text)| (name.to_string(), text.to_string()))
        .collect();
    let (_, example) = peristome::presets::DEFAULT;
    let n = 9;
    let s: Vec<f64> = (0..n).map(|i| PI * i as f64 / (n - 1) as f64).collect();
    let x: Vec<f64> = s.iter().map(|s| s.sin()).collect();
    let y: Vec<f64> = s.iter().map(|s| -1.5 * s.cos() + 0.1 * s * s).collect();
    let points = example.replace(
        "kind = \"ellipse\"\na = 1.0\nb = 1.5",
        &format!("kind = \"points\"\ns = {s:?}\nx = {x:?}\ny = {y:?}"),
    );
    assert_ne!(
        points, example,
        "the example's base curve should be replaced"
    );
    texts.push(("example through points".to_string(), points));
    // More than 4 pieces (the lane table's columns padded from 6 to 8 pieces, read by a load
    // per lane rather than one permute of 4).
    let seven = (0..7).map(|i| PI * f64::from(i) / 6.0).collect::<Vec<_>>();
    let of = |values: [f64; 7]| format!("{values:?}");
    let many_knots = example.replace(
        "s      = [0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345, 3.141592653589793]\n\
         h2     = [0.0, 0.01, 0.03, 0.08, 0.15]\n\
         r0     = [0.10, 0.11, 0.12, 0.14, 0.16]\n\
         f      = [0.0, 0.15, 0.30, 0.20, 0.10]\n\
         varphi = [0.0, 0.03, 0.06, 0.03, 0.0]\n\
         Theta  = [0.0, 0.08, 0.12, 0.08, 0.0]\n\
         theta1 = [-1.4, -1.35, -1.3, -1.3, -1.3]\n\
         theta2 = [2.3, 2.4, 2.6, 2.5, 2.4]\n",
        &format!(
            "s = {seven:?}\nh2 = {}\nr0 = {}\nf = {}\nvarphi = {}\nTheta = {}\ntheta1 = {}\n\
             theta2 = {}\n",
            of([0.0, 0.01, 0.02, 0.03, 0.06, 0.1, 0.15]),
            of([0.10, 0.105, 0.11, 0.12, 0.13, 0.14, 0.16]),
            of([0.0, 0.1, 0.2, 0.3, 0.25, 0.2, 0.1]),
            of([0.0, 0.02, 0.04, 0.06, 0.04, 0.02, 0.0]),
            of([0.0, 0.05, 0.1, 0.12, 0.1, 0.05, 0.0]),
            of([-1.4, -1.38, -1.35, -1.3, -1.3, -1.3, -1.3]),
            of([2.3, 2.35, 2.4, 2.6, 2.55, 2.5, 2.4]),
        ),
    );
    assert_ne!(
        many_knots, example,
        "the example's parameters should be replaced"
    );
    texts.push(("example on 7 knots".to_string(), many_knots));
    texts
        .into_iter()
        .map(|(name, text)| {
            let loaded = Loaded::from_text(&text, "preset.toml").unwrap();
            (name, loaded.surface().unwrap().0)
        })
        .collect()
}

/// Every slot of every lane against the scalar fill at that lane's s, bit for bit.
fn assert_lanes_equal_scalar(name: &str, surface: &Surface, s: Lanes) {
    let mut lanes = vec![[0.0; LANES]; surface.len()];
    surface.fill_constants_lanes(&mut lanes);
    surface.fill_varying_lanes(s, &mut lanes);
    // The baseline copy (SSE2 on x86-64) gives the same bits as the dispatched one (AVX2 where
    // the CPU has it).
    let mut baseline = lanes.clone();
    surface.fill_varying_lanes_baseline(s, &mut baseline);
    for (slot, (a, b)) in lanes.iter().zip(&baseline).enumerate() {
        assert_eq!(
            a.map(f64::to_bits),
            b.map(f64::to_bits),
            "{name}: slot {slot} at {s:?}, dispatched and baseline"
        );
    }
    let mut scalar = vec![0.0; surface.len()];
    for (lane, &s) in s.iter().enumerate() {
        surface.fill(s, &mut scalar);
        for (slot, (value, lanes)) in scalar.iter().zip(&lanes).enumerate() {
            assert_eq!(
                value.to_bits(),
                lanes[lane].to_bits(),
                "{name}: slot {slot}, lane {lane} at s = {s:e}: scalar {value:e}, lanes {:e}",
                lanes[lane]
            );
        }
    }
}

#[test]
fn jets_in_lanes_equal_the_scalar_jets_at_knots_ends_beyond_and_nan() {
    let surfaces = surfaces();
    assert_eq!(
        surfaces.len(),
        11,
        "nine presets, the curve through points and the example on 7 knots"
    );
    for (name, surface) in &surfaces {
        let (s1, sn) = (surface.s1(), surface.sn());
        let mut awkward: Vec<f64> = surface.config.parameters.s.clone();
        // Just beside every knot (the count of knots at or below s in the lanes' search
        // against the scalar binary search).
        for &k in &surface.config.parameters.s {
            awkward.extend([k.next_down(), k.next_up()]);
        }
        awkward.extend([
            s1.next_down(),
            s1.next_up(),
            sn.next_down(),
            sn.next_up(),
            s1 - 0.25,
            sn + 0.25,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]);
        let middle = 0.5 * (s1 + sn);
        for &odd in &awkward {
            // The awkward s in every lane position, the others on other pieces.
            for position in 0..LANES {
                let mut s: Lanes = std::array::from_fn(|l| s1 + (sn - s1) * (0.1 + 0.1 * l as f64));
                s[position] = odd;
                assert_lanes_equal_scalar(name, surface, s);
            }
            assert_lanes_equal_scalar(name, surface, [odd; LANES]);
            let alternating = std::array::from_fn(|l| if l % 2 == 0 { odd } else { middle });
            assert_lanes_equal_scalar(name, surface, alternating);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn jets_in_lanes_equal_the_scalar_jets_at_random_s(
        u in prop::array::uniform8(-0.05f64..1.05),
        rotation in 0..LANES,
    ) {
        thread_local! { static SURFACES: Vec<(String, Surface)> = surfaces(); }
        SURFACES.with(|surfaces| {
            for (name, surface) in surfaces {
                let (s1, sn) = (surface.s1(), surface.sn());
                let mut s: Lanes = u.map(|u| s1 + (sn - s1) * u);
                assert_lanes_equal_scalar(name, surface, s);
                // The lane a point sits in does not matter.
                s.rotate_left(rotation);
                assert_lanes_equal_scalar(name, surface, s);
            }
        });
    }
}
