//! What the ABI benchmarks share: where the release plugin is, and one seeded random legal
//! decision per row.

use std::path::PathBuf;

use bot_host_policy::random::sample_legal;
use bot_host_sdk::Rng;

/// The release build of the Deep Line Wars plugin (`cargo build --release -p linewars`).
#[allow(dead_code)]
pub fn linewars_plugin() -> PathBuf {
    release_plugin("linewars")
}

/// The release build of plugin `name` (`cargo build --release -p NAME`).
pub fn release_plugin(name: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    target.join("release").join(format!("lib{name}.so"))
}

/// Pick a random legal action for every one of `rows` rows from the current mask.
pub fn choose(mask: &[u8], nvec: &[u32], rows: usize, rng: &mut Rng, actions: &mut [i32]) {
    let m = mask.len() / rows;
    let a = actions.len() / rows;
    for r in 0..rows {
        sample_legal(
            nvec,
            &mask[r * m..(r + 1) * m],
            rng,
            &mut actions[r * a..(r + 1) * a],
        );
    }
}
