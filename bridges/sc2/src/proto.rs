//! The SC2 API messages (package `SC2APIProtocol`), generated at build time by prost from the
//! vendored s2client-proto schema in `proto/` (docs/sc2.md §1.2).

#![allow(
    clippy::all,
    missing_docs,
    missing_debug_implementations,
    rust_2018_idioms
)]

include!(concat!(env!("OUT_DIR"), "/sc2api_protocol.rs"));
