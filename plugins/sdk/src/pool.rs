//! The safe core of a pool: sizes, argument checks, per-env row borrowing and auto-reset.
//! Shared by the C entry points ([`crate::ffi`]) and the in-process [`crate::direct`] driver,
//! so that a bridge behaves identically through the ABI and when called as a Rust library.

use std::ops::Range;

use crate::abi::{ACTION_DELEGATE, ACTION_UNKNOWN};
use crate::out::{EnvOut, EventSink, Planes};
use crate::rng::mix_seed;
use crate::spec::{Dtype, EnvSpec};
use crate::{Bridge, BridgeError, Config, Event};

/// A bridge plus the sizes every call is checked against.
#[derive(Debug)]
pub(crate) struct PoolCore<B> {
    pub(crate) bridge: B,
    pub(crate) spec: EnvSpec,
    pub(crate) num_envs: usize,
    pub(crate) host_slots: usize,
    pub(crate) planes_f32: bool,
    planes_row: usize,
    vector_row: usize,
    mask_row: usize,
    nvec: Vec<u32>,
    action_row: usize,
    pub(crate) events_per_env: usize,
    /// Player slots (all drivers) per env, and the player of each host row.
    players: usize,
    row_players: Vec<usize>,
    /// Per host row: whether a stand-in bot may play it; and whether any row may.
    row_stand_in: Vec<bool>,
    any_stand_in: bool,
    /// Per player slot: its host row, if the host drives it.
    player_rows: Vec<Option<usize>>,
    auto_reset: bool,
    /// The seed of each env's current episode, for auto-reset.
    seeds: Vec<u64>,
    /// Per env: reset since its last terminal step (a finished env must be reset first).
    live: Vec<bool>,
    /// Auto-reset writes its reward/cost here so the step's own values survive.
    scratch_reward: Vec<f32>,
    scratch_cost: Vec<f32>,
}

/// The host's buffers for the whole pool, already checked for size.
#[derive(Debug)]
pub(crate) struct Slices<'a> {
    pub(crate) planes: Planes<'a>,
    pub(crate) vector: &'a mut [f32],
    pub(crate) mask: &'a mut [u8],
    pub(crate) reward: &'a mut [f32],
    pub(crate) cost: &'a mut [f32],
    pub(crate) terminated: &'a mut [u8],
    pub(crate) truncated: &'a mut [u8],
    pub(crate) events: &'a mut [Event],
    pub(crate) event_counts: &'a mut [u32],
    pub(crate) taken: &'a mut [i32],
}

/// Element counts of every buffer of a pool.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Sizes {
    pub(crate) planes: usize,
    pub(crate) vector: usize,
    pub(crate) mask: usize,
    pub(crate) rows: usize,
    pub(crate) envs: usize,
    pub(crate) events: usize,
    pub(crate) actions: usize,
    pub(crate) taken: usize,
}

impl<B: Bridge> PoolCore<B> {
    pub(crate) fn create(config: &[u8], num_envs: usize) -> Result<Self, BridgeError> {
        if num_envs == 0 {
            return Err(BridgeError::new("num_envs must be at least 1"));
        }
        let config = Config::parse(config)?;
        let bots = B::describe().bots;
        if let Some(name) = config
            .stand_ins
            .iter()
            .flatten()
            .find(|n| !bots.contains(n))
        {
            return Err(BridgeError(format!(
                "config `stand_ins`: unknown bot `{name}` (known: {})",
                bots.join(", ")
            )));
        }
        let bridge = B::create(&config, num_envs)?;
        let spec = bridge.spec().clone();
        spec.validate()
            .map_err(|e| BridgeError(format!("the bridge's spec is invalid: {e}")))?;
        let host_slots = spec.host_slots();
        let row_players: Vec<usize> = (0..host_slots)
            .map(|r| spec.host_slot_player(r).unwrap_or(r))
            .collect();
        let row_stand_in: Vec<bool> = row_players
            .iter()
            .map(|&p| config.stand_in(p).is_some())
            .collect();
        let player_rows = (0..spec.players.len())
            .map(|p| row_players.iter().position(|&q| q == p))
            .collect();
        Ok(PoolCore {
            players: spec.players.len(),
            row_players,
            any_stand_in: row_stand_in.contains(&true),
            row_stand_in,
            player_rows,
            num_envs,
            host_slots,
            planes_f32: spec.planes.dtype == Dtype::F32,
            planes_row: spec.planes.len(),
            vector_row: spec.vector.len(),
            mask_row: spec.action.mask_len(),
            nvec: spec.action.nvec.clone(),
            action_row: spec.action.len(),
            events_per_env: spec.max_events_per_step,
            auto_reset: config.auto_reset,
            seeds: vec![0; num_envs],
            live: vec![false; num_envs],
            scratch_reward: vec![0.0; host_slots],
            scratch_cost: vec![0.0; host_slots],
            spec,
            bridge,
        })
    }

