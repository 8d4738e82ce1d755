//! The same link arguments as the bodies' own tests (see `../build.rs`): libtorch, and the
//! bridges' duplicate plugin entry points allowed.

include!("../../../agents/nn/libtorch_link.rs");

fn main() {
    emit_libtorch_link_args();
    println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
}
