//! `bot-host serve`: one agent against the outside world, game after game.
//!
//! The agent's slot is a host (or bridge) agent; every other slot is `external`: the bridge
//! runs the server the outside engine joins (microRTS: `ai.socket.SocketAI` connects to
//! `--host:--port`). Each `reset` waits for the next game; deadlines and fallback actions are
//! the bridge's (it alone sees the wire), so a slow agent can never make it miss one.

use std::process::ExitCode;
use std::time::Instant;

use anyhow::bail;
use indicatif::ProgressBar;

use crate::cli::ServeArgs;
use crate::lineup::{Lineup, SlotAgent, probe_spec};
use crate::plugin::SearchPath;
use crate::report::table;
use crate::runner::{PlaySetup, play};
use bot_host_env::Summary;

pub fn run(search: &SearchPath, args: &ServeArgs) -> anyhow::Result<ExitCode> {
    if let Some(s) = &args.game.scenario {
        bail!(
            "--scenario {}: scenarios are not applied to served games",
            s.display()
        );
    }
    let plugin = super::load(&args.game.plugin, search)?;
    let mut options = args.game.options_json();
    options["serve"] = serde_json::json!({ "host": args.host, "port": args.port });
    let spec = probe_spec(&plugin, &options)?;
    let mut lineup = Lineup::new(&plugin, &spec, &args.agent, None, 0)?;
    lineup.greedy = args.greedy;
    for (i, p) in lineup.players.iter_mut().enumerate() {
        if i != lineup.agent_player {
            *p = SlotAgent::External;
        }
    }
    let episodes = args.games.map_or(usize::MAX, |g| g as usize);
    let setup = PlaySetup {
        plugin,
        options,
        lineup,
        episodes,
        seed: 0,
        envs_per_thread: 1,
        threads: 1,
        scenario: None,
        record: None,
    };
    eprintln!(
        "serving `{}` for {} on {}:{}",
        args.agent,
        setup.plugin.name(),
        args.host,
        args.port
    );
    let start = Instant::now();
    let results = play(&setup, &ProgressBar::hidden())?.rows;
    if args.json {
        println!("{}", Summary::of(&results).json_line());
    } else {
        let title = format!(
            "{} served {} games to the outside engine",
            args.agent,
            results.len()
        );
        print!("{}", table(&title, &results, start.elapsed()));
    }
    Ok(ExitCode::SUCCESS)
}
