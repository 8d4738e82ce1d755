//! The raw pool: what every consumer of a bridge steps, whether the bridge is a plugin behind
//! the C ABI (the host's `Pool`) or a Rust type in the same process ([`crate::DirectPool`]).
//!
//! [`PoolBuffers`] are the structure-of-arrays outputs of one pool, defined once for both: the
//! host allocates them at create and the bridge writes into them. [`RawPool`] is the batched
//! `reset`/`step` over them, [`PoolFactory`] makes pools (the conformance suite needs fresh
//! ones), and [`Batch`] is the read-only view of the current observations an agent acts on.

use std::fmt;

use crate::abi::{ACTION_UNKNOWN, Event, Status, StepBuffers};
use crate::spec::{Describe, Dtype, EnvSpec};

/// Observation planes of a batch, in the dtype the spec declares.
#[derive(Debug, Clone, Copy)]
pub enum PlanesRef<'a> {
    U8(&'a [u8]),
    F32(&'a [f32]),
}

/// Read-only view of a pool's buffers: `rows = num_envs * host_slots`.
#[derive(Debug, Clone, Copy)]
pub struct Batch<'a> {
    pub spec: &'a EnvSpec,
    pub planes: PlanesRef<'a>,
    pub vector: &'a [f32],
    pub mask: &'a [u8],
}

impl<'a> Batch<'a> {
    /// The legality mask of one row: one byte per logit, components laid out cell by cell.
    pub fn mask_row(&self, row: usize) -> &'a [u8] {
        let n = self.spec.action.mask_len();
        &self.mask[row * n..(row + 1) * n]
    }

    pub fn vector_row(&self, row: usize) -> &'a [f32] {
        let n = self.spec.vector.len();
        &self.vector[row * n..(row + 1) * n]
    }
}

/// A pool call that failed: names the pool (a plugin file, or an in-process bridge), the call,
/// and the bridge's message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{pool}: {call} {}: {message}", describe_status(*status))]
pub struct PoolError {
    pub pool: String,
    pub call: &'static str,
    pub status: i32,
    pub message: String,
}

impl PoolError {
    pub fn new(pool: impl Into<String>, call: &'static str, message: impl Into<String>) -> Self {
        PoolError {
            pool: pool.into(),
            call,
            status: Status::ERROR.0,
            message: message.into(),
        }
    }

    /// The bridge panicked (the pool is poisoned from now on).
    pub fn is_panic(&self) -> bool {
        self.status == Status::PANIC.0
    }
}

impl From<PoolError> for crate::BridgeError {
    fn from(e: PoolError) -> Self {
        crate::BridgeError(e.to_string())
    }
}

fn describe_status(status: i32) -> &'static str {
    match Status(status) {
        Status::PANIC => "panicked in the bridge (pool poisoned)",
        Status::POISONED => "refused: the pool was poisoned by an earlier panic",
        _ => "failed",
    }
}

/// An RGB frame of one env.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    pub width: usize,
    pub height: usize,
    /// `height * width * 3` bytes, row-major.
    pub rgb: Vec<u8>,
}

/// The outputs of one pool, sized once from its spec (see `abi::StepBuffers` for the layout).
#[derive(Debug, Clone)]
pub struct PoolBuffers {
    pub planes_u8: Vec<u8>,
    pub planes_f32: Vec<f32>,
    pub vector: Vec<f32>,
    pub mask: Vec<u8>,
    pub reward: Vec<f32>,
    pub cost: Vec<f32>,
    pub terminated: Vec<u8>,
    pub truncated: Vec<u8>,
    pub events: Vec<Event>,
    pub event_counts: Vec<u32>,
    /// Per env and player slot: the action the slot played on the last step.
    pub taken: Vec<i32>,
    pub events_per_env: usize,
    players: usize,
    action_len: usize,
    planes_are_f32: bool,
}

impl PoolBuffers {
    pub fn new(spec: &EnvSpec, num_envs: usize) -> PoolBuffers {
        let rows = num_envs * spec.host_slots();
        let planes = rows * spec.planes.len();
        let f32_planes = spec.planes.dtype == Dtype::F32;
        let players = spec.players.len();
        PoolBuffers {
            planes_u8: vec![0; if f32_planes { 0 } else { planes }],
            planes_f32: vec![0.0; if f32_planes { planes } else { 0 }],
            vector: vec![0.0; rows * spec.vector.len()],
            mask: vec![0; rows * spec.action.mask_len()],
            reward: vec![0.0; rows],
            cost: vec![0.0; rows],
            terminated: vec![0; num_envs],
            truncated: vec![0; num_envs],
            events: vec![Event::default(); num_envs * spec.max_events_per_step],
            event_counts: vec![0; num_envs],
            taken: vec![ACTION_UNKNOWN; num_envs * players * spec.action.len()],
            events_per_env: spec.max_events_per_step,
            players,
            action_len: spec.action.len(),
            planes_are_f32: f32_planes,
        }
    }

