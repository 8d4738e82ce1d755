//! `bot-host list`: plugins, agents, the torch backend.

use std::process::ExitCode;

use bot_host_abi::ABI_VERSION;
use bot_host_nn::Backend;

use crate::lineup::HOST_AGENTS;
use crate::plugin::{LoadError, Plugin, SearchPath};

pub fn run(search: &SearchPath) -> anyhow::Result<ExitCode> {
    let mut good = Vec::new();
    let mut bad = Vec::new();
    let mut skipped = 0;
    for path in search.candidates() {
        match Plugin::load(&path) {
            Ok(p) => good.push(p),
            // Other shared libraries that happen to sit in a plugin folder.
            Err(LoadError::NoEntry { .. } | LoadError::NotALibrary { .. }) => skipped += 1,
            Err(e) => bad.push(e),
        }
    }
    println!("plugins (host ABI {ABI_VERSION}):");
    println!("  {:<12} {:<9} {:<4} path", "name", "version", "abi");
    for p in &good {
        let d = p.describe();
        println!(
            "  {:<12} {:<9} {:<4} {}",
            d.name,
            d.version,
            ABI_VERSION,
            p.path().display()
        );
        println!("      bots: {}; best: {}", d.bots.join(", "), d.best);
        if !d.maps.is_empty() {
            println!("      maps: {}", d.maps.join(", "));
        }
    }
    if good.is_empty() {
        println!("  (none)");
    }
    for e in &bad {
        println!("  not usable: {e}");
    }
    if skipped > 0 {
        println!("  ({skipped} other libraries in the search path are not bridges)");
    }
    println!("searched:");
    for d in &search.dirs {
        println!("  {}", d.display());
    }
    println!("agents (host): {}, best", HOST_AGENTS.join(", "));
    let b = Backend::probe();
    println!(
        "torch: libtorch {} (tch 0.26), device {} (CUDA linked: {}, GPUs: {}, cuDNN: {}), {} threads",
        b.libtorch,
        b.device_name(),
        yes(b.cuda_linked),
        b.cuda_devices,
        yes(b.cudnn),
        b.threads
    );
    let scenarios = crate::scenario::shipped();
    if scenarios.is_empty() {
        println!("scenarios: none found (looked in ./scenarios and $BOT_HOST_SCENARIO_PATH)");
    } else {
        println!("scenarios (--scenario NAME or a path):");
        for (bridge, names) in scenarios {
            println!("  {bridge}: {}", names.join(", "));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}
