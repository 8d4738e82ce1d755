//! [`PoolEnv`]: the one [`VecEnv`] over any [`RawPool`], and with it the one episode loop.
//!
//! The pool runs without its own auto-reset (`"auto_reset": false`); the `PoolEnv` resets
//! finished envs itself, in the same step, with seeds from its [`Episodes`] plan. Before the
//! reset it keeps what the reset would overwrite: the final observation of every truncated
//! episode ([`VecEnv::finals`]) and the last step's rewards, costs and flags, which it puts
//! back, so a consumer sees the finished episode's last step with the next episode's first
//! observation (Gymnasium's same-step auto-reset). Each row's return, cost, length and outcome
//! are booked as the steps come, and each finished episode is reported once as an
//! [`EpisodeRow`].

use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{
    Batch, Bridge, BridgeError, DirectPool, EnvSpec, PoolBuffers, RawPool, event_kind,
};

use crate::episodes::{Episodes, episode_seed};
use crate::finals::{FinalRows, Finals};
use crate::results::{EpisodeRow, Outcome};
use crate::vec_env::{RowOutcome, Start, VecEnv};

/// A [`PoolEnv`] over an in-process bridge, for tests and benchmarks.
pub type DirectVecEnv<B> = PoolEnv<DirectPool<B>>;

/// One pool of environments as a self-resetting [`VecEnv`].
#[derive(Debug)]
pub struct PoolEnv<P> {
    pool: P,
    plan: Episodes,
    slots: usize,
    /// The player slot (game order) of each host slot.
    row_players: Vec<usize>,
    // Per env.
    live: Vec<bool>,
    seeds: Vec<u64>,
    index: Vec<usize>,
    /// Episodes begun by each env (the index of an endless plan's episodes).
    begun: Vec<usize>,
    steps: Vec<u64>,
    winner: Vec<Option<i32>>,
    /// Terminated/truncated of the last step, for the envs it stepped.
    flags: Vec<(bool, bool)>,
    // Per row.
    ret: Vec<f64>,
    cost: Vec<f64>,
    outcomes: Vec<RowOutcome>,
    // The live envs and rows, ascending.
    ids: Vec<u32>,
    live_rows: Vec<usize>,
    // What the last call reports.
    started: Vec<Start>,
    finished: Vec<EpisodeRow>,
    finals: FinalRows,
    // Scratch of the hand-made reset.
    reset_ids: Vec<u32>,
    reset_seeds: Vec<u64>,
    kept: Kept,
}

impl<P: RawPool> PoolEnv<P> {
    /// `pool` must have been created with `"auto_reset": false`. Nothing runs until
    /// [`VecEnv::start`].
    pub fn over(pool: P) -> PoolEnv<P> {
        let spec = pool.spec();
        let n = pool.num_envs();
        let slots = spec.host_slots();
        let rows = n * slots;
        PoolEnv {
            row_players: (0..slots)
                .map(|s| spec.host_slot_player(s).unwrap_or(s))
                .collect(),
            plan: Episodes::Endless { seed: 0 },
            slots,
            live: vec![false; n],
            seeds: vec![0; n],
            index: vec![0; n],
            begun: vec![0; n],
            steps: vec![0; n],
            winner: vec![None; n],
            flags: vec![(false, false); n],
            ret: vec![0.0; rows],
            cost: vec![0.0; rows],
            outcomes: vec![RowOutcome::Running; rows],
            ids: Vec::with_capacity(n),
            live_rows: Vec::with_capacity(rows),
            started: Vec::with_capacity(rows),
            finished: Vec::with_capacity(rows),
            finals: FinalRows::default(),
            reset_ids: Vec::with_capacity(n),
            reset_seeds: Vec::with_capacity(n),
            kept: Kept::default(),
            pool,
        }
    }

    pub fn pool(&self) -> &P {
        &self.pool
    }

    pub fn pool_mut(&mut self) -> &mut P {
        &mut self.pool
    }

    pub fn into_pool(self) -> P {
        self.pool
    }

    pub fn num_envs(&self) -> usize {
        self.live.len()
    }

    /// The env a row belongs to.
    pub fn env_of(&self, row: usize) -> usize {
        row / self.slots.max(1)
    }

