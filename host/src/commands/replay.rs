//! `bot-host replay FILE...`: re-simulate recorded episodes on their bridge and verify them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use bot_host_replay::{Replay, check_bridge, resimulate};

use crate::cli::ReplayArgs;
use crate::plugin::{Pool, SearchPath};

pub fn run(search: &SearchPath, args: &ReplayArgs) -> anyhow::Result<ExitCode> {
    let files = expand(&args.files)?;
    let mut failed = 0usize;
    for file in &files {
        match verify(search, args.plugin.as_deref(), file) {
            Ok(line) => {
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"file": file, "ok": true, "result": line})
                    );
                } else {
                    println!("ok    {}: {line}", file.display());
                }
            }
            Err(e) => {
                failed += 1;
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"file": file, "ok": false, "error": format!("{e:#}")})
                    );
                } else {
                    println!("FAIL  {}: {e:#}", file.display());
                }
            }
        }
    }
    if !args.json {
        println!(
            "{} of {} replays verified",
            files.len() - failed,
            files.len()
        );
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The files named, with folders replaced by the `*.replay` files in them (sorted).
fn expand(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("{}: cannot list the folder", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "replay"))
                .collect();
            if inside.is_empty() {
                anyhow::bail!("{}: no *.replay files in this folder", p.display());
            }
            inside.sort();
            files.append(&mut inside);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

/// Read `file` and make the fresh one-env pool it re-simulates on: its own bridge (or
/// `plugin`), refused when the bridge or its version is not the one that recorded it.
pub fn open(
    search: &SearchPath,
    plugin: Option<&str>,
    file: &Path,
) -> anyhow::Result<(Replay, Pool)> {
    let replay = Replay::read(file)?;
    let plugin = super::load(plugin.unwrap_or(&replay.head.bridge), search)?;
    check_bridge(&replay, plugin.name(), &plugin.describe().version)?;
    let pool = Pool::create(&plugin, &replay.head.config, 1)
        .context("the recorded config is refused by this plugin")?;
    Ok((replay, pool))
}

/// Re-simulate one file; its one-line summary.
fn verify(search: &SearchPath, plugin: Option<&str>, file: &Path) -> anyhow::Result<String> {
    let (replay, mut pool) = open(search, plugin, file)?;
    let v = resimulate(&mut pool, &replay)?;
    let winner = match v.winner {
        Some(-1) => "a draw".to_owned(),
        Some(w) => format!("slot {w} won"),
        None => "no winner".to_owned(),
    };
    Ok(format!(
        "{} {} seed {:#x}, {} steps, {winner}, bridge return {:?}: every slot's actions and the final state match",
        replay.head.bridge, replay.head.bridge_version, replay.head.seed, v.steps, v.bridge_return
    ))
}
