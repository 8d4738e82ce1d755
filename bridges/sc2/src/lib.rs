//! The `sc2` bridge: StarCraft II for bot-host through Blizzard's SC2 API (protobuf messages
//! over a websocket). It owns finding and launching the game (or attaching to a running one,
//! or to an AI Arena ladder proxy), the request/response client with its timeouts, the game
//! lifecycle, and the PySC2-style observation/action adapter with the mini-game baselines.
//!
//! It must never hang or panic on a bad server: every request has a timeout and every failure
//! is a `BridgeError` naming the server and the request. In ladder mode it must never launch
//! the game, send `create_game`, or send anything but `ping`/`join_game` before joining.
//! The protocol schema is compiled from the vendored s2client-proto files (proto/, MIT).

pub mod actions;
pub mod bots;
pub mod bridge;
pub mod client;
pub mod game;
pub mod launch;
pub mod maps;
pub mod observation;
pub mod proto;
pub mod settings;

pub use bridge::Sc2;

bot_host_sdk::export_bridge!(Sc2);
