//! The seeded random number generator every native bridge uses, so that the same seed gives
//! the same trajectory on every machine and at every thread count.

use rand::{Rng as _, RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// A small, fast, seedable PCG generator with the few draws game engines need.
#[derive(Debug, Clone)]
pub struct Rng(Pcg64Mcg);

impl Rng {
    pub fn seed(seed: u64) -> Self {
        Rng(Pcg64Mcg::seed_from_u64(seed))
    }

    /// Uniform in `lo..=hi` (Python's `randint`).
    pub fn int_inclusive(&mut self, lo: i32, hi: i32) -> i32 {
        self.0.random_range(lo..=hi)
    }

    /// Uniform in `0..n`; `n` must be positive.
    pub fn below(&mut self, n: usize) -> usize {
        self.0.random_range(0..n)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.0.random_bool(p.clamp(0.0, 1.0))
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0.random()
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
}

/// SplitMix64 step: derive a well-mixed seed from another (episode seeds, per-env streams).
pub fn mix_seed(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Fill `out` (one value per component) with uniformly drawn legal values of `mask`.
/// A component with no legal value gets 0, which the bridge then refuses or ignores.
pub fn sample_legal(nvec: &[u32], mask: &[u8], rng: &mut Rng, out: &mut [i32]) {
    let mut offset = 0;
    for (i, slot) in out.iter_mut().enumerate() {
        let n = nvec[i % nvec.len()] as usize;
        let logits = &mask[offset..offset + n];
        offset += n;
        let legal = logits.iter().filter(|&&m| m != 0).count();
        *slot = if legal == 0 {
            0
        } else {
            let k = rng.below(legal);
            logits
                .iter()
                .enumerate()
                .filter(|(_, m)| **m != 0)
                .nth(k)
                .map_or(0, |(v, _)| v as i32)
        };
    }
}
