//! Link libtorch so that its CUDA half survives `--as-needed`, give this crate's own test
//! binaries an rpath to it, and record the libtorch version for `bot-host list`.

fn main() {
    // torch-sys (links = "tch") exports the folder it linked against.
    let lib = std::env::var("DEP_TCH_LIBTORCH_LIB").unwrap_or_default();
    if !lib.is_empty() {
        println!("cargo:rustc-link-arg=-Wl,-rpath={lib}");
        println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
        println!("cargo:rustc-link-arg=-ltorch");
    }
    // PyPI wheels and the official zips both ship a version file one level up.
    let root = std::path::Path::new(&lib).parent();
    let version = root
        .and_then(|r| {
            std::fs::read_to_string(r.join("version.py"))
                .ok()
                .and_then(|s| {
                    s.lines()
                        .find_map(|l| l.strip_prefix("__version__ = "))
                        .map(|v| v.trim_matches(|c| c == '\'' || c == '"').to_owned())
                })
                .or_else(|| std::fs::read_to_string(r.join("build-version")).ok())
        })
        .unwrap_or_else(|| "unknown".to_owned());
    println!(
        "cargo:rustc-env=BOT_HOST_LIBTORCH_VERSION={}",
        version.trim()
    );
    println!("cargo:rustc-env=BOT_HOST_LIBTORCH_LIB={lib}");
    println!("cargo:rerun-if-env-changed=LIBTORCH");
}
