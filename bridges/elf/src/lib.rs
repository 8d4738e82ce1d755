//! ELF Mini-RTS for bot-host: a native re-implementation of the game, its nine strategic
//! actions, its two rule-based opponents (`AI_SIMPLE`, `AI_HIT_AND_RUN`) and a random player,
//! behind the bot-host plugin contract.
//!
//! The engine ([`game`] and the modules around it) is plain Rust, usable without the SDK's
//! `Bridge` trait; [`bridge`] is the thin adapter. The crate must never allocate or touch JSON
//! per step, never depend on time or global state (same seed, same game), and never panic on
//! outside input (options, map files, actions): those are errors.

pub mod actions;
pub mod bots;
pub mod bridge;
pub mod commands;
pub mod effects;
pub mod fog;
pub mod game;
pub mod geom;
pub mod lockstep;
pub mod map;
pub mod mapfile;
pub mod mapgen;
pub mod matchup;
pub mod observation;
pub mod options;
pub mod orders;
pub mod pathing;
pub mod render;
pub mod units;

pub use bridge::ElfBridge;

bot_host_sdk::export_bridge!(ElfBridge);
