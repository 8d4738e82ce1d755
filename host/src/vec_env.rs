//! [`PoolVecEnv`]: a plugin pool as a learner's auto-resetting [`VecEnv`].
//!
//! Every host slot of the pool is a learner row; opponents are bots inside the bridge. After
//! a terminal step the observation is already the next episode's first (Gymnasium's same-step
//! auto-reset), while rewards, costs and flags are the finished episode's last.
//!
//! The pool runs without auto-reset: this type resets the finished envs itself through a
//! [`Turnover`], which keeps the observation each truncated episode ended on (for the learners'
//! bootstrapping, [`VecEnv::finals`]) and continues the pool's own seed chain. With a Lua
//! scenario ([`PoolVecEnv::with_scenario`]) its hooks run after every bridge step, before the
//! step is recorded (so shaped rewards, costs and a `terminate` hook are what the learner
//! sees), and its `on_reset` runs for every env reset.

use std::sync::Arc;

use bot_host_policy::vec_env::RowBook;
use bot_host_policy::{Batch, Finals, RowOutcome, StepOutputs, Turnover, VecEnv};
use bot_host_scenario::Scenario;
use bot_host_sdk::{BridgeError, EnvSpec};

use crate::plugin::{Plugin, Pool, PoolError};
use crate::scenario::{after_step, drain_log};

#[derive(Debug)]
pub struct PoolVecEnv {
    pool: Pool,
    book: RowBook,
    turnover: Turnover,
    scenario: Option<ScenarioRun>,
}

/// A scenario bound to the pool, with the step count of each env's current episode.
#[derive(Debug)]
struct ScenarioRun {
    scenario: Scenario,
    steps: Vec<u64>,
}

impl PoolVecEnv {
    /// `players`: the bridge line-up (`"host"` for learner slots, bot names otherwise).
    pub fn new(
        plugin: &Arc<Plugin>,
        players: &[String],
        options: &serde_json::Value,
        num_envs: usize,
    ) -> Result<PoolVecEnv, PoolError> {
        let pool = create_pool(plugin, players, options, num_envs)?;
        Ok(PoolVecEnv::over(pool, num_envs, None))
    }

    /// As [`PoolVecEnv::new`], with `scenario` (already configured by its `on_init`) applied
    /// to every step.
    pub fn with_scenario(
        plugin: &Arc<Plugin>,
        players: &[String],
        options: &serde_json::Value,
        num_envs: usize,
        mut scenario: Scenario,
    ) -> anyhow::Result<PoolVecEnv> {
        let pool = create_pool(plugin, players, options, num_envs)?;
        scenario.bind(pool.spec(), num_envs)?;
        let run = ScenarioRun {
            scenario,
            steps: vec![0; num_envs],
        };
        Ok(PoolVecEnv::over(pool, num_envs, Some(run)))
    }

    fn over(pool: Pool, num_envs: usize, scenario: Option<ScenarioRun>) -> PoolVecEnv {
        let book = RowBook::new(pool.spec(), num_envs);
        let turnover = Turnover::new(num_envs, pool.spec().host_slots());
        PoolVecEnv {
            pool,
            book,
            turnover,
            scenario,
        }
    }

    /// Reset the envs whose episode ended on the last step, keeping that step's outputs.
    fn turn_over(&mut self) -> Result<(), BridgeError> {
        let b = &self.pool.buffers;
        let batch = self.pool.batch();
        let (ids, seeds) =
            self.turnover
                .finish(&batch, &b.terminated, &b.truncated, &b.reward, &b.cost);
        if ids.is_empty() {
            return Ok(());
        }
        self.pool.reset(ids, seeds).map_err(bridge_error)?;
        if let Some(run) = &mut self.scenario {
            for (&e, &seed) in ids.iter().zip(seeds) {
                run.started(e as usize, seed)?;
            }
        }
        let b = &mut self.pool.buffers;
        self.turnover.restore(StepOutputs {
            reward: &mut b.reward,
            cost: &mut b.cost,
            terminated: &mut b.terminated,
            truncated: &mut b.truncated,
        });
        Ok(())
    }
}

impl ScenarioRun {
    /// Env `env` started an episode with `seed`.
    fn started(&mut self, env: usize, seed: u64) -> Result<(), BridgeError> {
        self.steps[env] = 0;
        self.scenario
            .on_reset(env, seed)
            .map_err(|e| BridgeError(format!("scenario: on_reset: {e}")))
    }
}

fn create_pool(
    plugin: &Arc<Plugin>,
    players: &[String],
    options: &serde_json::Value,
    num_envs: usize,
) -> Result<Pool, PoolError> {
    let config = serde_json::json!({
        "players": players,
        "auto_reset": false,
        "options": options,
    });
    Pool::create(plugin, &config, num_envs)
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
            .map_err(bridge_error)?;
        self.turnover.started(&seeds);
        if let Some(run) = &mut self.scenario {
            for (env, &s) in seeds.iter().enumerate() {
                run.started(env, s)?;
            }
        }
        Ok(())
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        self.pool
            .step(self.book.ids(), actions)
            .map_err(bridge_error)?;
        for env in 0..self.book.ids().len() {
            if let Some(run) = &mut self.scenario {
                run.steps[env] += 1;
                after_step(&mut run.scenario, &mut self.pool, env, run.steps[env])
                    .map_err(|e| BridgeError(format!("scenario: {e}")))?;
                drain_log(&mut run.scenario);
            }
            let b = &self.pool.buffers;
            self.book.record(env, b.is_done(env), b.env_events(env));
        }
        self.turn_over()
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

    fn finals(&self) -> Option<Finals<'_>> {
        self.turnover.finals(self.pool.spec())
    }
}
