//! Built-in scripted bots, re-implemented from their described behaviour (spec §4):
//! `passive`, `randombiased`, `workerrush`, `lightrush`, `heavyrush`, `rangedrush`, and our
//! `defender` (a worker rush that harvests with two workers, focuses fire on the weakest enemy
//! in range, and holds its fighters near the base until four are gathered or an enemy comes
//! close). Every bot orders only idle units of its own player
//! and is completed with one-cycle NONEs, exactly as the socket path replies.

pub mod path;
mod random_biased;
mod rush;

use bot_host_sdk::Rng;

use crate::actions::PlayerAction;
use crate::state::GameState;
use crate::units::{HEAVY, LIGHT, RANGED, TypeId, WORKER};
use path::PathFinder;

/// Names accepted in the `players` line-up, strongest last.
pub const BOT_NAMES: &[&str] = &[
    "passive",
    "randombiased",
    "workerrush",
    "lightrush",
    "heavyrush",
    "rangedrush",
    "defender",
];

/// The strongest bot shipped (`--agent best`).
pub const BEST: &str = "defender";

/// Which script a bot runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BotKind {
    Passive,
    RandomBiased,
    /// A rush with army type `army` (Worker = no barracks) and `harvesters` gatherers.
    Rush {
        army: TypeId,
        harvesters: usize,
        careful: bool,
    },
}

impl BotKind {
    pub fn from_name(name: &str) -> Option<BotKind> {
        Some(match name {
            "passive" => BotKind::Passive,
            "randombiased" => BotKind::RandomBiased,
            "workerrush" => BotKind::Rush {
                army: WORKER,
                harvesters: 1,
                careful: false,
            },
            "lightrush" => BotKind::Rush {
                army: LIGHT,
                harvesters: 1,
                careful: false,
            },
            "heavyrush" => BotKind::Rush {
                army: HEAVY,
                harvesters: 1,
                careful: false,
            },
            "rangedrush" => BotKind::Rush {
                army: RANGED,
                harvesters: 1,
                careful: false,
            },
            "defender" => BotKind::Rush {
                army: WORKER,
                harvesters: 2,
                careful: true,
            },
            _ => return None,
        })
    }
}

/// One bot playing one player, with its own buffers and random stream.
#[derive(Debug, Clone)]
pub struct Bot {
    pub kind: BotKind,
    pub rng: Rng,
    pub paths: PathFinder,
    scratch: Vec<i64>,
}

impl Bot {
    pub fn new(kind: BotKind, cells: usize) -> Bot {
        Bot {
            kind,
            rng: Rng::seed(0),
            paths: PathFinder::new(cells),
            scratch: Vec::with_capacity(cells),
        }
    }

    pub fn reset(&mut self, seed: u64) {
        self.rng = Rng::seed(seed);
    }

    /// Fill `pa` with this bot's orders for `player` in `gs` (cleared first).
    pub fn act(&mut self, gs: &GameState, player: i32, pa: &mut PlayerAction) {
        pa.clear();
        self.paths.claimed.clear();
        match self.kind {
            BotKind::Passive => {
                // As the engine's PassiveAI: every idle unit waits 10 cycles.
                gs.fill_with_nones(pa, player, 10);
                return;
            }
            BotKind::RandomBiased => random_biased::act(gs, player, &mut self.rng, pa),
            BotKind::Rush {
                army,
                harvesters,
                careful,
            } => rush::act(
                gs,
                player,
                rush::Plan {
                    army,
                    harvesters,
                    careful,
                },
                &mut self.paths,
                &mut self.scratch,
                pa,
            ),
        }
        gs.fill_with_nones(pa, player, 1);
    }
}
