//! What a bridge author uses to turn a game engine into a `bot-host` plugin.
//!
//! This crate owns the safe side of the plugin contract: the [`Bridge`] trait (one environment
//! pool, stepped one environment at a time into borrowed output rows), the [`EnvSpec`] a bridge
//! describes itself with, the common [`Config`] the host sends, the event sink, a seeded [`Rng`],
//! and the [`export_bridge!`] macro that builds the C vtable around a `Bridge` with buffer
//! checks and panic catching. A bridge written with it contains no `unsafe`.
//!
//! It must never know about the host, agents, tch or Lua, and it must never allocate per step:
//! the output rows it hands out borrow the host's buffers.

pub mod config;
pub mod direct;
pub mod error;
#[doc(hidden)]
pub mod ffi;
pub mod options;
pub mod out;
mod pool;
pub mod raw;
pub mod rng;
pub mod spec;

pub use bot_host_abi as abi;
pub use bot_host_abi::{ACTION_DELEGATE, ACTION_UNKNOWN, Event, event_kind};
pub use config::{Config, Driver};
pub use direct::{Direct, DirectPool};
pub use error::BridgeError;
pub use options::{Kind, OptionDef, OptionDoc, Options};
pub use out::{EnvOut, EventSink, Planes, SlotOut};
pub use raw::{Batch, Frame, PlanesRef, PoolBuffers, PoolError, PoolFactory, RawPool};
pub use rng::Rng;
pub use serde_json;
pub use spec::{
    ActionLayout, ActionSpec, Describe, Dtype, EnvSpec, PlanesSpec, PlayerSlot, RenderSpec,
    VectorSpec,
};

/// One pool of environments of one game.
///
/// The SDK calls `reset`/`step` once per environment id in a batch, with `out` borrowing that
/// environment's rows of the host's buffers. Before `step` it zeroes the env's rewards, costs,
/// flags and event count, and checks every action against the spec's `nvec`; the bridge fills
/// the observation and mask of every host slot on every call.
pub trait Bridge: Send + Sized + 'static {
    /// Static description: name, version, built-in bots, options. Called before any pool exists.
    fn describe() -> Describe;

    /// Build a pool of `num_envs` environments. Each must be reset before its first step.
    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError>;

    /// The shape of observations and actions of this pool; fixed for the pool's lifetime.
    fn spec(&self) -> &EnvSpec;

    /// Start a new episode in `env` from `seed`, writing the first observation and mask.
    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError>;

    /// Apply one decision per host slot (`actions` holds `host_slots * action_len` values) and
    /// advance `env` by one environment step. A row whose first value is
    /// [`ACTION_DELEGATE`] is played by the slot's stand-in bot (`Config::stand_in`). The
    /// bridge reports what each of its bots played with [`EnvOut::taken`].
    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError>;

    /// Slow-path statistics as JSON.
    fn info(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// Draw env `env` as RGB (`height*width*3` bytes, as the spec's `render` says).
    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let _ = (env, rgb);
        Err(BridgeError::new("this bridge does not render"))
    }
}

/// Export `$ty: Bridge` as this library's plugin entry point.
///
/// ```ignore
/// bot_host_sdk::export_bridge!(MyGame);
/// ```
#[macro_export]
macro_rules! export_bridge {
    ($ty:ty) => {
        /// The plugin entry point: returns this library's static vtable.
        #[unsafe(no_mangle)]
        pub extern "C" fn bot_host_bridge_v1() -> *const $crate::abi::BridgeVTable {
            static VTABLE: $crate::abi::BridgeVTable = $crate::ffi::vtable::<$ty>();
            &VTABLE
        }
    };
}
