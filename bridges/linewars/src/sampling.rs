//! Random actions for benchmarks, tests and outside tools, with the host's `random` agent's
//! meaning: per action component, uniform over the values the mask allows.

use bot_host_sdk::Rng;

/// Fill `out` (one value per action component) with uniformly drawn legal values.
///
/// `mask` is one row of the pool's mask (one byte per logit, components laid out one after the
/// other, `nvec[i % nvec.len()]` logits for component `i`), `nvec` the spec's `action.nvec`, and
/// `out` one row of the action buffer. A component with no legal value gets 0. The draws are
/// the same as the host's `random` agent's for the same `rng` state (one `below(legal)` draw per
/// component, then the k-th legal value).
pub fn random_legal_actions(mask: &[u8], nvec: &[u32], rng: &mut Rng, out: &mut [i32]) {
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
