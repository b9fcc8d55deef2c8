//! Random points for the lane kernels' tests: each lane's jets and coordinates, mostly on a
//! preset's surface, some far off it, and `LANES` of them as the runtime passes them to a lane
//! kernel.

use peristome_runtime::{Lanes, Lcg, Surface, LANES};

/// Values that stress every operation: NaN, infinities, huge and tiny, signed zeros, and
/// arguments past the sines' and the exponential's tabulated ranges.
pub const ODD: [f64; 10] = [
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

/// The bits of a value, every NaN as one: Rust leaves the sign and payload of a NaN that
/// arithmetic makes unspecified, and where two NaNs of different signs meet (at points far off
/// the surface) which one a sum or product passes on is the compiler's choice of operand
/// order, in the scalar kernel and in the lanes alike. The integrator, the area and the fold
/// check read a NaN only as "not finite" (or a comparison that fails), so that their results
/// are the scalar ones whatever its bits.
pub fn bits(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// One lane's point: its jets and its first `C` coordinates of (s, theta, s', theta').
#[derive(Clone)]
pub struct Point<const C: usize> {
    pub jets: Vec<f64>,
    pub state: [f64; C],
}

/// A random point of `surface`: mostly on it (s within its knots, the jets it fills), some with
/// the jets scaled by up to 4 either way, some with one jet or coordinate an odd value.
pub fn point<const C: usize>(surface: &Surface, n_inputs: usize, rng: &mut Lcg) -> Point<C> {
    let (s1, sn) = (surface.s1(), surface.sn());
    let s = s1 + (sn - s1) * rng.next_f64();
    let mut jets = vec![0.0; n_inputs];
    surface.fill(s, &mut jets);
    // s, then theta, s' and theta' in ranges wider than the presets' motions.
    let half_widths = [0.0, 3.0, 4.0, 6.0];
    let mut state: [f64; C] = std::array::from_fn(|c| {
        if c == 0 {
            s
        } else {
            half_widths[c] * (2.0 * rng.next_f64() - 1.0)
        }
    });
    match rng.below(6) {
        0 => {
            for j in &mut jets {
                *j *= 0.25 + 3.75 * rng.next_f64();
            }
        }
        1 => jets[rng.below(n_inputs)] = ODD[rng.below(ODD.len())],
        2 => state[rng.below(C)] = ODD[rng.below(ODD.len())],
        _ => {}
    }
    Point { jets, state }
}

/// `LANES` points as the runtime passes them: `jets[slot][lane]`, and each coordinate by lane.
pub fn in_lanes<const C: usize>(points: &[Point<C>; LANES]) -> (Vec<Lanes>, [Lanes; C]) {
    let n = points[0].jets.len();
    let jets = (0..n)
        .map(|slot| std::array::from_fn(|lane| points[lane].jets[slot]))
        .collect();
    let state = std::array::from_fn(|c| std::array::from_fn(|lane| points[lane].state[c]));
    (jets, state)
}

/// A peristome preset written for another model of the same surface.
pub fn as_model(text: &str, model: &str) -> String {
    text.replacen("\n[", &format!("\nmodel = \"{model}\"\n\n["), 1)
}
