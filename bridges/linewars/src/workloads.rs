//! Reusable workloads for this crate's benchmarks and for outside ones (the same loops the
//! fidelity tests run, minus the bridge).

use bot_host_sdk::{Rng, rng::mix_seed};

use crate::bots::Expert;
use crate::engine::{ActionSet, Game};
use crate::sampling::random_legal_actions;

/// Play `ticks` engine ticks of the expert (player `expert_player`) against a random player that
/// picks uniformly over its legal `dlw13` actions every 10 ticks (the host's `random` agent at
/// the default frame skip). Finished games are restarted from the next seed. Returns the number
/// of games finished. No allocation inside the loop.
pub fn expert_vs_random(game: &mut Game, expert_player: usize, seed: u64, ticks: u64) -> u64 {
    let set = ActionSet::Dlw13;
    let nvec = [set.len() as u32];
    let mut mask = [0u8; 13];
    let mut action = [0i32; 1];
    let mut rng = Rng::seed(mix_seed(seed ^ 0x5EED));
    let mut expert = Expert::new();
    let mut episode = seed;
    let mut finished = 0;
    game.reset(episode);
    let random_player = 1 - expert_player;
    for _ in 0..ticks {
        if game.is_over() {
            finished += 1;
            episode += 1;
            game.reset(episode);
            expert.reset();
        }
        if game.bot_due() {
            for p in 0..2 {
                if p == expert_player {
                    expert.act(game, p);
                } else {
                    set.mask(game, random_player, &mut mask);
                    random_legal_actions(&mask, &nvec, &mut rng, &mut action);
                    game.apply(random_player, set.command(action[0] as usize));
                }
            }
        }
        game.tick();
    }
    finished
}
