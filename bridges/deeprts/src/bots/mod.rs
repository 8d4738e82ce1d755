//! Built-in opponents. Each decides one action per environment step for its player, through
//! the same actions an agent has, so frame skip and selection cost them what they cost agents.

pub mod random;
pub mod rules;

use crate::engine::{Action, ActionSet, Game};

pub use random::RandomBot;
pub use rules::RulesBot;

/// Names accepted in `players` and as `--opponent`.
pub const BOT_NAMES: [&str; 2] = ["random", "rules"];

/// A built-in bot driving one player slot.
#[derive(Debug)]
pub enum Bot {
    Random(RandomBot),
    Rules(Box<RulesBot>),
}

impl Bot {
    /// A bot by name, with buffers for a map of `tiles` tiles.
    pub fn by_name(name: &str, tiles: usize) -> Option<Bot> {
        match name {
            "random" => Some(Bot::Random(RandomBot::new(0))),
            "rules" => Some(Bot::Rules(Box::new(RulesBot::new(tiles)))),
            _ => None,
        }
    }

    /// Start an episode with the bot's own seed.
    pub fn reset(&mut self, seed: u64) {
        match self {
            Bot::Random(b) => b.reset(seed),
            Bot::Rules(_) => {}
        }
    }

    /// This step's action for player `me`; `set` is the environment's action set.
    pub fn act(&mut self, game: &Game, me: usize, set: ActionSet) -> Action {
        match self {
            Bot::Random(b) => b.act(game, me, set),
            Bot::Rules(b) => b.act(game, me),
        }
    }
}
