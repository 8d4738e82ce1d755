//! Drive a [`Bridge`] in-process, without the ABI, through exactly the same checks and row
//! handling as the plugin path. For bridge tests (the conformance suite runs every bridge this
//! way) and for measuring the ABI's overhead.

use std::marker::PhantomData;
use std::ops::{Deref, DerefMut};

use crate::out::Planes;
use crate::pool::{PoolCore, Slices};
use crate::raw::{Frame, PoolBuffers, PoolError, PoolFactory, RawPool};
use crate::{Bridge, BridgeError, Describe, EnvSpec, Event};

/// A pool of `B` with its own [`PoolBuffers`] (the host's layout). It dereferences to its
/// buffers, so a test reads `pool.reward[0]` as the host would.
#[derive(Debug)]
pub struct DirectPool<B> {
    core: PoolCore<B>,
    buffers: PoolBuffers,
}

impl<B: Bridge> DirectPool<B> {
    /// `config` is the same JSON the host would send.
    pub fn new(config: &str, num_envs: usize) -> Result<Self, BridgeError> {
        let core = PoolCore::<B>::create(config.as_bytes(), num_envs)?;
        let buffers = PoolBuffers::new(&core.spec, num_envs);
        Ok(DirectPool { core, buffers })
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
        self.buffers.env_events(env)
    }

    fn split(&mut self) -> (&mut PoolCore<B>, Slices<'_>) {
        let b = &mut self.buffers;
        let planes = if self.core.planes_f32 {
            Planes::F32(&mut b.planes_f32)
        } else {
            Planes::U8(&mut b.planes_u8)
        };
        (
            &mut self.core,
            Slices {
                planes,
                vector: &mut b.vector,
                mask: &mut b.mask,
                reward: &mut b.reward,
                cost: &mut b.cost,
                terminated: &mut b.terminated,
                truncated: &mut b.truncated,
                events: &mut b.events,
                event_counts: &mut b.event_counts,
                taken: &mut b.taken,
            },
        )
    }

    fn origin() -> String {
        format!("{} (in-process)", B::describe().name)
    }

    fn fail(call: &'static str, e: BridgeError) -> PoolError {
        PoolError::new(Self::origin(), call, e.0)
    }
}

impl<B> Deref for DirectPool<B> {
    type Target = PoolBuffers;

    fn deref(&self) -> &PoolBuffers {
        &self.buffers
    }
}

impl<B> DerefMut for DirectPool<B> {
    fn deref_mut(&mut self) -> &mut PoolBuffers {
        &mut self.buffers
    }
}

impl<B: Bridge> RawPool for DirectPool<B> {
    fn spec(&self) -> &EnvSpec {
        &self.core.spec
    }

    fn num_envs(&self) -> usize {
        self.core.num_envs
    }

    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        DirectPool::reset(self, ids, seeds).map_err(|e| Self::fail("reset", e))
    }

    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        DirectPool::step(self, ids, actions).map_err(|e| Self::fail("step", e))
    }

    fn buffers(&self) -> &PoolBuffers {
        &self.buffers
    }

    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        &mut self.buffers
    }

    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        Ok(self.core.bridge.info())
    }

    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        let Some(r) = self.core.spec.render else {
            return Ok(None);
        };
        if env >= self.core.num_envs {
            return Err(Self::fail(
                "render",
                BridgeError(format!(
                    "env id {env} out of range (pool has {})",
                    self.core.num_envs
                )),
            ));
        }
        let mut rgb = vec![0u8; r.width * r.height * 3];
        self.core
            .bridge
            .render(env, &mut rgb)
            .map_err(|e| Self::fail("render", e))?;
        Ok(Some(Frame {
            width: r.width,
            height: r.height,
            rgb,
        }))
    }
}

/// Makes [`DirectPool`]s of `B`: the in-process [`PoolFactory`].
#[derive(Debug)]
pub struct Direct<B> {
    describe: Describe,
    bridge: PhantomData<fn() -> B>,
}

impl<B: Bridge> Direct<B> {
    pub fn new() -> Self {
        Direct {
            describe: B::describe(),
            bridge: PhantomData,
        }
    }
}

impl<B: Bridge> Default for Direct<B> {
    fn default() -> Self {
        Direct::new()
    }
}

impl<B: Bridge> PoolFactory for Direct<B> {
    type Pool = DirectPool<B>;

    fn describe(&self) -> &Describe {
        &self.describe
    }

    fn origin(&self) -> String {
        DirectPool::<B>::origin()
    }

    fn create(
        &self,
        config: &serde_json::Value,
        num_envs: usize,
    ) -> Result<DirectPool<B>, PoolError> {
        DirectPool::new(&config.to_string(), num_envs)
            .map_err(|e| PoolError::new(self.origin(), "create", e.0))
    }
}
