//! A fixed pseudo-random sequence for the unit tests' random matrices (a 64-bit linear
//! congruential generator: reproducible, no dependency).

/// Numbers in `[−0.5, 0.5)` from a seed.
pub(crate) struct TestRandom(u64);

impl TestRandom {
    pub(crate) fn new(seed: u64) -> Self {
        TestRandom(seed)
    }

    /// The next number of the sequence.
    pub(crate) fn next_centered(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
