//! The end-to-end test binaries link the host library, hence tch: give them the same link
//! arguments as `bot-host` (see `agents/nn/libtorch_link.rs`).

include!("../agents/nn/libtorch_link.rs");

fn main() {
    emit_libtorch_link_args();
}
