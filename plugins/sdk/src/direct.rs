//! Drive a [`Bridge`] in-process, without the ABI, through exactly the same checks and row
//! handling as the plugin path. For bridge tests and for measuring the ABI's overhead.

use crate::out::Planes;
use crate::pool::{PoolCore, Slices};
use crate::{Bridge, BridgeError, EnvSpec, Event};

/// A pool of `B` with its own structure-of-arrays buffers (the host's layout).
#[derive(Debug)]
pub struct DirectPool<B> {
    core: PoolCore<B>,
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
}

impl<B: Bridge> DirectPool<B> {
    /// `config` is the same JSON the host would send.
    pub fn new(config: &str, num_envs: usize) -> Result<Self, BridgeError> {
        let core = PoolCore::<B>::create(config.as_bytes(), num_envs)?;
        let z = core.sizes();
        let (pu8, pf32) = if core.planes_f32 {
            (0, z.planes)
        } else {
            (z.planes, 0)
        };
        Ok(DirectPool {
            core,
            planes_u8: vec![0; pu8],
            planes_f32: vec![0.0; pf32],
            vector: vec![0.0; z.vector],
            mask: vec![0; z.mask],
            reward: vec![0.0; z.rows],
            cost: vec![0.0; z.rows],
            terminated: vec![0; z.envs],
            truncated: vec![0; z.envs],
            events: vec![Event::default(); z.events],
            event_counts: vec![0; z.envs],
        })
    }

    pub fn spec(&self) -> &EnvSpec {
        &self.core.spec
    }

    pub fn bridge(&self) -> &B {
        &self.core.bridge
    }

    pub fn bridge_mut(&mut self) -> &mut B {
        &mut self.core.bridge
    }

    /// `i32`s in the pool-sized action buffer.
    pub fn action_buffer_len(&self) -> usize {
        self.core.sizes().actions
    }

    pub fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), BridgeError> {
        let (core, mut s) = self.split();
        core.reset(ids, seeds, &mut s)
    }

    pub fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), BridgeError> {
        let (core, mut s) = self.split();
        core.step(ids, actions, &mut s)
    }

    /// The events env `env` produced in the last call (those that fit).
    pub fn env_events(&self, env: usize) -> &[Event] {
        let cap = self.core.events_per_env;
        let n = (self.event_counts[env] as usize).min(cap);
        &self.events[env * cap..env * cap + n]
    }

    fn split(&mut self) -> (&mut PoolCore<B>, Slices<'_>) {
        let planes = if self.core.planes_f32 {
            Planes::F32(&mut self.planes_f32)
        } else {
            Planes::U8(&mut self.planes_u8)
        };
        (
            &mut self.core,
            Slices {
                planes,
                vector: &mut self.vector,
                mask: &mut self.mask,
                reward: &mut self.reward,
                cost: &mut self.cost,
                terminated: &mut self.terminated,
                truncated: &mut self.truncated,
                events: &mut self.events,
                event_counts: &mut self.event_counts,
            },
        )
    }
}
