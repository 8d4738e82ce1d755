//! A live pool of a plugin: the [`RawPool`] behind the C ABI, stepping into the SDK's
//! [`PoolBuffers`] (the same buffers an in-process `DirectPool` uses).

use std::sync::Arc;

use bot_host_abi::{ErrorBuf, PoolPtr, Status};
use bot_host_sdk::{EnvSpec, Frame, PoolBuffers, PoolError, PoolFactory, RawPool};

use super::Plugin;
use super::crash::Call;
use super::library::view_to_string;

/// One pool of environments inside a plugin. Dropping it destroys the pool.
#[derive(Debug)]
pub struct Pool {
    plugin: Arc<Plugin>,
    ptr: PoolPtr,
    spec: EnvSpec,
    num_envs: usize,
    pub buffers: PoolBuffers,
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
            pool: plugin.path().display().to_string(),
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
        let _in_call = plugin.enter(Call::Create);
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
        let spec = serde_json::from_str::<EnvSpec>(&spec_text)
            .map_err(|e| format!("spec JSON is invalid: {e}"))
            .and_then(|s| {
                s.validate()
                    .map(|()| s)
                    .map_err(|e| format!("the bridge's spec is invalid: {e}"))
            });
        let spec = match spec {
            Ok(s) => s,
            Err(e) => {
                // SAFETY: destroy the pool we just created; it is not used afterwards.
                unsafe { (vt.destroy)(ptr) };
                return Err(fail(Status::ERROR, e));
            }
        };
        let buffers = PoolBuffers::new(&spec, num_envs);
        Ok(Pool {
            plugin: Arc::clone(plugin),
            ptr,
            spec,
            num_envs,
            buffers,
        })
    }

    pub fn plugin(&self) -> &Arc<Plugin> {
        &self.plugin
    }

    fn origin(&self) -> String {
        self.plugin.path().display().to_string()
    }

    fn check(&self, call: &'static str, status: Status) -> Result<(), PoolError> {
        if status.is_ok() {
            return Ok(());
        }
        let mut buf = vec![0u8; 4096];
        let _in_call = self.plugin.enter(Call::LastError);
        // SAFETY: `buf` is valid for its length; the pool is live.
        let n = unsafe { (self.plugin.vtable().last_error)(self.ptr, buf.as_mut_ptr(), buf.len()) };
        Err(PoolError {
            pool: self.origin(),
            call,
            status: status.0,
            message: String::from_utf8_lossy(&buf[..n.min(buf.len())]).into_owned(),
        })
    }
}

impl RawPool for Pool {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn num_envs(&self) -> usize {
        self.num_envs
    }

    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        if ids.len() != seeds.len() {
            let message = format!("{} seeds for {} env ids", seeds.len(), ids.len());
            return Err(PoolError::new(self.origin(), "reset", message));
        }
        let out = self.buffers.abi();
        let _in_call = self.plugin.enter(Call::Reset);
        // SAFETY: ids/seeds are valid for `ids.len()` elements (checked above); `out`
        // points into our buffers, which are not touched until the call returns.
        let status = unsafe {
            (self.plugin.vtable().reset)(self.ptr, ids.as_ptr(), ids.len(), seeds.as_ptr(), &out)
        };
        self.check("reset", status)
    }

    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        let out = self.buffers.abi();
        let _in_call = self.plugin.enter(Call::Step);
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

    fn buffers(&self) -> &PoolBuffers {
        &self.buffers
    }

    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        &mut self.buffers
    }

    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        let _in_call = self.plugin.enter(Call::Info);
        // SAFETY: the pool is live; the view is copied before the next call.
        let text = unsafe { view_to_string((self.plugin.vtable().info_json)(self.ptr)) };
        serde_json::from_str(&text)
            .map_err(|e| PoolError::new(self.origin(), "info", format!("invalid JSON: {e}")))
    }

    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        let Some(r) = self.spec.render else {
            return Ok(None);
        };
        let mut rgb = vec![0u8; r.width * r.height * 3];
        let _in_call = self.plugin.enter(Call::Render);
        // SAFETY: `rgb` is valid for its length; the pool is live.
        let status = unsafe {
            (self.plugin.vtable().render)(self.ptr, env as u32, rgb.as_mut_ptr(), rgb.len())
        };
        self.check("render", status)?;
        Ok(Some(Frame {
            width: r.width,
            height: r.height,
            rgb,
        }))
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        let _in_call = self.plugin.enter(Call::Destroy);
        // SAFETY: the pool is live and destroyed exactly once, here.
        unsafe { (self.plugin.vtable().destroy)(self.ptr) };
    }
}

/// A loaded plugin makes pools of its bridge: what the conformance suite and every consumer
/// of a [`PoolFactory`] need.
#[derive(Debug)]
pub struct PluginPools(pub Arc<Plugin>);

impl PoolFactory for PluginPools {
    type Pool = Pool;

    fn describe(&self) -> &bot_host_sdk::Describe {
        self.0.describe()
    }

    fn origin(&self) -> String {
        self.0.path().display().to_string()
    }

    fn create(&self, config: &serde_json::Value, num_envs: usize) -> Result<Pool, PoolError> {
        Pool::create(&self.0, config, num_envs)
    }
}
