//! Helpers shared by the integration tests: play whole games through `DirectPool`.
#![allow(dead_code)]

use bot_host_sdk::{DirectPool, Rng, rng::mix_seed};
use linewars::{LineWars, random_actions, random_legal_actions};

/// How the host-driven slot picks its action every environment step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HostPolicy {
    /// Uniform over the legal actions (the host's `random` agent).
    MaskedRandom,
    /// Uniform over all actions (the 2017 original's `rl/rnd` player).
    UnmaskedRandom,
    /// Always action `a`.
    Fixed(i32),
}

/// Play one game per seed, all in one pool of `seeds.len()` envs; returns each game's winner
/// (game-order player index) and its number of environment steps.
pub fn play(config: &str, seeds: &[u64], policy: HostPolicy) -> Vec<(usize, u64)> {
    let n = seeds.len();
    let mut pool = DirectPool::<LineWars>::new(config, n).expect("pool");
    let ids: Vec<u32> = (0..n as u32).collect();
    pool.reset(&ids, seeds).expect("reset");
    let spec = pool.spec().clone();
    let rows = spec.host_slots();
    let nvec = spec.action.nvec.clone();
    let mask_row = spec.action.mask_len();
    let mut rngs: Vec<Rng> = (0..n * rows)
        .map(|r| Rng::seed(mix_seed(seeds[r / rows.max(1)] ^ (r as u64) << 32)))
        .collect();
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let mut winner = vec![usize::MAX; n];
    let mut steps = vec![0u64; n];
    let mut live: Vec<u32> = ids.clone();
    while !live.is_empty() {
        for &id in &live {
            for s in 0..rows {
                let row = id as usize * rows + s;
                let out = &mut actions[row..row + 1];
                match policy {
                    HostPolicy::MaskedRandom => random_legal_actions(
                        &pool.mask[row * mask_row..(row + 1) * mask_row],
                        &nvec,
                        &mut rngs[row],
                        out,
                    ),
                    HostPolicy::UnmaskedRandom => random_actions(&nvec, &mut rngs[row], out),
                    HostPolicy::Fixed(a) => out[0] = a,
                }
            }
        }
        pool.step(&live, &actions).expect("step");
        for &id in &live {
            let env = id as usize;
            steps[env] += 1;
            if pool.terminated[env] != 0 || pool.truncated[env] != 0 {
                let over = pool
                    .env_events(env)
                    .iter()
                    .find(|e| e.kind == bot_host_sdk::event_kind::GAME_OVER)
                    .expect("a GAME_OVER event on the final step");
                winner[env] = over.player as usize;
            }
        }
        live.retain(|&id| winner[id as usize] == usize::MAX);
    }
    winner.into_iter().zip(steps).collect()
}

/// Wins of player `p` among `results`.
pub fn wins(results: &[(usize, u64)], p: usize) -> usize {
    results.iter().filter(|(w, _)| *w == p).count()
}
