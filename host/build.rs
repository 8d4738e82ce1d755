//! Link libtorch into the `bot-host` binary so that CUDA really links on GPU machines:
//! `--as-needed` would otherwise drop libtorch_cuda (tch-rs issues #907, #980), and an rpath
//! lets the binary find libtorch without LD_LIBRARY_PATH.

fn main() {
    // torch-sys (links = "tch") exports the folder it linked against.
    if let Ok(lib) = std::env::var("DEP_TCH_LIBTORCH_LIB") {
        println!("cargo:rustc-link-arg=-Wl,-rpath={lib}");
        println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
        println!("cargo:rustc-link-arg=-ltorch");
    }
}
