//! `bot-host check`: the conformance suite (`bot-host-conformance`, the same one every bridge
//! crate runs on itself in-process) on a plugin through the C ABI, and `check --scenario`, a
//! Lua scenario validated against a real pool of its bridge.

use std::process::ExitCode;
use std::sync::Arc;

use bot_host_conformance::Settings;
use bot_host_sdk::RawPool;

use crate::cli::CheckArgs;
use crate::lineup::HOST_AGENTS;
use crate::plugin::{LoadError, Plugin, PluginPools, Pool, SearchPath};

pub fn run(search: &SearchPath, args: &CheckArgs) -> anyhow::Result<ExitCode> {
    if let Some(s) = &args.scenario {
        return check_scenario(search, args, s);
    }
    let mut options = serde_json::Map::new();
    for (k, v) in &args.options {
        options.insert(k.clone(), v.clone());
    }
    if let Some(m) = &args.map {
        options.insert("map".into(), m.clone().into());
    }
    let options = serde_json::Value::Object(options);
    let plugins: Vec<Result<Arc<Plugin>, LoadError>> = match &args.plugin {
        Some(p) => vec![Ok(super::load(p, search)?)],
        None => search
            .candidates()
            .into_iter()
            .map(|p| Plugin::load(&p))
            .filter(|r| {
                !matches!(
                    r,
                    Err(LoadError::NoEntry { .. } | LoadError::NotALibrary { .. })
                )
            })
            .collect(),
    };
    let mut ok = true;
    for p in plugins {
        match p {
            Ok(plugin) => {
                let report = check_plugin(&plugin, &options, args.steps);
                print!("{}", report.render());
                ok &= report.passed();
            }
            Err(e) => {
                println!("check: {e}");
                ok = false;
            }
        }
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// `check --scenario S`: load it in the sandbox, run `on_init`, bind it to a real pool of its
/// bridge and run every hook once on a zeroed step.
fn check_scenario(
    search: &SearchPath,
    args: &CheckArgs,
    scenario: &std::path::Path,
) -> anyhow::Result<ExitCode> {
    let path = crate::scenario::resolve(scenario, args.plugin.as_deref())?;
    let mut options = serde_json::Map::new();
    for (k, v) in &args.options {
        options.insert(k.clone(), v.clone());
    }
    let setup = bot_host_scenario::BridgeSetup {
        map: args.map.clone(),
        options,
        opponent: None,
        agent_seat: None,
    };
    let limits = bot_host_scenario::Limits::default();
    let result = bot_host_scenario::validate(&path, limits, setup, |info, setup| {
        let plugin = super::load(args.plugin.as_deref().unwrap_or(&info.bridge), search)
            .map_err(|e| format!("{e:#}"))?;
        let mut opts = serde_json::Value::Object(setup.options.clone());
        if let Some(m) = &setup.map {
            opts["map"] = m.as_str().into();
        }
        let config = serde_json::json!({ "options": opts });
        Pool::create(&plugin, &config, 1)
            .map(|p| p.spec().clone())
            .map_err(|e| e.to_string())
    });
    match result {
        Ok(v) => {
            println!("check scenario {} ({})", v.info.name, path.display());
            println!(
                "  ok   bridge                 {} (api {})",
                v.info.bridge, v.info.api
            );
            println!(
                "  ok   on_init                map {:?}, opponent {:?}, seat {:?}, options {}",
                v.setup.map,
                v.setup.opponent,
                v.setup.agent_seat,
                serde_json::Value::Object(v.setup.options.clone())
            );
            println!("  ok   hooks                  {}", v.hooks.join(", "));
            println!(
                "  ok   one zeroed step        reward {:?}, cost {:?}, terminated {}, truncated {}",
                v.reward, v.cost, v.terminated, v.truncated
            );
            for line in &v.log {
                println!("       log: {line}");
            }
            println!("  passed");
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            println!(
                "check scenario {}
  FAIL {e}
  FAILED",
                path.display()
            );
            Ok(ExitCode::FAILURE)
        }
    }
}

/// Run the conformance suite on `plugin` through the C ABI, with bridge `options`.
pub fn check_plugin(
    plugin: &Arc<Plugin>,
    options: &serde_json::Value,
    steps: u64,
) -> bot_host_conformance::Report {
    let settings = Settings {
        options: options.clone(),
        steps,
        envs: 4,
        host_agents: HOST_AGENTS.iter().map(|s| (*s).to_owned()).collect(),
        max_envs: None,
    };
    bot_host_conformance::check(&PluginPools(Arc::clone(plugin)), &settings)
}
