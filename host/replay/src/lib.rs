//! Replays of bot-host games: one file per episode, holding the bridge's name and version, the
//! config and seed it ran from, and every step's actions for every player slot, bots included;
//! written by a [`Recorder`] under any pool, checked by [`resimulate`].
//!
//! A native bridge is a function of its config, seed and the host's actions, so a replay does
//! not store states: re-simulation creates a fresh pool from the recorded config, resets it
//! with the recorded seed, sends the recorded host actions, and requires every slot to play
//! what it played then (the bots' choices are part of the record) and the final observation to
//! hash to the recorded value. A damaged file fails its checksum; a file edited with its
//! checksum fixed fails re-simulation at the first step it changed.
//!
//! This crate owns the file format and both ends of it. It never loads plugins, reads flags or
//! knows a game: it sees a [`RawPool`](bot_host_sdk::RawPool), its spec and buffers. Scenario hooks sit above the
//! recorder and are not re-run: the record keeps the bridge's own rewards and flags, and an
//! episode a scenario cut short ends where it was cut.

mod format;
mod record;
mod verify;

pub use format::{End, FORMAT, FORMAT_VERSION, Head, Replay, ReplayError, obs_hash, spec_hash};
pub use record::{Recorder, RecordingMeta};
pub use verify::{Mismatch, Verified, check_bridge, resimulate, resimulate_with};
