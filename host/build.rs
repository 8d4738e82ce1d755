//! Link libtorch into `bot-host` so that CUDA really links on GPU machines and the binary
//! finds libtorch without LD_LIBRARY_PATH (see `agents/nn/libtorch_link.rs`). Without the
//! `learn` feature there is no libtorch to link.

include!("../agents/nn/libtorch_link.rs");

fn main() {
    if std::env::var_os("CARGO_FEATURE_LEARN").is_some() {
        emit_libtorch_link_args();
    }
}