    /// The next episode for env `env` from the plan, if any.
    fn claim(&mut self, env: usize) -> Option<(usize, u64)> {
        match &self.plan {
            Episodes::Endless { seed } => {
                let s = if self.begun[env] == 0 {
                    episode_seed(*seed, env)
                } else {
                    mix_seed(self.seeds[env])
                };
                Some((self.begun[env], s))
            }
            Episodes::Numbered(counter) => counter.claim(),
        }
    }

    /// Queue env `env` for a reset into its next episode, or let it go idle.
    fn turn_over(&mut self, env: usize) {
        match self.claim(env) {
            Some((index, seed)) => {
                self.begun[env] += 1;
                self.index[env] = index;
                self.seeds[env] = seed;
                self.reset_ids.push(env as u32);
                self.reset_seeds.push(seed);
            }
            None => self.live[env] = false,
        }
    }

    /// Reset the queued envs, start their books and report their rows as started.
    fn reset_queued(&mut self) -> Result<(), BridgeError> {
        if self.reset_ids.is_empty() {
            return Ok(());
        }
        self.pool.reset(&self.reset_ids, &self.reset_seeds)?;
        let s = self.slots;
        for &e in &self.reset_ids {
            let env = e as usize;
            self.live[env] = true;
            self.steps[env] = 0;
            self.winner[env] = None;
            for row in env * s..(env + 1) * s {
                self.ret[row] = 0.0;
                self.cost[row] = 0.0;
                self.started.push(Start {
                    row,
                    index: self.index[env],
                    seed: self.seeds[env],
                });
            }
        }
        Ok(())
    }

    fn rebuild_live(&mut self) {
        self.ids.clear();
        self.live_rows.clear();
        for (env, _) in self.live.iter().enumerate().filter(|(_, l)| **l) {
            self.ids.push(env as u32);
            self.live_rows
                .extend(env * self.slots..(env + 1) * self.slots);
        }
    }

    /// Book env `env`'s last step; returns whether its episode ended.
    fn book(&mut self, env: usize) -> bool {
        let b = self.pool.buffers();
        let s = self.slots;
        self.steps[env] += 1;
        let (term, trunc) = (b.terminated[env] != 0, b.truncated[env] != 0);
        self.flags[env] = (term, trunc);
        for row in env * s..(env + 1) * s {
            self.ret[row] += f64::from(b.reward[row]);
            self.cost[row] += f64::from(b.cost[row]);
        }
        if !(term || trunc) {
            return false;
        }
        // The winner comes with the last step (`event_kind::GAME_OVER`); only then is it read,
        // so a running env's events are never scanned.
        if let Some(ev) = b
            .env_events(env)
            .iter()
            .find(|ev| ev.kind == event_kind::GAME_OVER)
        {
            self.winner[env] = Some(ev.player);
        }
        for (slot, row) in (env * s..(env + 1) * s).enumerate() {
            let player = self.row_players[slot];
            let outcome = Outcome::of(self.winner[env], player as i32);
            self.outcomes[row] = outcome.into();
            self.finished.push(EpisodeRow {
                index: self.index[env],
                seed: self.seeds[env],
                env,
                row,
                player,
                ret: self.ret[row],
                cost: self.cost[row],
                steps: self.steps[env],
                outcome,
                winner: self.winner[env],
                truncated: trunc && !term,
            });
        }
        true
    }
}

/// What resetting an env inside a step would overwrite of that step's outputs, for the envs
/// reset in it (in reset order): its rows' rewards and costs, its flags, and every player's
/// played actions.
#[derive(Debug, Default)]
struct Kept {
    rewards: Vec<(f32, f32)>,
    flags: Vec<(u8, u8)>,
    taken: Vec<i32>,
    /// Values per env in `rewards` and `taken`.
    slots: usize,
    taken_len: usize,
}

impl Kept {
    fn clear(&mut self) {
        self.rewards.clear();
        self.flags.clear();
        self.taken.clear();
    }

    fn push(&mut self, b: &PoolBuffers, env: usize, slots: usize) {
        self.flags.push((b.terminated[env], b.truncated[env]));
        for r in env * slots..(env + 1) * slots {
            self.rewards.push((b.reward[r], b.cost[r]));
        }
        let range = b.env_taken(env);
        (self.slots, self.taken_len) = (slots, range.len());
        self.taken.extend_from_slice(&b.taken[range]);
    }

    /// Forget the env pushed last (it is not reset after all).
    fn pop(&mut self) {
        self.flags.pop();
        self.rewards.truncate(self.rewards.len() - self.slots);
        self.taken.truncate(self.taken.len() - self.taken_len);
    }

