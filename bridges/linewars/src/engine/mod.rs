//! The Deep Line Wars engine: plain Rust, no SDK types, usable on its own (benchmarks and
//! other tools drive [`Game`] directly).

pub mod actions;
pub mod combat;
pub mod commands;
pub mod economy;
pub mod events;
pub mod game;
pub mod map;
pub mod observation;
pub mod render;
pub mod rng;
pub mod rules;
pub mod units;

pub use actions::ActionSet;
pub use combat::Tower;
pub use commands::{ActionResult, Command};
pub use economy::Purchase;
pub use events::{EventKind, EventLog, GameEvent};
pub use game::{Game, GameConfig, Outcome, Player};
pub use map::{MapError, MapSize};
pub use rules::{Compat, RuleSet, Rules};
pub use units::Unit;
