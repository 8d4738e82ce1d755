//! Link arguments for the test and example binaries of this crate:
//! - they link bot-host-nn, hence tch: the same libtorch arguments as `bot-host` (see
//!   `agents/nn/libtorch_link.rs`);
//! - they link several bridge crates at once, and each bridge exports the plugin entry point
//!   `bot_host_bridge_v1` (for its cdylib). Nothing here calls it, so which copy the linker
//!   keeps does not matter: allow the duplicates. Only this test crate links two bridges.

include!("../../agents/nn/libtorch_link.rs");

fn main() {
    emit_libtorch_link_args();
    println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
}
