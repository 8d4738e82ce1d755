//! The engine's own seeded generator (PCG-XSH-RR 64/32), so that the engine needs nothing
//! from the SDK and the same seed gives the same game on every machine.

/// A small deterministic generator: damage rolls and spawn rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GameRng {
    state: u64,
}

const MULT: u64 = 6_364_136_223_846_793_005;
const INC: u64 = 1_442_695_040_888_963_407;

impl GameRng {
    pub fn new(seed: u64) -> GameRng {
        // SplitMix64 whitening so that nearby seeds give unrelated streams.
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        let mut r = GameRng { state: 0 };
        r.state = (z ^ (z >> 31)).wrapping_add(INC);
        r.next_u32();
        r
    }

    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(MULT).wrapping_add(INC);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform in `0..n` (Lemire's unbiased method); `n` must be positive.
    #[inline]
    pub fn below(&mut self, n: u32) -> u32 {
        debug_assert!(n > 0);
        let mut m = self.next_u32() as u64 * n as u64;
        if (m as u32) < n {
            let t = n.wrapping_neg() % n;
            while (m as u32) < t {
                m = self.next_u32() as u64 * n as u64;
            }
        }
        (m >> 32) as u32
    }

    /// Uniform in `lo..=hi` (Python's `randint`).
    #[inline]
    pub fn int_inclusive(&mut self, lo: i32, hi: i32) -> i32 {
        lo + self.below((hi - lo + 1) as u32) as i32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_and_in_range() {
        let mut a = GameRng::new(7);
        let mut b = GameRng::new(7);
        let mut seen = [0u32; 3];
        for _ in 0..3000 {
            let x = a.int_inclusive(2, 4);
            assert_eq!(x, b.int_inclusive(2, 4));
            seen[(x - 2) as usize] += 1;
        }
        assert!(seen.iter().all(|&c| c > 800), "{seen:?}");
        assert_ne!(GameRng::new(1).next_u32(), GameRng::new(2).next_u32());
    }
}