    /// The C view of these buffers, for one bridge call.
    pub fn abi(&mut self) -> StepBuffers {
        let (planes, planes_len) = if self.planes_are_f32 {
            (self.planes_f32.as_mut_ptr().cast(), self.planes_f32.len())
        } else {
            (self.planes_u8.as_mut_ptr().cast(), self.planes_u8.len())
        };
        StepBuffers {
            planes,
            planes_len,
            planes_f32: self.planes_are_f32 as u8,
            vector: self.vector.as_mut_ptr(),
            vector_len: self.vector.len(),
            mask: self.mask.as_mut_ptr(),
            mask_len: self.mask.len(),
            reward: self.reward.as_mut_ptr(),
            reward_len: self.reward.len(),
            cost: self.cost.as_mut_ptr(),
            cost_len: self.cost.len(),
            terminated: self.terminated.as_mut_ptr(),
            terminated_len: self.terminated.len(),
            truncated: self.truncated.as_mut_ptr(),
            truncated_len: self.truncated.len(),
            events: self.events.as_mut_ptr(),
            events_len: self.events.len(),
            event_counts: self.event_counts.as_mut_ptr(),
            event_counts_len: self.event_counts.len(),
            taken: self.taken.as_mut_ptr(),
            taken_len: self.taken.len(),
        }
    }

    /// The events env `env` produced in the last call (those that fit the capacity).
    #[inline]
    pub fn env_events(&self, env: usize) -> &[Event] {
        let n = (self.event_counts[env] as usize).min(self.events_per_env);
        &self.events[env * self.events_per_env..env * self.events_per_env + n]
    }

    /// Events env `env` produced in the last call that did not fit the capacity.
    pub fn dropped_events(&self, env: usize) -> usize {
        (self.event_counts[env] as usize).saturating_sub(self.events_per_env)
    }

    pub fn is_done(&self, env: usize) -> bool {
        self.terminated[env] != 0 || self.truncated[env] != 0
    }

    /// The action player slot `player` of env `env` played on the last step.
    #[inline]
    pub fn taken(&self, env: usize, player: usize) -> &[i32] {
        let at = (env * self.players + player) * self.action_len;
        &self.taken[at..at + self.action_len]
    }

    /// Every player slot's action of env `env` on the last step, player by player.
    pub fn env_taken(&self, env: usize) -> std::ops::Range<usize> {
        let n = self.players * self.action_len;
        env * n..(env + 1) * n
    }

    /// The agent's view of the current observations and masks.
    pub fn batch<'a>(&'a self, spec: &'a EnvSpec) -> Batch<'a> {
        let planes = if self.planes_are_f32 {
            PlanesRef::F32(&self.planes_f32)
        } else {
            PlanesRef::U8(&self.planes_u8)
        };
        Batch {
            spec,
            planes,
            vector: &self.vector,
            mask: &self.mask,
        }
    }
}

/// A pool of environments stepped in batches into its [`PoolBuffers`].
///
/// `reset(ids, seeds)` starts an episode in each env of `ids`; `step(ids, actions)` advances
/// each by one environment step (`actions` is pool-sized, `num_envs * host_slots *
/// action.len()` values, of which only the rows of `ids` are read). Both write only the rows
/// of `ids`. Stepping an env whose episode ended is refused until it is reset.
pub trait RawPool: Send {
    fn spec(&self) -> &EnvSpec;
    fn num_envs(&self) -> usize;
    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError>;
    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError>;
    fn buffers(&self) -> &PoolBuffers;
    fn buffers_mut(&mut self) -> &mut PoolBuffers;
    /// The bridge's slow-path statistics.
    fn info(&mut self) -> Result<serde_json::Value, PoolError>;
    /// A frame of env `env`, if the bridge renders.
    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError>;

    /// `i32`s in the pool-sized action buffer `step` takes.
    fn action_buffer_len(&self) -> usize {
        self.num_envs() * self.spec().host_slots() * self.spec().action.len()
    }

    /// The current observations and masks.
    fn batch(&self) -> Batch<'_> {
        self.buffers().batch(self.spec())
    }
}

impl<P: RawPool + ?Sized> RawPool for Box<P> {
    fn spec(&self) -> &EnvSpec {
        (**self).spec()
    }
    fn num_envs(&self) -> usize {
        (**self).num_envs()
    }
    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        (**self).reset(ids, seeds)
    }
    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        (**self).step(ids, actions)
    }
    fn buffers(&self) -> &PoolBuffers {
        (**self).buffers()
    }
    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        (**self).buffers_mut()
    }
    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        (**self).info()
    }
    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        (**self).render(env)
    }
}

/// Makes pools of one bridge from JSON configs.
pub trait PoolFactory: Sync {
    type Pool: RawPool;
    /// What `describe` returned.
    fn describe(&self) -> &Describe;
    /// Where the bridge comes from, for messages (a plugin file, or an in-process bridge).
    fn origin(&self) -> String;
    fn create(&self, config: &serde_json::Value, num_envs: usize) -> Result<Self::Pool, PoolError>;
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{} RGB frame", self.width, self.height)
    }
}
