//! The bots that can drive the host's taxi (its own slot, or standing in for a host agent):
//! `manhattan`, the original's co-agent heuristic (§12) applied to taxi 0, and `random`,
//! uniform over the five actions (the original's `ActionSpace.sample` with BUG-1 fixed).

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use crate::engine::{Action, World, source};

pub const BOT_NAMES: [&str; 2] = ["manhattan", "random"];

#[derive(Debug, Clone)]
pub enum Bot {
    Manhattan,
    Random(Pcg64Mcg),
}

impl Bot {
    pub fn by_name(name: &str) -> Option<Bot> {
        match name {
            "manhattan" => Some(Bot::Manhattan),
            "random" => Some(Bot::Random(Pcg64Mcg::seed_from_u64(0))),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Bot::Manhattan => "manhattan",
            Bot::Random(_) => "random",
        }
    }

    /// Restart the bot's own stream for a new episode.
    pub fn reset(&mut self, seed: u64) {
        if let Bot::Random(r) = self {
            *r = Pcg64Mcg::seed_from_u64(seed);
        }
    }

    /// The bot's action for taxi `taxi` of `world`.
    pub fn act(&mut self, world: &World, taxi: usize) -> Action {
        match self {
            Bot::Manhattan => world.manhattan_action(taxi),
            Bot::Random(r) => Action::ALL[source::below(r, 5)],
        }
    }
}
