//! Random actions for benchmarks, tests and outside tools, with the host's `random` agent's
//! meaning: per action component, uniform over the values the mask allows.

use bot_host_sdk::Rng;

/// Fill `out` (one value per action component) with uniformly drawn legal values: the SDK's
/// [`sample_legal`](bot_host_sdk::rng::sample_legal), the host's `random` agent's draws, with
/// this crate's argument order (`mask` first).
pub fn random_legal_actions(mask: &[u8], nvec: &[u32], rng: &mut Rng, out: &mut [i32]) {
    bot_host_sdk::rng::sample_legal(nvec, mask, rng, out);
}

/// Fill `out` with values drawn uniformly over all of each component's `nvec` values, ignoring
/// the mask (how the 2017 original's `rl/rnd` player chose among its 13 actions).
pub fn random_actions(nvec: &[u32], rng: &mut Rng, out: &mut [i32]) {
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = rng.below(nvec[i % nvec.len()] as usize) as i32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_legal_values_are_drawn() {
        let mut rng = Rng::seed(3);
        let mask = [0, 1, 0, 1, 1, 0, 0, 0];
        let mut out = [0i32; 2];
        for _ in 0..200 {
            random_legal_actions(&mask, &[4, 4], &mut rng, &mut out);
            assert!(out[0] == 1 || out[0] == 3);
            assert_eq!(out[1], 0);
        }
        random_legal_actions(&[0, 0], &[2], &mut rng, &mut out[..1]);
        assert_eq!(out[0], 0);
    }
}
