// Shared by the build scripts of every crate whose binaries link tch (`include!`d there).
//
// torch-sys (links = "tch") exports DEP_TCH_LIBTORCH_LIB to crates that name it directly.
// Give the binaries an rpath to it (no LD_LIBRARY_PATH needed), and keep libtorch_cuda
// linked: `--as-needed` would silently drop it (tch-rs issues #907, #980), and
// `Device::cuda_if_available()` would then say CPU on a GPU machine.

/// Emit the link arguments; returns the libtorch lib folder, if known.
fn emit_libtorch_link_args() -> Option<String> {
    println!("cargo:rerun-if-env-changed=LIBTORCH");
    let lib = std::env::var("DEP_TCH_LIBTORCH_LIB").ok()?;
    println!("cargo:rustc-link-arg=-Wl,-rpath={lib}");
    println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
    println!("cargo:rustc-link-arg=-ltorch");
    Some(lib)
}