    pub(crate) fn sizes(&self) -> Sizes {
        let rows = self.num_envs * self.host_slots;
        Sizes {
            planes: rows * self.planes_row,
            vector: rows * self.vector_row,
            mask: rows * self.mask_row,
            rows,
            envs: self.num_envs,
            events: self.num_envs * self.events_per_env,
            actions: rows * self.action_row,
            taken: self.num_envs * self.players * self.action_row,
        }
    }

    fn check_ids(&self, ids: &[u32]) -> Result<(), BridgeError> {
        match ids.iter().find(|&&i| i as usize >= self.num_envs) {
            Some(bad) => Err(BridgeError(format!(
                "env id {bad} out of range (pool has {})",
                self.num_envs
            ))),
            None => Ok(()),
        }
    }

    pub(crate) fn reset(
        &mut self,
        ids: &[u32],
        seeds: &[u64],
        s: &mut Slices<'_>,
    ) -> Result<(), BridgeError> {
        self.check_ids(ids)?;
        if seeds.len() != ids.len() {
            return Err(BridgeError(format!(
                "{} seeds for {} env ids",
                seeds.len(),
                ids.len()
            )));
        }
        for (&id, &seed) in ids.iter().zip(seeds) {
            let env = id as usize;
            self.seeds[env] = seed;
            self.live[env] = false;
            let mut o = env_out(self.layout(), s, env);
            o.taken.fill(ACTION_UNKNOWN);
            self.bridge.reset(env, seed, &mut o)?;
            self.live[env] = true;
        }
        Ok(())
    }

    pub(crate) fn step(
        &mut self,
        ids: &[u32],
        actions: &[i32],
        s: &mut Slices<'_>,
    ) -> Result<(), BridgeError> {
        self.check_ids(ids)?;
        let want = self.sizes().actions;
        if actions.len() != want {
            return Err(BridgeError(format!(
                "buffer `actions` has {} elements, the pool needs {want}",
                actions.len()
            )));
        }
        if let Some(&id) = ids.iter().find(|&&id| !self.live[id as usize]) {
            return Err(BridgeError(format!(
                "env {id}: no episode in progress (never reset, or over); reset it first"
            )));
        }
        for &id in ids {
            let env = id as usize;
            let acts = &actions[rows(env, self.host_slots * self.action_row)];
            self.check_actions(acts, env)?;
            let mut o = env_out(self.layout(), s, env);
            self.prefill_taken(acts, o.taken);
            self.bridge.step(env, acts, &mut o)?;
            self.check_taken(acts, o.taken, env)?;
            self.live[env] = !o.is_done();
            if self.auto_reset && o.is_done() {
                let seed = mix_seed(self.seeds[env]);
                self.seeds[env] = seed;
                let mut r = reset_out(&mut o, &mut self.scratch_reward, &mut self.scratch_cost);
                self.bridge.reset(env, seed, &mut r.out())?;
                self.live[env] = true;
            }
        }
        Ok(())
    }

    /// Every value of every row in range, except delegated rows, which only a slot with a
    /// stand-in may send.
    fn check_actions(&self, acts: &[i32], env: usize) -> Result<(), BridgeError> {
        // The common case first; the row by row pass below also words a refusal precisely.
        if !self.any_stand_in && check_actions(&self.nvec, acts, env, 0).is_ok() {
            return Ok(());
        }
        let a = self.action_row;
        for (slot, row) in acts.chunks(a.max(1)).enumerate() {
            if row.first() == Some(&ACTION_DELEGATE) {
                if !self.row_stand_in[slot] {
                    return Err(BridgeError(format!(
                        "env {env}: host slot {slot} delegated its action, but the config \
                         names no stand-in bot for player {}",
                        self.row_players[slot]
                    )));
                }
                continue;
            }
            check_actions(&self.nvec, row, env, slot * a)?;
        }
        Ok(())
    }

    /// Before a step: host rows report the actions they sent; everyone else is unknown until
    /// the bridge says what its bots chose.
    fn prefill_taken(&self, acts: &[i32], taken: &mut [i32]) {
        let a = self.action_row;
        for (p, dst) in taken.chunks_mut(a.max(1)).enumerate() {
            let sent = self.player_rows[p]
                .map(|slot| &acts[slot * a..(slot + 1) * a])
                .filter(|row| row.first() != Some(&ACTION_DELEGATE));
            // One-value rows (global actions) without `memcpy`/`memset` calls: this runs for
            // every player of every env on every step.
            match (sent, &mut *dst) {
                (Some([v]), [d]) => *d = *v,
                (None, [d]) => *d = ACTION_UNKNOWN,
                (Some(row), _) => dst.copy_from_slice(row),
                (None, _) => dst.fill(ACTION_UNKNOWN),
            }
        }
    }

    /// After a step: every delegated row was played by its stand-in, who reported a legal
    /// action in the host's encoding.
    fn check_taken(&self, acts: &[i32], taken: &[i32], env: usize) -> Result<(), BridgeError> {
        if !self.any_stand_in {
            return Ok(());
        }
        let a = self.action_row;
        for (slot, row) in acts.chunks(a.max(1)).enumerate() {
            if row.first() == Some(&ACTION_DELEGATE) {
                let p = self.row_players[slot];
                check_actions(&self.nvec, &taken[p * a..(p + 1) * a], env, 0).map_err(|e| {
                    BridgeError(format!(
                        "the stand-in bot of player {p} did not report the action it played \
                         ({e})"
                    ))
                })?;
            }
        }
        Ok(())
    }

