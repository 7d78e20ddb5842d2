//! A small deterministic generator (xorshift64) for the random-state checks, so that every
//! run of a test sees the same states.

/// The generator; the field is the seed (not 0).
pub struct Rng(pub u64);

impl Rng {
    /// The next value, uniform in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// `n` values: the first two (the joints) up to +-`joint`, the others up to +-`elastic`.
    pub fn vec(&mut self, n: usize, joint: f64, elastic: f64) -> Vec<f64> {
        (0..n)
            .map(|i| if i < 2 { joint } else { elastic } * self.next())
            .collect()
    }
}
