//! [`PoolVecEnv`]: a plugin pool as a learner's auto-resetting [`VecEnv`].
//!
//! Every host slot of the pool is a learner row; opponents are bots inside the bridge. The
//! pool is created with `auto_reset`, so after a terminal step the observation is already the
//! next episode's first (Gymnasium's same-step auto-reset).

use std::sync::Arc;

use bot_host_policy::vec_env::winner;
use bot_host_policy::{Batch, RowOutcome, VecEnv};
use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{BridgeError, EnvSpec};

use crate::plugin::{Plugin, Pool, PoolError};

#[derive(Debug)]
pub struct PoolVecEnv {
    pool: Pool,
    ids: Vec<u32>,
    slot_players: Vec<i32>,
    outcomes: Vec<RowOutcome>,
}

impl PoolVecEnv {
    /// `players`: the bridge line-up (`"host"` for learner slots, bot names otherwise).
    pub fn new(
        plugin: &Arc<Plugin>,
        players: &[String],
        options: &serde_json::Value,
        num_envs: usize,
    ) -> Result<PoolVecEnv, PoolError> {
        let config = serde_json::json!({
            "players": players,
            "auto_reset": true,
            "options": options,
        });
        let pool = Pool::create(plugin, &config, num_envs)?;
        let spec = pool.spec();
        let slot_players: Vec<i32> = (0..spec.host_slots())
            .map(|s| spec.host_slot_player(s).map_or(-1, |p| p as i32))
            .collect();
        Ok(PoolVecEnv {
            outcomes: vec![RowOutcome::Running; num_envs * slot_players.len()],
            ids: (0..num_envs as u32).collect(),
            slot_players,
            pool,
        })
    }
}

fn bridge_error(e: PoolError) -> BridgeError {
    BridgeError(e.to_string())
}

impl VecEnv for PoolVecEnv {
    fn spec(&self) -> &EnvSpec {
        self.pool.spec()
    }

    fn rows(&self) -> usize {
        self.ids.len() * self.slot_players.len()
    }

    fn reset(&mut self, seed: u64) -> Result<(), BridgeError> {
        let seeds: Vec<u64> = self
            .ids
            .iter()
            .map(|&e| mix_seed(seed ^ mix_seed(u64::from(e))))
            .collect();
        self.outcomes.fill(RowOutcome::Running);
        self.pool.reset(&self.ids, &seeds).map_err(bridge_error)
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        self.pool.step(&self.ids, actions).map_err(bridge_error)?;
        let slots = self.slot_players.len();
        let b = &self.pool.buffers;
        for env in 0..self.ids.len() {
            let w = winner(b.env_events(env));
            for (s, &player) in self.slot_players.iter().enumerate() {
                self.outcomes[env * slots + s] = RowOutcome::of(b.is_done(env), w, player);
            }
        }
        Ok(())
    }

    fn batch(&self) -> Batch<'_> {
        self.pool.batch()
    }

    fn rewards(&self) -> &[f32] {
        &self.pool.buffers.reward
    }

    fn costs(&self) -> &[f32] {
        &self.pool.buffers.cost
    }

    fn done(&self, row: usize) -> (bool, bool) {
        let env = row / self.slot_players.len().max(1);
        let b = &self.pool.buffers;
        (b.terminated[env] != 0, b.truncated[env] != 0)
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.outcomes[row]
    }
}
