//! The random agents, seeded per episode so play is reproducible:
//! - [`Random`] (`random`): for every action component (of every cell), a value drawn
//!   uniformly among those the mask marks legal;
//! - [`Uniform`] (`uniform`): a value drawn uniformly among all of a component's values, legal
//!   or not, as the random players of the original games did (they had no masks; the game
//!   then refuses the illegal order). Use it to reproduce the originals' figures.

use bot_host_sdk::Rng;
use bot_host_sdk::rng::mix_seed;

use crate::{Agent, Batch};

/// One generator per batch row, reseeded at each episode start.
#[derive(Debug, Default)]
struct RowRngs(Vec<Rng>);

impl RowRngs {
    fn get(&mut self, row: usize) -> &mut Rng {
        while self.0.len() <= row {
            let seed = mix_seed(self.0.len() as u64);
            self.0.push(Rng::seed(seed));
        }
        &mut self.0[row]
    }

    fn reset(&mut self, row: usize, seed: u64) {
        *self.get(row) = Rng::seed(mix_seed(seed ^ 0x5241_4E44));
    }
}

/// Uniform over legal actions.
#[derive(Debug, Default)]
pub struct Random {
    rngs: RowRngs,
}

impl Random {
    pub fn new() -> Self {
        Random::default()
    }
}

/// Uniform over all actions, ignoring the mask.
#[derive(Debug, Default)]
pub struct Uniform {
    rngs: RowRngs,
}

impl Uniform {
    pub fn new() -> Self {
        Uniform::default()
    }
}

pub use bot_host_sdk::rng::sample_legal;

impl Agent for Random {
    fn name(&self) -> &str {
        "random"
    }

    fn reset(&mut self, row: usize, seed: u64) {
        self.rngs.reset(row, seed);
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        let len = batch.spec.action.len();
        for &row in rows {
            let mask = batch.mask_row(row);
            let nvec = &batch.spec.action.nvec;
            let out = &mut actions[row * len..(row + 1) * len];
            sample_legal(nvec, mask, self.rngs.get(row), out);
        }
    }
}

impl Agent for Uniform {
    fn name(&self) -> &str {
        "uniform"
    }

    fn reset(&mut self, row: usize, seed: u64) {
        self.rngs.reset(row, seed);
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        let nvec = &batch.spec.action.nvec;
        let len = batch.spec.action.len();
        for &row in rows {
            let rng = self.rngs.get(row);
            for (i, a) in actions[row * len..(row + 1) * len].iter_mut().enumerate() {
                *a = rng.below(nvec[i % nvec.len()] as usize) as i32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_only_legal_values_and_covers_them_all() {
        let nvec = [3u32, 2];
        let mask = [1u8, 0, 1, 0, 1];
        let mut rng = Rng::seed(7);
        let mut seen = [[0u32; 3]; 2];
        for _ in 0..200 {
            let mut out = [9i32; 2];
            sample_legal(&nvec, &mask, &mut rng, &mut out);
            seen[0][out[0] as usize] += 1;
            seen[1][out[1] as usize] += 1;
        }
        assert_eq!(seen[0][1], 0, "value 1 of component 0 is masked");
        assert!(
            seen[0][0] > 50 && seen[0][2] > 50,
            "both legal values drawn: {seen:?}"
        );
        assert_eq!(seen[1], [0, 200, 0]);
    }

    #[test]
    fn per_cell_layout_repeats_the_components() {
        let nvec = [2u32];
        let mask = [0u8, 1, 1, 0];
        let mut out = [7i32; 2];
        sample_legal(&nvec, &mask, &mut Rng::seed(1), &mut out);
        assert_eq!(out, [1, 0]);
    }
}
