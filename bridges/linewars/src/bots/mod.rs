//! Built-in bots that can drive a player slot inside the bridge.
//!
//! - `expert`: the 2017 hand-coded expert ([`expert::Expert`]), acting every 10 ticks.
//! - `idle`: never acts (a no-op every decision).

pub mod expert;

pub use expert::Expert;

use crate::engine::{Command, Game};

/// The names accepted in `players` (besides `"host"`).
pub const BOT_NAMES: &[&str] = &["expert", "idle"];

/// A bot with its per-episode state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Bot {
    Expert(Expert),
    Idle,
}

impl Bot {
    /// The bot named `name`, or `None` if there is no such bot.
    pub fn by_name(name: &str) -> Option<Bot> {
        match name {
            "expert" => Some(Bot::Expert(Expert::new())),
            "idle" => Some(Bot::Idle),
            _ => None,
        }
    }

    pub fn reset(&mut self) {
        if let Bot::Expert(e) = self {
            e.reset();
        }
    }

    /// Act for player `p` if the game says bots are due this tick; returns the order carried
    /// out, if any.
    pub fn maybe_act(&mut self, game: &mut Game, p: usize) -> Option<Command> {
        match self {
            Bot::Expert(e) if game.bot_due() => e.act(game, p),
            _ => None,
        }
    }
}
