//! Link libtorch into `bot-host` so that CUDA really links on GPU machines and the binary
//! finds libtorch without LD_LIBRARY_PATH (see `agents/nn/libtorch_link.rs`).

include!("../agents/nn/libtorch_link.rs");

fn main() {
    emit_libtorch_link_args();
}
