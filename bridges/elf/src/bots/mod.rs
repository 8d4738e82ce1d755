//! Built-in players: ELF's two rule-based opponents and a uniform random player
//! (games.md §3.5). Each decides every its own number of ticks.

mod hitandrun;
mod random;
mod simple;

use bot_host_sdk::Rng;

use crate::actions::{ActionSet, NUM_ACTIONS, RuleActor, single};
use crate::game::Game;

pub use hitandrun::hit_and_run_state;
pub use random::pick_uniform;
pub use simple::simple_state;

/// Names accepted in `players` / `--opponent`.
pub const BOT_NAMES: [&str; 3] = ["simple", "hitandrun", "random"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BotKind {
    /// ELF's `AI_SIMPLE`: workers, one barracks, melee units, attack at five.
    Simple,
    /// ELF's `AI_HIT_AND_RUN`: the same economy with range units that kite.
    HitAndRun,
    /// Uniform over the actions legal under the "effective" mask.
    Random,
}

impl BotKind {
    pub fn from_name(name: &str) -> Option<BotKind> {
        match name {
            "simple" => Some(BotKind::Simple),
            "hitandrun" => Some(BotKind::HitAndRun),
            "random" => Some(BotKind::Random),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            BotKind::Simple => "simple",
            BotKind::HitAndRun => "hitandrun",
            BotKind::Random => "random",
        }
    }
}

/// One decision of `player` with the given switched-on actions, sent to the game.
pub fn act(game: &mut Game, actor: &mut RuleActor, player: u8, cheat: bool, state: &ActionSet) {
    actor.gather_info(game, player, cheat);
    actor.plan(game, state);
    actor.send(game);
}

/// One decision of a built-in bot. Returns the action index for `Random` (else `None`).
pub fn bot_decide(
    kind: BotKind,
    game: &mut Game,
    actor: &mut RuleActor,
    player: u8,
    cheat: bool,
    all_legal: bool,
    rng: &mut Rng,
) -> Option<usize> {
    actor.gather_info(game, player, cheat);
    let (state, chosen) = match kind {
        BotKind::Simple => (simple_state(&actor.pre), None),
        BotKind::HitAndRun => (hit_and_run_state(&actor.pre), None),
        BotKind::Random => {
            let mut mask = [1u8; NUM_ACTIONS];
            if !all_legal {
                actor.effective_mask(game, &mut mask);
            }
            let a = pick_uniform(&mask, rng);
            (single(a), Some(a))
        }
    };
    actor.plan(game, &state);
    actor.send(game);
    chosen
}
