//! `play` and `serve` over the one episode loop: worker threads, each with its own
//! [`PoolEnv`] (a plugin pool, behind the scenario's hooks when there is one), claim numbered
//! episodes from one shared [`EpisodeCounter`] until `episodes` are done.
//!
//! Episode `i` always runs from seed `episode_seed(seed, i)` and every agent is reseeded from
//! it, so each episode's result is independent of the thread and env it ran on: the same flags
//! give the same results table at any `--threads`/`--envs`. With `--record`, each worker's
//! plugin pool sits under a [`Recorder`], below the scenario's hooks, and every episode is
//! written as a replay.

use std::sync::Arc;

use bot_host_env::{EpisodeCounter, EpisodeRow, Episodes, PoolEnv, VecEnv};
use bot_host_policy::play_plan;
use indicatif::ProgressBar;

use bot_host_replay::{Recorder, RecordingMeta};
use bot_host_scenario::{BridgeSetup, Scenario};

use crate::lineup::Lineup;
use crate::plugin::{Plugin, Pool};
use crate::scenario::{ScenarioLimits, ScenarioPool, configure};

/// What to play.
#[derive(Debug, Clone)]
pub struct PlaySetup {
    pub plugin: Arc<Plugin>,
    /// Bridge options (`--map`, `--option`).
    pub options: serde_json::Value,
    pub lineup: Lineup,
    pub episodes: usize,
    pub seed: u64,
    /// Environments per worker thread.
    pub envs_per_thread: usize,
    pub threads: usize,
    /// A Lua scenario each worker loads into its own state (the setup `on_init` was given).
    pub scenario: Option<ScenarioSetup>,
    /// `--record DIR`: write every episode as a replay file there.
    pub record: Option<std::path::PathBuf>,
}

/// What a worker needs to load its own copy of a scenario.
#[derive(Debug, Clone)]
pub struct ScenarioSetup {
    pub path: std::path::PathBuf,
    pub limits: ScenarioLimits,
    pub setup: BridgeSetup,
}

impl PlaySetup {
    /// The bridge config: the line-up, the agent's stand-in when a bridge bot plays it, and
    /// the options; the `PoolEnv` resets the envs itself.
    pub fn config(&self) -> serde_json::Value {
        let mut c = serde_json::json!({
            "players": self.lineup.config_players(),
            "auto_reset": false,
            "options": self.options,
        });
        if let Some(stand_ins) = self.lineup.config_stand_ins() {
            c["stand_ins"] = serde_json::json!(stand_ins);
        }
        c
    }
}

/// What `play` returns: the agent's rows, sorted by episode index, and the replay files
/// written (with `record`), sorted.
#[derive(Debug)]
pub struct Played {
    pub rows: Vec<EpisodeRow>,
    pub replays: Vec<std::path::PathBuf>,
}

/// Play `setup.episodes` episodes.
pub fn play(setup: &PlaySetup, progress: &ProgressBar) -> anyhow::Result<Played> {
    let counter = EpisodeCounter::new(setup.seed, setup.episodes);
    let threads = setup.threads.max(1);
    let mut results = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| scope.spawn(|| worker(setup, &counter, progress)))
            .collect();
        let mut all = Vec::with_capacity(setup.episodes.min(4096));
        let mut replays = Vec::new();
        let mut first_error = None;
        for w in workers {
            match w.join().expect("runner worker panicked") {
                Ok((mut r, mut files)) => {
                    all.append(&mut r);
                    replays.append(&mut files);
                }
                Err(e) => {
                    // The others stop at their next claim.
                    counter.stop();
                    first_error.get_or_insert(e);
                }
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(Played { rows: all, replays }),
        }
    })?;
    results.rows.sort_by_key(|r| r.index);
    results.replays.sort();
    Ok(results)
}

/// One thread's env and agents, driven until the counter runs out.
fn worker(
    setup: &PlaySetup,
    counter: &Arc<EpisodeCounter>,
    progress: &ProgressBar,
) -> anyhow::Result<(Vec<EpisodeRow>, Vec<std::path::PathBuf>)> {
    if counter.exhausted() {
        return Ok((Vec::new(), Vec::new()));
    }
    let envs = setup.envs_per_thread.max(1);
    let config = setup.config();
    let pool = Pool::create(&setup.plugin, &config, envs)?;
    let meta = setup.record.as_ref().map(|dir| RecordingMeta {
        dir: dir.clone(),
        bridge: setup.plugin.name().to_owned(),
        bridge_version: setup.plugin.describe().version.clone(),
        config,
        scenario: setup
            .scenario
            .as_ref()
            .map(|s| s.path.display().to_string()),
    });
    let scenario = load_scenario(setup)?;
    let mut env = PoolEnv::over(ScenarioPool::new(Recorder::new(pool, meta), scenario)?);
    let spec = env.spec().clone();
    let slots = spec.host_slots().max(1);
    let agent_row = setup.lineup.agent_host_row();
    let mut agents = setup.lineup.make_agents(&spec)?;
    let mut results = Vec::new();
    let plan = Episodes::Numbered(Arc::clone(counter));
    play_plan(&mut env, &mut agents, plan, |r| {
        if Some(r.row % slots) == agent_row {
            results.push(r.clone());
            progress.inc(1);
        }
    })?;
    let replays = env.into_pool().into_inner().finish()?;
    Ok((results, replays))
}

/// A worker's own scenario state, configured as the main thread's was.
fn load_scenario(setup: &PlaySetup) -> anyhow::Result<Option<Scenario>> {
    let Some(sc) = &setup.scenario else {
        return Ok(None);
    };
    let mut bridge_setup = sc.setup.clone();
    Ok(Some(configure(
        &sc.path,
        sc.limits,
        setup.plugin.name(),
        &mut bridge_setup,
    )?))
}
