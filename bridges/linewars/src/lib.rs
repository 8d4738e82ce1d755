//! The Deep Line Wars bridge: a native Rust engine of the CAIR game (2017 paper era and the
//! later HEAD rules, docs/games.md section 2), its hand-coded expert, and the thin `Bridge` adapter
//! that serves it to bot-host.
//!
//! The crate owns the rules ([`engine`]), the built-in bots ([`bots`]) and the mapping of the
//! game onto the host's observation/action contract ([`bridge`]). The engine is plain Rust with
//! no SDK types, so benchmarks and tools can drive it directly. The crate must never panic on
//! input from outside (options, map files, actions), never allocate or build JSON per step, and
//! never depend on anything but a seed for its randomness: the same seed gives the same game at
//! any batch size or thread count. Where the original has a bug, the intended rule is the
//! default and the original behaviour sits behind a named `compat_*` option.

pub mod bots;
pub mod bridge;
pub mod engine;
pub mod sampling;
pub mod workloads;

pub use bridge::LineWars;
pub use sampling::{random_actions, random_legal_actions};

bot_host_sdk::export_bridge!(LineWars);
