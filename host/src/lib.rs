//! The `bot-host` program as a library: the plugin loader and host-side pools, agent line-ups,
//! the runners behind each subcommand, and their reports.
//!
//! It owns every outside input of the process (plugin files, flags) and validates it. It must
//! never link a bridge (bridges are only ever opened through `plugin`), and it must never put
//! JSON or allocation on the per-step path: pools step into buffers allocated once.

pub mod best;
pub mod cli;
pub mod commands;
pub mod frames;
pub mod learned;
pub mod lineup;
pub mod plugin;
pub mod report;
pub mod runner;
pub mod scenario;
pub mod viewer;