    /// Write the `i`-th kept env's values back into `env`'s outputs, after its reset.
    fn restore(&self, b: &mut PoolBuffers, i: usize, env: usize, slots: usize) {
        (b.terminated[env], b.truncated[env]) = self.flags[i];
        for (k, r) in (env * slots..(env + 1) * slots).enumerate() {
            (b.reward[r], b.cost[r]) = self.rewards[i * slots + k];
        }
        let range = b.env_taken(env);
        let n = range.len();
        b.taken[range].copy_from_slice(&self.taken[i * n..(i + 1) * n]);
    }
}

/// A truncated episode's final observation, which the reset would overwrite.
fn keep_final(
    b: &PoolBuffers,
    batch: &Batch<'_>,
    env: usize,
    slots: usize,
    finals: &mut FinalRows,
) {
    if b.terminated[env] == 0 && b.truncated[env] != 0 {
        for r in env * slots..(env + 1) * slots {
            finals.push_row(batch, r, r);
        }
    }
}

impl<P: RawPool> VecEnv for PoolEnv<P> {
    fn spec(&self) -> &EnvSpec {
        self.pool.spec()
    }

    fn rows(&self) -> usize {
        self.ret.len()
    }

    fn start(&mut self, plan: Episodes) -> Result<(), BridgeError> {
        self.plan = plan;
        self.started.clear();
        self.finished.clear();
        self.finals.clear();
        self.outcomes.fill(RowOutcome::Running);
        self.flags.fill((false, false));
        self.begun.fill(0);
        self.live.fill(false);
        self.reset_ids.clear();
        self.reset_seeds.clear();
        for env in 0..self.live.len() {
            self.turn_over(env);
        }
        self.reset_queued()?;
        self.rebuild_live();
        Ok(())
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        // Only the rows that ended last step have an outcome and flags to clear (every env
        // stepped now books its flags anew); this keeps a cheap env's step cheap.
        for r in &self.finished {
            self.outcomes[r.row] = RowOutcome::Running;
            self.flags[r.env] = (false, false);
        }
        self.started.clear();
        self.finished.clear();
        self.finals.clear();
        if self.ids.is_empty() {
            return Ok(());
        }
        self.pool.step(&self.ids, actions)?;
        self.reset_ids.clear();
        self.reset_seeds.clear();
        self.kept.clear();
        let mut went_idle = false;
        for k in 0..self.ids.len() {
            let env = self.ids[k] as usize;
            if !self.book(env) {
                continue;
            }
            let b = self.pool.buffers();
            let batch = b.batch(self.pool.spec());
            let before = self.reset_ids.len();
            self.kept.push(b, env, self.slots);
            keep_final(b, &batch, env, self.slots, &mut self.finals);
            self.turn_over(env);
            if self.reset_ids.len() == before {
                // Idle from now on: nothing overwrites its outputs.
                self.kept.pop();
                went_idle = true;
            }
        }
        if !self.reset_ids.is_empty() {
            self.reset_queued()?;
            let b = self.pool.buffers_mut();
            for (i, &e) in self.reset_ids.iter().enumerate() {
                self.kept.restore(b, i, e as usize, self.slots);
            }
        }
        if went_idle {
            self.rebuild_live();
        }
        Ok(())
    }

    fn batch(&self) -> Batch<'_> {
        self.pool.batch()
    }

    fn live_rows(&self) -> &[usize] {
        &self.live_rows
    }

    fn rewards(&self) -> &[f32] {
        &self.pool.buffers().reward
    }

    fn costs(&self) -> &[f32] {
        &self.pool.buffers().cost
    }

    fn taken(&self, row: usize) -> &[i32] {
        let slot = row % self.slots;
        self.pool
            .buffers()
            .taken(self.env_of(row), self.row_players[slot])
    }

    fn done(&self, row: usize) -> (bool, bool) {
        self.flags[self.env_of(row)]
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.outcomes[row]
    }

    fn finished(&self) -> &[EpisodeRow] {
        &self.finished
    }

    fn started(&self) -> &[Start] {
        &self.started
    }

    fn finals(&self) -> Option<Finals<'_>> {
        self.finals.get(self.pool.spec())
    }
}

impl<B: Bridge> PoolEnv<DirectPool<B>> {
    /// An in-process pool of `B` with line-up `players` (`"host"` or bot names) and bridge
    /// `options`, as a [`VecEnv`].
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
        Ok(PoolEnv::over(pool))
    }
}
