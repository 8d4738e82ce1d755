//! [`VecEnv`]: a batch of auto-resetting environments as a learner sees it.
//!
//! The host implements it over plugin pools; [`DirectVecEnv`] implements it over an
//! in-process [`DirectPool`] so learners can be tested and benchmarked on any bridge crate
//! without the host. Rows are `envs * host_slots`; a learner drives every host slot.

use bot_host_sdk::{Bridge, BridgeError, DirectPool, EnvSpec, event_kind, rng::mix_seed};

use crate::{Batch, PlanesRef};

/// How an episode ended for one row, reported on the step where it ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowOutcome {
    /// The episode goes on.
    Running,
    Win,
    Loss,
    Draw,
}

impl RowOutcome {
    /// The outcome for a slot that plays as `player`, given whether the env's episode ended on
    /// this step and the winner its `GAME_OVER` event named (-1 or none: a draw).
    pub fn of(done: bool, winner: Option<i32>, player: i32) -> RowOutcome {
        match (done, winner) {
            (false, _) => RowOutcome::Running,
            (true, Some(w)) if w == player => RowOutcome::Win,
            (true, Some(w)) if w >= 0 => RowOutcome::Loss,
            (true, _) => RowOutcome::Draw,
        }
    }
}

/// The winner named by a `GAME_OVER` event among `events`, if any.
pub fn winner(events: &[bot_host_sdk::Event]) -> Option<i32> {
    events
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .map(|e| e.player)
}

/// A vector of environments that reset themselves when an episode ends (Gymnasium's
/// same-step auto-reset: after a terminal step the observation is the next episode's first).
pub trait VecEnv {
    fn spec(&self) -> &EnvSpec;

    /// `envs * host_slots`.
    fn rows(&self) -> usize;

    /// Reset every env; episode `k` of env `e` derives its seed from `seed`, `e` and `k`.
    fn reset(&mut self, seed: u64) -> Result<(), BridgeError>;

    /// One action row per row (`rows * spec.action.len()` values).
    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError>;

    /// Current observations and masks.
    fn batch(&self) -> Batch<'_>;

    /// Per row: the reward and safety cost of the last step.
    fn rewards(&self) -> &[f32];
    fn costs(&self) -> &[f32];

    /// Whether row `row`'s episode ended on the last step (terminated, truncated).
    fn done(&self, row: usize) -> (bool, bool);

    /// How row `row`'s episode ended, if it ended on the last step.
    fn outcome(&self, row: usize) -> RowOutcome;
}

/// A [`VecEnv`] over an in-process [`DirectPool`] (auto-reset on), for tests and benchmarks.
#[derive(Debug)]
pub struct DirectVecEnv<B> {
    pool: DirectPool<B>,
    ids: Vec<u32>,
    outcomes: Vec<RowOutcome>,
    slot_players: Vec<i32>,
}

impl<B: Bridge> DirectVecEnv<B> {
    /// `options` is the bridge's options object; `players` its line-up (`"host"` or bot names).
    pub fn new(
        players: &[&str],
        options: serde_json::Value,
        num_envs: usize,
    ) -> Result<Self, BridgeError> {
        let config = serde_json::json!({
            "players": players,
            "auto_reset": true,
            "options": options,
        });
        let pool = DirectPool::<B>::new(&config.to_string(), num_envs)?;
        let slots = pool.spec().host_slots();
        let slot_players = (0..slots)
            .map(|s| pool.spec().host_slot_player(s).map_or(-1, |p| p as i32))
            .collect();
        Ok(DirectVecEnv {
            outcomes: vec![RowOutcome::Running; num_envs * slots],
            ids: (0..num_envs as u32).collect(),
            pool,
            slot_players,
        })
    }

    pub fn pool(&self) -> &DirectPool<B> {
        &self.pool
    }
}

impl<B: Bridge> VecEnv for DirectVecEnv<B> {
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
        self.pool.reset(&self.ids, &seeds)
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        self.pool.step(&self.ids, actions)?;
        let slots = self.slot_players.len();
        for env in 0..self.ids.len() {
            let done = self.pool.terminated[env] != 0 || self.pool.truncated[env] != 0;
            let winner = winner(self.pool.env_events(env));
            for (s, &player) in self.slot_players.iter().enumerate() {
                self.outcomes[env * slots + s] = RowOutcome::of(done, winner, player);
            }
        }
        Ok(())
    }

    fn batch(&self) -> Batch<'_> {
        let planes = if self.pool.planes_f32.is_empty() {
            PlanesRef::U8(&self.pool.planes_u8)
        } else {
            PlanesRef::F32(&self.pool.planes_f32)
        };
        Batch {
            spec: self.pool.spec(),
            planes,
            vector: &self.pool.vector,
            mask: &self.pool.mask,
        }
    }

    fn rewards(&self) -> &[f32] {
        &self.pool.reward
    }

    fn costs(&self) -> &[f32] {
        &self.pool.cost
    }

    fn done(&self, row: usize) -> (bool, bool) {
        let env = row / self.slot_players.len().max(1);
        (
            self.pool.terminated[env] != 0,
            self.pool.truncated[env] != 0,
        )
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.outcomes[row]
    }
}
