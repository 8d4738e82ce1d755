//! Built-in players: ELF's two rule-based opponents, a uniform random player (docs/games.md
//! §3.5) and `rangerush`, a stronger rule bot of bot-host's own. Each decides every its own
//! number of ticks.

mod hitandrun;
mod random;
mod rangerush;
mod simple;

use bot_host_sdk::Rng;

use crate::actions::{
    ATTACK, ATTACK_IN_RANGE, ActionSet, BUILD_BARRACKS, BUILD_MELEE, BUILD_RANGE, BUILD_WORKER,
    DEFEND, HIT_AND_RUN, IDLE, NUM_ACTIONS, Preload, RuleActor, single,
};
use crate::game::Game;
use crate::units::UnitType;

pub use hitandrun::hit_and_run_state;
pub use random::pick_uniform;
pub use rangerush::range_rush_state;
pub use simple::simple_state;

/// Names accepted in `players` / `--opponent`.
pub const BOT_NAMES: [&str; 4] = ["simple", "hitandrun", "random", "rangerush"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BotKind {
    /// ELF's `AI_SIMPLE`: workers, one barracks, melee units, attack at five.
    Simple,
    /// ELF's `AI_HIT_AND_RUN`: the same economy with range units that kite.
    HitAndRun,
    /// Uniform over the actions legal under the "effective" mask.
    Random,
    /// A bot-host addition: five workers, range units, attack once its army matches the
    /// enemy's (`rangerush.rs`).
    RangeRush,
}

impl BotKind {
    pub fn from_name(name: &str) -> Option<BotKind> {
        match name {
            "simple" => Some(BotKind::Simple),
            "hitandrun" => Some(BotKind::HitAndRun),
            "random" => Some(BotKind::Random),
            "rangerush" => Some(BotKind::RangeRush),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            BotKind::Simple => "simple",
            BotKind::HitAndRun => "hitandrun",
            BotKind::Random => "random",
            BotKind::RangeRush => "rangerush",
        }
    }
}

/// The rule bots' economy (ELF's, with its 3 and 3): BUILD_WORKER while fewer than `workers`
/// workers and one is affordable; BUILD_BARRACK once there are `barracks_after` workers and no
/// barracks, built or being built, and one is affordable.
fn economy(p: &Preload, s: &mut ActionSet, workers: usize, barracks_after: usize) {
    let have = p.count(UnitType::Worker);
    if have < workers && p.affordable(UnitType::Worker) {
        s[BUILD_WORKER] = true;
    }
    if have >= barracks_after
        && p.count(UnitType::Barracks) as i32 + p.under_construction[UnitType::Barracks.index()] < 1
        && p.affordable(UnitType::Barracks)
    {
        s[BUILD_BARRACKS] = true;
    }
}

/// One decision of `player` with the given switched-on actions, sent to the game.
pub fn act(game: &mut Game, actor: &mut RuleActor, player: u8, cheat: bool, state: &ActionSet) {
    actor.gather_info(game, player, cheat);
    actor.plan(game, state);
    actor.send(game);
}

/// The actions in the order the rule actor applies them (`MCRuleActor::ActByState`); a unit
/// ordered by two of them keeps the later order.
const APPLY_ORDER: [usize; NUM_ACTIONS - 1] = [
    BUILD_WORKER,
    BUILD_BARRACKS,
    BUILD_MELEE,
    BUILD_RANGE,
    ATTACK,
    HIT_AND_RUN,
    ATTACK_IN_RANGE,
    DEFEND,
];

/// The host's encoding (one of the nine action indices) of a decision that switched on the
/// actions of `state`.
///
/// `simple` and `hitandrun` switch on several actions at once, which no single host action
/// encodes exactly; this is the switched-on action applied last, whose orders prevail for the
/// units it orders (the orders of the others, mostly builds, are not encoded). No action
/// switched on is `idle`, whose effect (idle workers gather) every decision has.
pub fn host_action(state: &ActionSet) -> usize {
    APPLY_ORDER
        .iter()
        .rev()
        .copied()
        .find(|&a| state[a])
        .unwrap_or(IDLE)
}

/// One decision of a built-in bot. Returns what it played in the host's encoding (for
/// `Random`, exactly the action it drew; else [`host_action`] of its switched-on actions).
pub fn bot_decide(
    kind: BotKind,
    game: &mut Game,
    actor: &mut RuleActor,
    player: u8,
    cheat: bool,
    all_legal: bool,
    rng: &mut Rng,
) -> usize {
    actor.gather_info(game, player, cheat);
    let (state, played) = match kind {
        BotKind::Simple => {
            let s = simple_state(&actor.pre);
            (s, host_action(&s))
        }
        BotKind::HitAndRun => {
            let s = hit_and_run_state(&actor.pre);
            (s, host_action(&s))
        }
        BotKind::RangeRush => {
            let s = range_rush_state(&actor.pre);
            (s, host_action(&s))
        }
        BotKind::Random => {
            let mut mask = [1u8; NUM_ACTIONS];
            if !all_legal {
                actor.effective_mask(game, &mut mask);
            }
            let a = pick_uniform(&mask, rng);
            (single(a), a)
        }
    };
    actor.plan(game, &state);
    actor.send(game);
    played
}
