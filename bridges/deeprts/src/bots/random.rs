//! `random`: uniform over the legal actions of the environment's action set, seeded per
//! episode (the host's random agent, inside the bridge).

use bot_host_sdk::Rng;

use crate::engine::{Action, ActionSet, Game};

#[derive(Debug, Clone)]
pub struct RandomBot {
    rng: Rng,
}

impl RandomBot {
    pub fn new(seed: u64) -> RandomBot {
        RandomBot {
            rng: Rng::seed(seed),
        }
    }

    pub fn reset(&mut self, seed: u64) {
        self.rng = Rng::seed(seed);
    }

    pub fn act(&mut self, game: &Game, me: usize, set: ActionSet) -> Action {
        let acts = set.actions();
        let mut legal = [Action::NoAction; 16];
        let mut n = 0;
        for &a in acts {
            if game.is_legal(me, a) {
                legal[n] = a;
                n += 1;
            }
        }
        if n == 0 {
            // Every action is a no-op here (possible only without NoAction, in `seed13`).
            return acts[self.rng.below(acts.len())];
        }
        legal[self.rng.below(n)]
    }
}
