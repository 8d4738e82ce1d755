//! A live pool of a plugin, with the host-owned structure-of-arrays buffers it steps into.

use std::path::PathBuf;
use std::sync::Arc;

use bot_host_abi::{ErrorBuf, Event, PoolPtr, Status, StepBuffers};
use bot_host_policy::{Batch, PlanesRef};
use bot_host_sdk::{Dtype, EnvSpec};

use super::Plugin;
use super::library::view_to_string;

/// A bridge call that failed; names the plugin file, the call and the bridge's message.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{}: {call} {}: {message}", plugin.display(), describe_status(*status))]
pub struct PoolError {
    pub plugin: PathBuf,
    pub call: &'static str,
    pub status: i32,
    pub message: String,
}

impl PoolError {
    /// The bridge panicked (the pool is poisoned from now on).
    pub fn is_panic(&self) -> bool {
        self.status == Status::PANIC.0
    }
}

fn describe_status(status: i32) -> &'static str {
    match Status(status) {
        Status::PANIC => "panicked in the bridge (pool poisoned)",
        Status::POISONED => "refused: the pool was poisoned by an earlier panic",
        _ => "failed",
    }
}

/// Host-owned outputs of one pool, sized once from the spec.
#[derive(Debug)]
pub struct Buffers {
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
    pub events_per_env: usize,
    /// The spec's plane dtype (both plane buffers are empty when no slot is host-driven).
    dtype_f32: bool,
}

impl Buffers {
    fn new(spec: &EnvSpec, num_envs: usize) -> Buffers {
        let rows = num_envs * spec.host_slots();
        let planes = rows * spec.planes.len();
        let (pu8, pf32) = match spec.planes.dtype {
            Dtype::U8 => (planes, 0),
            Dtype::F32 => (0, planes),
        };
        Buffers {
            planes_u8: vec![0; pu8],
            planes_f32: vec![0.0; pf32],
            vector: vec![0.0; rows * spec.vector.len()],
            mask: vec![0; rows * spec.action.mask_len()],
            reward: vec![0.0; rows],
            cost: vec![0.0; rows],
            terminated: vec![0; num_envs],
            truncated: vec![0; num_envs],
            events: vec![Event::default(); num_envs * spec.max_events_per_step],
            event_counts: vec![0; num_envs],
            events_per_env: spec.max_events_per_step,
            dtype_f32: spec.planes.dtype == Dtype::F32,
        }
    }

    fn abi(&mut self) -> StepBuffers {
        let f32_planes = self.dtype_f32;
        let (planes, planes_len) = if f32_planes {
            (self.planes_f32.as_mut_ptr().cast(), self.planes_f32.len())
        } else {
            (self.planes_u8.as_mut_ptr().cast(), self.planes_u8.len())
        };
        StepBuffers {
            planes,
            planes_len,
            planes_f32: f32_planes as u8,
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
        }
    }

    /// The events env `env` produced in the last call (those that fit the capacity).
    pub fn env_events(&self, env: usize) -> &[Event] {
        let n = (self.event_counts[env] as usize).min(self.events_per_env);
        &self.events[env * self.events_per_env..env * self.events_per_env + n]
    }

    pub fn is_done(&self, env: usize) -> bool {
        self.terminated[env] != 0 || self.truncated[env] != 0
    }
}

/// One pool of environments inside a plugin. Dropping it destroys the pool.
#[derive(Debug)]
pub struct Pool {
    plugin: Arc<Plugin>,
    ptr: PoolPtr,
    spec: EnvSpec,
    num_envs: usize,
    pub buffers: Buffers,
}

// SAFETY: a pool handle is used by one thread at a time (`&mut self` on every call), and the
// SDK contract requires bridges to be `Send`, so the handle may move between threads.
unsafe impl Send for Pool {}

