//! `bot-host play`: episodes of agent against opponent, a progress bar, a results table.

use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use bot_host_env::Summary;
use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::PlayArgs;
use crate::lineup::{Lineup, probe_spec};
use crate::plugin::SearchPath;
use crate::report::{csv, table};
use crate::runner::{PlaySetup, play};

pub fn run(search: &SearchPath, args: &PlayArgs) -> anyhow::Result<ExitCode> {
    let plugin = super::load(&args.game.plugin, search)?;
    let applied = super::apply_scenario(&plugin, &args.game, args.opponent.as_ref(), args.seat)?;
    for line in &applied.overridden {
        eprintln!("{line}");
    }
    let (seat, opponent) = (applied.seat, applied.opponent);
    let spec = probe_spec(&plugin, &applied.options)?;
    let mut lineup = Lineup::new(&plugin, &spec, &args.agent, opponent.as_deref(), seat)?;
    lineup.greedy = args.greedy;
    let episodes = args.episodes as usize;
    let threads = args
        .threads
        .map(|t| t as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let envs = (args.envs as usize).min(episodes.div_ceil(threads)).max(1);
    let setup = PlaySetup {
        plugin,
        options: applied.options,
        lineup,
        episodes,
        seed: args.seed,
        envs_per_thread: envs,
        threads: threads.min(episodes),
        scenario: applied.scenario,
        record: args.record.clone(),
    };
    if let Some(dir) = &setup.record {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--record {}: cannot create the folder", dir.display()))?;
    }
    let progress = if args.json {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::new(episodes as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} episodes ({eta})",
            )
            .expect("valid template"),
        );
        bar
    };
    let start = Instant::now();
    let played = play(&setup, &progress)?;
    progress.finish_and_clear();
    let results = played.rows;
    if let Some(dir) = &setup.record {
        eprintln!(
            "recorded {} replays in {} (check one with `bot-host replay FILE`)",
            played.replays.len(),
            dir.display()
        );
    }
    if let Some(path) = &args.csv {
        std::fs::write(path, csv(&results))
            .with_context(|| format!("--csv {}: cannot write", path.display()))?;
    }
    if args.json {
        println!("{}", Summary::of(&results).json_line());
    } else {
        let title = format!(
            "{} · {} (seat {}) vs {} · {} episodes · seed {} · {} threads x {} envs · {}",
            setup.plugin.name(),
            args.agent,
            seat,
            opponent.as_deref().unwrap_or("random"),
            episodes,
            args.seed,
            setup.threads,
            setup.envs_per_thread,
            setup.lineup.describe()
        );
        print!("{}", table(&title, &results, start.elapsed()));
    }
    Ok(ExitCode::SUCCESS)
}
