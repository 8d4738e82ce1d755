//! [`Delegate`]: a host slot played by the bridge's own bot.
//!
//! When `--agent rules` names a bot of the bridge, the slot stays a host slot (so the host gets
//! its observations, rewards and costs) with `rules` as its stand-in bot, and this agent hands
//! every decision to it: each row it acts for starts with `ACTION_DELEGATE`. What the bot
//! played comes back in `VecEnv::taken`.

use bot_host_sdk::ACTION_DELEGATE;

use crate::{Agent, Batch};

/// Hands every decision of its rows to the slot's stand-in bot.
#[derive(Debug, Clone)]
pub struct Delegate {
    bot: String,
}

impl Delegate {
    /// For the stand-in bot `bot` (the name is for reports only).
    pub fn new(bot: impl Into<String>) -> Delegate {
        Delegate { bot: bot.into() }
    }
}

impl Agent for Delegate {
    fn name(&self) -> &str {
        &self.bot
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        let len = batch.spec.action.len();
        for &row in rows {
            let out = &mut actions[row * len..(row + 1) * len];
            out.fill(0);
            out[0] = ACTION_DELEGATE;
        }
    }
}
