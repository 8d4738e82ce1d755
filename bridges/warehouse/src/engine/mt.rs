//! CPython's `random.Random` core, as far as the delivery-point layout needs it: MT19937 seeded
//! through `init_by_array` with the 32-bit words of a non-negative integer seed, and
//! `random()` = ((a >> 5) * 2^26 + (b >> 6)) / 2^53 from two consecutive outputs.
//!
//! It exists so that the original's layouts (its fixed `random.Random(555)`) come out bit for bit;
//! nothing else in the engine draws from it.

const N: usize = 624;
const M: usize = 397;

/// The Mersenne Twister state of one `random.Random(seed)`.
#[derive(Debug, Clone)]
pub struct PyRandom {
    mt: Box<[u32; N]>,
    index: usize,
}

impl PyRandom {
    /// `random.Random(seed)` for an integer seed (CPython hashes the absolute value's 32-bit
    /// words, least significant first; 0 is the single word 0).
    pub fn new(seed: u64) -> PyRandom {
        let lo = seed as u32;
        let hi = (seed >> 32) as u32;
        let key: &[u32] = if hi == 0 { &[lo] } else { &[lo, hi] };
        let mut r = PyRandom {
            mt: Box::new([0; N]),
            index: N,
        };
        r.init_by_array(key);
        r
    }

    fn init_genrand(&mut self, s: u32) {
        self.mt[0] = s;
        for i in 1..N {
            let prev = self.mt[i - 1];
            self.mt[i] = 1_812_433_253u32
                .wrapping_mul(prev ^ (prev >> 30))
                .wrapping_add(i as u32);
        }
        self.index = N;
    }

    fn init_by_array(&mut self, key: &[u32]) {
        self.init_genrand(19_650_218);
        let mut i = 1usize;
        let mut j = 0usize;
        for _ in 0..N.max(key.len()) {
            let prev = self.mt[i - 1];
            self.mt[i] = (self.mt[i] ^ (prev ^ (prev >> 30)).wrapping_mul(1_664_525))
                .wrapping_add(key[j])
                .wrapping_add(j as u32);
            i += 1;
            j += 1;
            if i >= N {
                self.mt[0] = self.mt[N - 1];
                i = 1;
            }
            if j >= key.len() {
                j = 0;
            }
        }
        for _ in 0..N - 1 {
            let prev = self.mt[i - 1];
            self.mt[i] = (self.mt[i] ^ (prev ^ (prev >> 30)).wrapping_mul(1_566_083_941))
                .wrapping_sub(i as u32);
            i += 1;
            if i >= N {
                self.mt[0] = self.mt[N - 1];
                i = 1;
            }
        }
        self.mt[0] = 0x8000_0000;
    }

    fn twist(&mut self) {
        for k in 0..N {
            let y = (self.mt[k] & 0x8000_0000) | (self.mt[(k + 1) % N] & 0x7fff_ffff);
            let mut v = self.mt[(k + M) % N] ^ (y >> 1);
            if y & 1 != 0 {
                v ^= 0x9908_b0df;
            }
            self.mt[k] = v;
        }
        self.index = 0;
    }

    /// One tempered 32-bit output (`genrand_uint32`).
    pub fn next_u32(&mut self) -> u32 {
        if self.index >= N {
            self.twist();
        }
        let mut y = self.mt[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9d2c_5680;
        y ^= (y << 15) & 0xefc6_0000;
        y ^= y >> 18;
        y
    }

    /// `random.random()`: a double in [0, 1) with 53 random bits.
    pub fn random(&mut self) -> f64 {
        let a = (self.next_u32() >> 5) as f64;
        let b = (self.next_u32() >> 6) as f64;
        (a * 67_108_864.0 + b) * (1.0 / 9_007_199_254_740_992.0)
    }

    /// `random.uniform(lo, hi)` = lo + (hi - lo) * random().
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.random()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects bit-compatibility with CPython: these are `random.Random(555).random()` and
    /// `random.Random(0)` and `random.Random(2**40 + 7)`'s first outputs as CPython 3.11 prints them.
    #[test]
    fn matches_cpython_outputs() {
        let mut r = PyRandom::new(555);
        let got = [r.random(), r.random(), r.random()];
        assert_eq!(
            got,
            [0.19334525074470776, 0.1610558787597327, 0.5612225436326006]
        );
        let mut z = PyRandom::new(0);
        assert_eq!(z.random(), 0.8444218515250481);
        // A seed of two 32-bit words.
        let mut big = PyRandom::new((1 << 40) + 7);
        assert_eq!(big.random(), 0.6137037779936511);
    }
}
