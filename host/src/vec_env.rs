//! [`PoolVecEnv`]: a plugin pool as a learner's auto-resetting [`VecEnv`].
//!
//! Every host slot of the pool is a learner row; opponents are bots inside the bridge. The
//! pool is created with `auto_reset`, so after a terminal step the observation is already the
//! next episode's first (Gymnasium's same-step auto-reset).

use std::sync::Arc;

use bot_host_policy::vec_env::RowBook;
use bot_host_policy::{Batch, RowOutcome, VecEnv};
use bot_host_sdk::{BridgeError, EnvSpec};

use crate::plugin::{Plugin, Pool, PoolError};

#[derive(Debug)]
pub struct PoolVecEnv {
    pool: Pool,
    book: RowBook,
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
        let book = RowBook::new(pool.spec(), num_envs);
        Ok(PoolVecEnv { pool, book })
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
        self.book.rows()
    }

    fn reset(&mut self, seed: u64) -> Result<(), BridgeError> {
        let seeds = self.book.reset_seeds(seed);
        self.pool
            .reset(self.book.ids(), &seeds)
            .map_err(bridge_error)
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        self.pool
            .step(self.book.ids(), actions)
            .map_err(bridge_error)?;
        let b = &self.pool.buffers;
        for env in 0..self.book.ids().len() {
            self.book.record(env, b.is_done(env), b.env_events(env));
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
        let env = self.book.env_of(row);
        let b = &self.pool.buffers;
        (b.terminated[env] != 0, b.truncated[env] != 0)
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.book.outcome(row)
    }
}
