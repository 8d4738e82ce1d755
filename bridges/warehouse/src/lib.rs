//! The Deep Warehouse bridge: a native Rust engine of CAIR's `deep-warehouse` simulator (taxis
//! on a grid picking up and delivering orders, the learner among Manhattan-heuristic
//! co-agents), the lockstep replay of traces recorded from the Python original, and the thin
//! `Bridge` adapter that serves it to bot-host.
//!
//! The crate owns the rules ([`engine`], plain Rust with no SDK types), the bots that can drive
//! the host's taxi ([`bots`]), the replay ([`lockstep`]) and the mapping onto the host's
//! observation/action contract ([`bridge`]). It must never panic on input from outside
//! (options, map files, traces, actions), never allocate or build JSON per step, and never
//! take randomness from anything but a seed: the same seed gives the same episode at any
//! batch size or thread count. Where the original has a bug, the corrected rule is the default
//! and `compat` brings the original's behaviour back (README table).

pub mod bots;
pub mod bridge;
pub mod engine;
pub mod lockstep;

pub use bridge::Warehouse;

bot_host_sdk::export_bridge!(Warehouse);
