//! Helpers of the tests that compare the emitted kernels' elementary functions with libm: a
//! reproducible uniform stream and errors in units in the last place.

/// A reproducible uniform stream on [0, 1) (SplitMix64).
pub struct Uniform(pub u64);

impl Uniform {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The larger of two errors, NaN counting as infinite (`f64::max` would drop it).
pub fn worse(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::INFINITY
    } else {
        a.max(b)
    }
}

/// |a - b| in units in the last place of b (b's spacing, floored at that of the smallest normal).
pub fn ulps(a: f64, b: f64) -> f64 {
    let spacing = f64::from_bits(b.abs().max(f64::MIN_POSITIVE).to_bits() + 1)
        - b.abs().max(f64::MIN_POSITIVE);
    (a - b).abs() / spacing
}
