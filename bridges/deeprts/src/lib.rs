//! `deeprts`: a native re-implementation of the Deep RTS engine (docs/games.md §1) and its scenarios
//! (gold collect, lava maze, one versus one) as a bot-host bridge plugin.
//!
//! The crate owns the engine ([`engine`], plain Rust, callable directly by benchmarks and
//! tests), our own maps (embedded from `scenarios/deeprts/maps`), the observation and mask
//! encoding, the built-in `random` and `rules` bots, and the thin [`bridge::DeepRts`] adapter to
//! the SDK's `Bridge` trait. It must never link the host, tch or Lua, never allocate or touch
//! JSON on the step path, never read the clock or global state (same seed, same trajectory),
//! and never panic on any input: illegal actions are no-ops and bad maps or options are errors
//! that name what is wrong.

pub mod bots;
pub mod bridge;
pub mod engine;
pub mod lockstep;
pub mod observation;
pub mod options;
pub mod scenario;

pub use bridge::DeepRts;
pub use engine::{Action, ActionSet, Game, GameConfig, Map};

bot_host_sdk::export_bridge!(DeepRts);
