//! Link libtorch (see `libtorch_link.rs`) and record its version for `bot-host list`.

include!("libtorch_link.rs");

fn main() {
    let lib = emit_libtorch_link_args().unwrap_or_default();
    // PyPI wheels ship `version.py` beside `lib/`; the official zips ship `build-version`.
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
}
