//! [`VecEnv`]: a batch of auto-resetting environments as a learner sees it.
//!
//! The host implements it over plugin pools; [`DirectVecEnv`] implements it over an
//! in-process [`DirectPool`] so learners can be tested and benchmarked on any bridge crate
//! without the host. Rows are `envs * host_slots`; a learner drives every host slot.

use bot_host_sdk::{Bridge, BridgeError, DirectPool, Dtype, EnvSpec, event_kind, rng::mix_seed};

use crate::turnover::{Finals, StepOutputs, Turnover};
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
/// same-step auto-reset: after a terminal step the observation is the next episode's first,
/// and the observation a truncated episode ended on is kept aside, see
/// [`VecEnv::finals`]).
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

    /// The observations the episodes truncated on the last step ended on (Gymnasium's
    /// `final_observation`), for bootstrapping past the cut. `None` when no episode was
    /// truncated, or when this vector env cannot keep them (learners then treat the cut as
    /// an end).
    fn finals(&self) -> Option<Finals<'_>> {
        None
    }
}

/// The bookkeeping every [`VecEnv`] over a pool shares: the env ids, the game seat of each
/// host slot, and each row's outcome of the last step.
#[derive(Debug, Clone)]
pub struct RowBook {
    ids: Vec<u32>,
    slot_players: Vec<i32>,
    outcomes: Vec<RowOutcome>,
}

impl RowBook {
    pub fn new(spec: &EnvSpec, num_envs: usize) -> RowBook {
        let slot_players: Vec<i32> = (0..spec.host_slots())
            .map(|s| spec.host_slot_player(s).map_or(-1, |p| p as i32))
            .collect();
        RowBook {
            outcomes: vec![RowOutcome::Running; num_envs * slot_players.len()],
            ids: (0..num_envs as u32).collect(),
            slot_players,
        }
    }

    /// Every env id of the pool.
    pub fn ids(&self) -> &[u32] {
        &self.ids
    }

    pub fn rows(&self) -> usize {
        self.outcomes.len()
    }

    /// The env a row belongs to.
    pub fn env_of(&self, row: usize) -> usize {
        row / self.slot_players.len().max(1)
    }

    /// One seed per env for a reset from `seed`; forgets the last step's outcomes.
    pub fn reset_seeds(&mut self, seed: u64) -> Vec<u64> {
        self.outcomes.fill(RowOutcome::Running);
        self.ids
            .iter()
            .map(|&e| mix_seed(seed ^ mix_seed(u64::from(e))))
            .collect()
    }

    /// Record env `env`'s last step: whether its episode ended, and its events.
    pub fn record(&mut self, env: usize, done: bool, events: &[bot_host_sdk::Event]) {
        let w = winner(events);
        let slots = self.slot_players.len();
        for (s, &player) in self.slot_players.iter().enumerate() {
            self.outcomes[env * slots + s] = RowOutcome::of(done, w, player);
        }
    }

    pub fn outcome(&self, row: usize) -> RowOutcome {
        self.outcomes[row]
    }
}

/// A [`VecEnv`] over an in-process [`DirectPool`], for tests and benchmarks. The pool runs
/// without auto-reset; finished envs are reset by a [`Turnover`], which keeps the final
/// observations of truncated episodes.
#[derive(Debug)]
pub struct DirectVecEnv<B> {
    pool: DirectPool<B>,
    book: RowBook,
    turnover: Turnover,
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
            "auto_reset": false,
            "options": options,
        });
        let pool = DirectPool::<B>::new(&config.to_string(), num_envs)?;
        let book = RowBook::new(pool.spec(), num_envs);
        let turnover = Turnover::new(num_envs, pool.spec().host_slots());
        Ok(DirectVecEnv {
            pool,
            book,
            turnover,
        })
    }

    pub fn pool(&self) -> &DirectPool<B> {
        &self.pool
    }
}

fn direct_batch<B: Bridge>(pool: &DirectPool<B>) -> Batch<'_> {
    let planes = match pool.spec().planes.dtype {
        Dtype::U8 => PlanesRef::U8(&pool.planes_u8),
        Dtype::F32 => PlanesRef::F32(&pool.planes_f32),
    };
    Batch {
        spec: pool.spec(),
        planes,
        vector: &pool.vector,
        mask: &pool.mask,
    }
}

impl<B: Bridge> VecEnv for DirectVecEnv<B> {
    fn spec(&self) -> &EnvSpec {
        self.pool.spec()
    }

    fn rows(&self) -> usize {
        self.book.rows()
    }

    fn reset(&mut self, seed: u64) -> Result<(), BridgeError> {
        let seeds = self.book.reset_seeds(seed);
        self.pool.reset(self.book.ids(), &seeds)?;
        self.turnover.started(&seeds);
        Ok(())
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        self.pool.step(self.book.ids(), actions)?;
        for env in 0..self.book.ids().len() {
            let done = self.pool.terminated[env] != 0 || self.pool.truncated[env] != 0;
            self.book.record(env, done, self.pool.env_events(env));
        }
        let p = &self.pool;
        let batch = direct_batch(p);
        let (ids, seeds) =
            self.turnover
                .finish(&batch, &p.terminated, &p.truncated, &p.reward, &p.cost);
        if ids.is_empty() {
            return Ok(());
        }
        self.pool.reset(ids, seeds)?;
        let p = &mut self.pool;
        self.turnover.restore(StepOutputs {
            reward: &mut p.reward,
            cost: &mut p.cost,
            terminated: &mut p.terminated,
            truncated: &mut p.truncated,
        });
        Ok(())
    }

    fn batch(&self) -> Batch<'_> {
        direct_batch(&self.pool)
    }

    fn rewards(&self) -> &[f32] {
        &self.pool.reward
    }

    fn costs(&self) -> &[f32] {
        &self.pool.cost
    }

    fn done(&self, row: usize) -> (bool, bool) {
        let env = self.book.env_of(row);
        (
            self.pool.terminated[env] != 0,
            self.pool.truncated[env] != 0,
        )
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.book.outcome(row)
    }

    fn finals(&self) -> Option<Finals<'_>> {
        self.turnover.finals(self.pool.spec())
    }
}