    fn layout(&self) -> Layout {
        Layout {
            players: self.players,
            action_row: self.action_row,
            host_slots: self.host_slots,
            planes_row: self.planes_row,
            vector_row: self.vector_row,
            mask_row: self.mask_row,
            events_per_env: self.events_per_env,
        }
    }
}

#[derive(Clone, Copy)]
struct Layout {
    players: usize,
    action_row: usize,
    host_slots: usize,
    planes_row: usize,
    vector_row: usize,
    mask_row: usize,
    events_per_env: usize,
}

fn rows(env: usize, per_env: usize) -> Range<usize> {
    env * per_env..(env + 1) * per_env
}

/// Zero env `env`'s rewards, costs, flags and event count, and borrow its rows.
fn env_out<'s>(l: Layout, s: &'s mut Slices<'_>, env: usize) -> EnvOut<'s> {
    let planes = match &mut s.planes {
        Planes::U8(v) => Planes::U8(&mut v[rows(env, l.host_slots * l.planes_row)]),
        Planes::F32(v) => Planes::F32(&mut v[rows(env, l.host_slots * l.planes_row)]),
    };
    let reward = &mut s.reward[rows(env, l.host_slots)];
    let cost = &mut s.cost[rows(env, l.host_slots)];
    reward.fill(0.0);
    cost.fill(0.0);
    s.terminated[env] = 0;
    s.truncated[env] = 0;
    s.event_counts[env] = 0;
    // Not cleared here: a step's `prefill_taken` writes every value of it (on a per-cell game
    // that is thousands of values an env, so it is written once), and a reset clears it.
    let taken = &mut s.taken[rows(env, l.players * l.action_row)];
    EnvOut {
        players: l.players,
        action_len: l.action_row,
        taken,
        host_slots: l.host_slots,
        planes,
        vector: &mut s.vector[rows(env, l.host_slots * l.vector_row)],
        mask: &mut s.mask[rows(env, l.host_slots * l.mask_row)],
        reward,
        cost,
        terminated: &mut s.terminated[env],
        truncated: &mut s.truncated[env],
        events: EventSink {
            buf: &mut s.events[rows(env, l.events_per_env)],
            count: &mut s.event_counts[env],
        },
    }
}

/// Borrowed pieces for resetting a finished env in place: its observation and mask rows, with
/// scratch reward/cost/flags/events so the step's own values survive.
struct ResetOut<'o> {
    players: usize,
    action_len: usize,
    host_slots: usize,
    planes: Planes<'o>,
    vector: &'o mut [f32],
    mask: &'o mut [u8],
    reward: &'o mut [f32],
    cost: &'o mut [f32],
    flags: [u8; 2],
    count: u32,
}

impl ResetOut<'_> {
    fn out(&mut self) -> EnvOut<'_> {
        let [term, trunc] = &mut self.flags;
        EnvOut {
            players: self.players,
            action_len: self.action_len,
            taken: &mut [],
            host_slots: self.host_slots,
            planes: match &mut self.planes {
                Planes::U8(v) => Planes::U8(v),
                Planes::F32(v) => Planes::F32(v),
            },
            vector: self.vector,
            mask: self.mask,
            reward: self.reward,
            cost: self.cost,
            terminated: term,
            truncated: trunc,
            events: EventSink {
                buf: &mut [],
                count: &mut self.count,
            },
        }
    }
}

fn reset_out<'o>(
    o: &'o mut EnvOut<'_>,
    reward: &'o mut [f32],
    cost: &'o mut [f32],
) -> ResetOut<'o> {
    ResetOut {
        players: o.players,
        action_len: o.action_len,
        host_slots: o.host_slots,
        planes: match &mut o.planes {
            Planes::U8(v) => Planes::U8(v),
            Planes::F32(v) => Planes::F32(v),
        },
        vector: o.vector,
        mask: o.mask,
        reward,
        cost,
        flags: [0, 0],
        count: 0,
    }
}

/// `acts` starts at position `first` of the env's action rows (for the message).
fn check_actions(nvec: &[u32], acts: &[i32], env: usize, first: usize) -> Result<(), BridgeError> {
    // The common case in one branch-free pass (a negative value casts to a huge u32, and no
    // `%` per value: on a per-cell game a row holds thousands); the loop below finds the
    // culprit.
    let all_in_range = acts.chunks(nvec.len().max(1)).fold(true, |ok, chunk| {
        chunk
            .iter()
            .zip(nvec)
            .fold(ok, |ok, (&a, &n)| ok & ((a as u32) < n))
    });
    if all_in_range {
        return Ok(());
    }
    for (i, &a) in acts.iter().enumerate() {
        let n = nvec[i % nvec.len()];
        if a < 0 || a as u32 >= n {
            return Err(BridgeError(format!(
                "env {env}: action value {a} at position {} is outside 0..{n}",
                first + i
            )));
        }
    }
    Ok(())
}
