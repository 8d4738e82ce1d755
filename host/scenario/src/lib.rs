//! The sandboxed Lua scenario runtime of bot-host: a scenario file changes a game's map, rules
//! (bridge options, opponent, seat), rewards and safety costs without recompiling anything.
//!
//! This crate owns the scenario API (`scenario.info`, `on_init`, `on_reset`, `on_tick`,
//! `on_event`, `reward`, `cost`, `terminate`, `storage`), the sandbox every scenario runs in
//! (one Lua 5.4 state per [`Scenario`], vendored through mlua), its limits (instructions per
//! hook call, memory per state), the read-only observation views, hot reload and validation.
//! It must never let a script reach the file system, the clock, the process or another
//! scenario's state; never let a script un-end an episode; never build Lua tables or JSON per
//! step; never use `unsafe`; and never know which bridge it serves beyond the `EnvSpec` rows
//! the host hands it.
//!
//! Lua 5.4 (not LuaJIT or Luau): it is the reference Lua that Factorio-style modders know, it
//! has integers (seeds, ids and counts stay exact), its count hook and allocator let the host
//! bound both instructions and memory, and mlua vendors it, so the build needs no system Lua.
//!
//! Modders' documentation: `scenarios/README.md` at the repository root.

mod config;
mod error;
mod hooks;
mod info;
mod limits;
mod random;
mod reload;
mod sandbox;
mod scenario;
mod step;
mod validate;
mod view;

pub use bot_host_sdk::Event;
pub use config::BridgeSetup;
pub use error::{ErrorKind, ScenarioError};
pub use hooks::HOOK_NAMES;
pub use info::{API_VERSION, ScenarioInfo};
pub use limits::{Limits, OnError};
pub use sandbox::{EVENT_KINDS, kind_name};
pub use scenario::Scenario;
pub use validate::{Validation, validate};

/// Observation planes of one env's host slots, in the dtype the spec declares.
#[derive(Debug, Clone, Copy)]
pub enum PlanesRef<'a> {
    U8(&'a [u8]),
    F32(&'a [f32]),
}

/// One env's rows after a bridge step: every host slot's planes and vector (slot-major, as in
/// the host's buffers), the env's events and its step count in the episode.
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a> {
    pub planes: PlanesRef<'a>,
    pub vector: &'a [f32],
    pub events: &'a [Event],
    pub step: u64,
}

/// One env's outputs the scenario may change: per host slot reward and cost (shaping terms
/// are added), and the env's flags (a scenario can set them, never clear them).
#[derive(Debug)]
pub struct StepOutcome<'a> {
    pub reward: &'a mut [f32],
    pub cost: &'a mut [f32],
    pub terminated: &'a mut u8,
    pub truncated: &'a mut u8,
}
