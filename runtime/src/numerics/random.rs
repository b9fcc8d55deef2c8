//! Reproducible pseudo-random numbers for checks and tests (a 64-bit linear congruential
//! generator, Knuth's MMIX constants).
// Hand-written: deterministic sequences in a dozen lines; statistical quality is not needed.

/// A 64-bit LCG.
#[derive(Clone, Debug)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The next raw value (the high 47 bits of the state).
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 17
    }

    /// A number in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.next_u64() as f64 / (1u64 << 47) as f64
    }

    /// A whole number in [0, n).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}
