//! `bot-host list`: plugins, agents, the torch backend.

use std::process::ExitCode;

use bot_host_abi::ABI_VERSION;

use crate::cli::ListArgs;
use crate::lineup::{HOST_AGENTS, known};
use crate::plugin::{LoadError, Plugin, SearchPath};

pub fn run(search: &SearchPath, args: &ListArgs) -> anyhow::Result<ExitCode> {
    if let Some(p) = &args.plugin {
        let plugin = super::load(p, search)?;
        print!("{}", plugin_details(&plugin));
        return Ok(ExitCode::SUCCESS);
    }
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
        println!("      agents: {}", known(p));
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
    print_backend();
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

#[cfg(feature = "learn")]
fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// `list --plugin P`: the bridge's description, who provides each agent name, its maps, and
/// its options table (name, type, default, allowed values, what it does).
pub fn plugin_details(plugin: &Plugin) -> String {
    use std::fmt::Write as _;
    let d = plugin.describe();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} {} (ABI {ABI_VERSION}): {}",
        d.name,
        d.version,
        plugin.path().display()
    );
    let _ = writeln!(t, "  agents: {}", known(plugin));
    let _ = writeln!(
        t,
        "          a bare name that is both a bridge bot and a host agent is the bridge's; \
         host:NAME picks the host's"
    );
    if !d.maps.is_empty() {
        let _ = writeln!(t, "  maps: {}", d.maps.join(", "));
    }
    let _ = writeln!(t, "  options (--option KEY=VALUE):");
    if d.options.is_empty() {
        let _ = writeln!(t, "    (none)");
    }
    let width = d.options.iter().map(|o| o.name.len()).max().unwrap_or(0);
    for o in &d.options {
        let default = match &o.default {
            serde_json::Value::Null => "(unset)".to_owned(),
            v => v.to_string(),
        };
        let _ = writeln!(
            t,
            "    {:<width$}  {:<8} default {:<12} {}",
            o.name, o.kind, default, o.allowed
        );
        let _ = writeln!(t, "    {:<width$}  {}", "", o.doc);
    }
    t
}

/// The torch line: libtorch, device, CUDA (with the `learn` feature).
#[cfg(feature = "learn")]
fn print_backend() {
    let b = bot_host_nn::Backend::probe();
    println!(
        "torch: libtorch {} (tch 0.26), device {} (CUDA linked: {}, GPUs: {}, cuDNN: {}), {} threads",
        b.libtorch,
        b.device_name(),
        yes(b.cuda_linked),
        b.cuda_devices,
        yes(b.cudnn),
        b.threads
    );
}

#[cfg(not(feature = "learn"))]
fn print_backend() {
    println!("torch: not built in (the `learn` feature is off): no training, no checkpoints");
}
