//! Compile the vendored s2client-proto schema (proto/, MIT, Blizzard) with prost-build, parsing
//! the .proto files with protox so that no `protoc` binary is needed.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = [
        "common", "data", "debug", "error", "query", "raw", "sc2api", "score", "spatial", "ui",
    ]
    .map(|f| format!("proto/s2clientprotocol/{f}.proto"));
    for f in &files {
        println!("cargo:rerun-if-changed={f}");
    }
    let fds = protox::compile(&files, ["proto"])?;
    prost_build::Config::new().compile_fds(fds)?;
    Ok(())
}
