//! The microRTS bridge: a native microRTS engine (unit type tables v2 and v1, the engine's map
//! XML, durative actions with cell reservations, cancel-both move conflicts, win/draw rules,
//! max cycles, partial observability), the gym-microrts-style GridNet adapter, re-implemented
//! scripted bots, and the socket-protocol server that lets a bot-host agent play inside the
//! real Java engine (`bot-host serve --plugin microrts`).
//!
//! It owns the wire in serve mode and therefore the deadline: a late agent is answered with a
//! safe fallback. It must never send an order for a busy, unknown or enemy unit, never panic on
//! engine input, and never use global state or time in the native engine (same seed, same
//! trajectory). The engine modules (`units`, `map`, `actions`, `state`) do not use the SDK.

pub mod actions;
pub mod bots;
mod bridge;
mod cycle;
pub mod map;
pub mod observation;
pub mod options;
pub mod protocol;
pub mod render;
pub mod serve;
pub mod state;
pub mod units;

pub use bridge::MicroRts;
pub use protocol::{json, xml};

bot_host_sdk::export_bridge!(MicroRts);
