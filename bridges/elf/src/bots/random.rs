//! The built-in `random` player: uniform over the legal actions of a mask, from a stream
//! seeded per episode. It decides at the learner's frame skip.

use bot_host_sdk::Rng;

/// A uniformly drawn index among those with `mask[i] != 0` (0 when none is set).
pub fn pick_uniform(mask: &[u8], rng: &mut Rng) -> usize {
    let legal = mask.iter().filter(|&&m| m != 0).count();
    if legal == 0 {
        return 0;
    }
    let k = rng.below(legal);
    mask.iter()
        .enumerate()
        .filter(|(_, m)| **m != 0)
        .nth(k)
        .map_or(0, |(i, _)| i)
}