impl Pool {
    /// Create a pool of `num_envs` environments from a JSON config.
    pub fn create(
        plugin: &Arc<Plugin>,
        config: &serde_json::Value,
        num_envs: usize,
    ) -> Result<Pool, PoolError> {
        let fail = |status: Status, message: String| PoolError {
            plugin: plugin.path().to_path_buf(),
            call: "create",
            status: status.0,
            message,
        };
        let num = u32::try_from(num_envs).map_err(|_| {
            fail(
                Status::ERROR,
                format!("{num_envs} environments is too many"),
            )
        })?;
        let config_text = config.to_string();
        let mut msg = vec![0u8; 4096];
        let mut err = ErrorBuf {
            ptr: msg.as_mut_ptr(),
            cap: msg.len(),
            len: 0,
        };
        let mut ptr: PoolPtr = std::ptr::null_mut();
        let vt = plugin.vtable();
        // SAFETY: config, out and err are valid for the call; the vtable is checked.
        let status = unsafe {
            (vt.create)(
                config_text.as_ptr(),
                config_text.len(),
                num,
                &mut ptr,
                &mut err,
            )
        };
        if !status.is_ok() || ptr.is_null() {
            let text = String::from_utf8_lossy(&msg[..err.len.min(msg.len())]).into_owned();
            return Err(fail(status, text));
        }
        // SAFETY: `ptr` is a live pool; the view is copied before the next call.
        let spec_text = unsafe { view_to_string((vt.spec_json)(ptr)) };
        let spec: EnvSpec = match serde_json::from_str(&spec_text) {
            Ok(s) => s,
            Err(e) => {
                // SAFETY: destroy the pool we just created; it is not used afterwards.
                unsafe { (vt.destroy)(ptr) };
                return Err(fail(Status::ERROR, format!("spec JSON is invalid: {e}")));
            }
        };
        let buffers = Buffers::new(&spec, num_envs);
        Ok(Pool {
            plugin: Arc::clone(plugin),
            ptr,
            spec,
            num_envs,
            buffers,
        })
    }

    pub fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    pub fn num_envs(&self) -> usize {
        self.num_envs
    }

    pub fn plugin(&self) -> &Arc<Plugin> {
        &self.plugin
    }

    /// `i32`s in the pool-sized action buffer the pool's `step` takes.
    pub fn action_buffer_len(&self) -> usize {
        self.num_envs * self.spec.host_slots() * self.spec.action.len()
    }

    fn check(&self, call: &'static str, status: Status) -> Result<(), PoolError> {
        if status.is_ok() {
            return Ok(());
        }
        let mut buf = vec![0u8; 4096];
        // SAFETY: `buf` is valid for its length; the pool is live.
        let n = unsafe { (self.plugin.vtable().last_error)(self.ptr, buf.as_mut_ptr(), buf.len()) };
        Err(PoolError {
            plugin: self.plugin.path().to_path_buf(),
            call,
            status: status.0,
            message: String::from_utf8_lossy(&buf[..n.min(buf.len())]).into_owned(),
        })
    }

    /// Reset the environments `ids` with one seed each.
    pub fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        assert_eq!(ids.len(), seeds.len(), "one seed per env id");
        let out = self.buffers.abi();
        // SAFETY: ids/seeds are valid for `ids.len()` elements; `out` points into our buffers,
        // which are not touched until the call returns.
        let status = unsafe {
            (self.plugin.vtable().reset)(self.ptr, ids.as_ptr(), ids.len(), seeds.as_ptr(), &out)
        };
        self.check("reset", status)
    }

    /// Step the environments `ids`; `actions` is pool-sized.
    pub fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        let out = self.buffers.abi();
        // SAFETY: as in `reset`; `actions` is valid for its length.
        let status = unsafe {
            (self.plugin.vtable().step)(
                self.ptr,
                ids.as_ptr(),
                ids.len(),
                actions.as_ptr(),
                actions.len(),
                &out,
            )
        };
        self.check("step", status)
    }

    /// The bridge's slow-path statistics.
    pub fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        // SAFETY: the pool is live; the view is copied before the next call.
        let text = unsafe { view_to_string((self.plugin.vtable().info_json)(self.ptr)) };
        serde_json::from_str(&text).map_err(|e| PoolError {
            plugin: self.plugin.path().to_path_buf(),
            call: "info",
            status: Status::ERROR.0,
            message: format!("invalid JSON: {e}"),
        })
    }

    /// An RGB frame of env `env` (`height*width*3` bytes), if the bridge renders.
    pub fn render(&mut self, env: usize) -> Result<Option<(usize, usize, Vec<u8>)>, PoolError> {
        let Some(r) = self.spec.render else {
            return Ok(None);
        };
        let mut rgb = vec![0u8; r.width * r.height * 3];
        // SAFETY: `rgb` is valid for its length; the pool is live.
        let status = unsafe {
            (self.plugin.vtable().render)(self.ptr, env as u32, rgb.as_mut_ptr(), rgb.len())
        };
        self.check("render", status)?;
        Ok(Some((r.width, r.height, rgb)))
    }

    /// The agent's read-only view of the current observations and masks.
    pub fn batch(&self) -> Batch<'_> {
        let planes = match self.spec.planes.dtype {
            Dtype::U8 => PlanesRef::U8(&self.buffers.planes_u8),
            Dtype::F32 => PlanesRef::F32(&self.buffers.planes_f32),
        };
        Batch {
            spec: &self.spec,
            planes,
            vector: &self.buffers.vector,
            mask: &self.buffers.mask,
        }
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        // SAFETY: the pool is live and destroyed exactly once, here.
        unsafe { (self.plugin.vtable().destroy)(self.ptr) };
    }
}
