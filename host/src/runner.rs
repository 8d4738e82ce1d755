//! The vectorised episode runner behind `play`: worker threads, each with its own pool of
//! environments, claim episode indices from a shared counter until `episodes` are done.
//!
//! Episode `i` always runs from seed `episode_seed(seed, i)` and every agent is reseeded from
//! it, so each episode's result is independent of the thread and env it ran on: the same flags
//! give the same results table at any `--threads`/`--envs`.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use bot_host_sdk::event_kind;
use bot_host_sdk::rng::mix_seed;
use indicatif::ProgressBar;

use bot_host_scenario::{BridgeSetup, Scenario};

use crate::lineup::Lineup;
use crate::plugin::{Plugin, Pool};
use crate::scenario::{ScenarioLimits, after_step, configure, drain_log};

/// The seed of episode `index` of a run seeded with `seed`.
pub fn episode_seed(seed: u64, index: usize) -> u64 {
    mix_seed(seed ^ mix_seed(index as u64))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Win,
    Loss,
    Draw,
}

/// One finished episode, from the agent's point of view.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EpisodeResult {
    pub index: usize,
    pub seed: u64,
    /// Sum of the agent's rewards; `None` when a bridge bot drives the agent's slot.
    pub ret: Option<f64>,
    pub cost: Option<f64>,
    pub steps: u64,
    pub outcome: Outcome,
    /// Winner's player slot, if the game named one.
    pub winner: Option<i32>,
}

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
}

/// What a worker needs to load its own copy of a scenario.
#[derive(Debug, Clone)]
pub struct ScenarioSetup {
    pub path: std::path::PathBuf,
    pub limits: ScenarioLimits,
    pub setup: BridgeSetup,
}

impl PlaySetup {
    pub fn config(&self) -> serde_json::Value {
        serde_json::json!({
            "players": self.lineup.config_players(),
            "options": self.options,
        })
    }
}

/// Play `setup.episodes` episodes; results sorted by episode index.
pub fn play(setup: &PlaySetup, progress: &ProgressBar) -> anyhow::Result<Vec<EpisodeResult>> {
    let next = AtomicUsize::new(0);
    let threads = setup.threads.max(1);
    let results = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| scope.spawn(|| worker(setup, &next, progress)))
            .collect();
        let mut all = Vec::with_capacity(setup.episodes.min(4096));
        let mut first_error = None;
        for w in workers {
            match w.join().expect("runner worker panicked") {
                Ok(mut r) => all.append(&mut r),
                Err(e) => {
                    // Stop the others at their next claim.
                    next.store(usize::MAX / 2, Ordering::SeqCst);
                    first_error.get_or_insert(e);
                }
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(all),
        }
    })?;
    let mut results = results;
    results.sort_by_key(|r| r.index);
    Ok(results)
}

/// An episode in progress in one env.
#[derive(Debug, Clone, Copy)]
struct Running {
    index: usize,
    seed: u64,
    ret: f64,
    cost: f64,
    steps: u64,
    winner: Option<i32>,
}

impl Running {
    fn new(index: usize, seed: u64) -> Running {
        Running {
            index,
            seed,
            ret: 0.0,
            cost: 0.0,
            steps: 0,
            winner: None,
        }
    }
}

fn worker(
    setup: &PlaySetup,
    next: &AtomicUsize,
    progress: &ProgressBar,
) -> anyhow::Result<Vec<EpisodeResult>> {
    let claim = || {
        let i = next.fetch_add(1, Ordering::SeqCst);
        (i < setup.episodes).then_some(i)
    };
    let envs = setup.envs_per_thread.max(1);
    let Some(first) = claim() else {
        return Ok(Vec::new());
    };
    let mut pool = Pool::create(&setup.plugin, &setup.config(), envs)?;
    let mut scenario = load_scenario(setup, &pool)?;
    let slots = pool.spec().host_slots();
    let agent_row = setup.lineup.agent_host_row();
    let mut agents = setup.lineup.make_agents(pool.spec())?;
    let mut running: Vec<Option<Running>> = vec![None; envs];
    let mut results = Vec::new();
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let (mut reset_ids, mut reset_seeds) = (Vec::with_capacity(envs), Vec::with_capacity(envs));
    let mut ids: Vec<u32> = Vec::with_capacity(envs);
    let mut rows: Vec<usize> = Vec::with_capacity(envs);

    let mut start = |env: usize, index: usize, ids: &mut Vec<u32>, seeds: &mut Vec<u64>| {
        let seed = episode_seed(setup.seed, index);
        running[env] = Some(Running::new(index, seed));
        ids.push(env as u32);
        seeds.push(seed);
    };
    start(0, first, &mut reset_ids, &mut reset_seeds);
    for env in 1..envs {
        match claim() {
            Some(i) => start(env, i, &mut reset_ids, &mut reset_seeds),
            None => break,
        }
    }

    loop {
        if !reset_ids.is_empty() {
            pool.reset(&reset_ids, &reset_seeds)?;
            for (&env, &seed) in reset_ids.iter().zip(&reset_seeds) {
                for (slot, agent) in agents.iter_mut().enumerate() {
                    agent.reset(env as usize * slots + slot, mix_seed(seed ^ slot as u64));
                }
                if let Some(s) = scenario.as_mut() {
                    s.on_reset(env as usize, seed)?;
                }
            }
            if let Some(s) = scenario.as_mut() {
                hot_reload(s);
            }
            reset_ids.clear();
            reset_seeds.clear();
        }
        ids.clear();
        ids.extend(
            (0..envs)
                .filter(|&e| running[e].is_some())
                .map(|e| e as u32),
        );
        if ids.is_empty() {
            break;
        }
        for (slot, agent) in agents.iter_mut().enumerate() {
            rows.clear();
            rows.extend(ids.iter().map(|&e| e as usize * slots + slot));
            agent.act(&pool.batch(), &rows, &mut actions);
        }
        pool.step(&ids, &actions)?;
        for &e in &ids {
            let env = e as usize;
            let Some(r) = running[env].as_mut() else {
                continue;
            };
            r.steps += 1;
            if let Some(s) = scenario.as_mut() {
                after_step(s, &mut pool, env, r.steps)?;
                drain_log(s);
            }
            let b = &pool.buffers;
            if let Some(row) = agent_row {
                r.ret += f64::from(b.reward[env * slots + row]);
                r.cost += f64::from(b.cost[env * slots + row]);
            }
            if let Some(ev) = b
                .env_events(env)
                .iter()
                .find(|ev| ev.kind == event_kind::GAME_OVER)
            {
                r.winner = Some(ev.player);
            }
            if b.is_done(env) {
                let done = *r;
                results.push(finish(done, setup, agent_row.is_some()));
                progress.inc(1);
                running[env] = None;
                if let Some(i) = claim() {
                    let seed = episode_seed(setup.seed, i);
                    running[env] = Some(Running::new(i, seed));
                    reset_ids.push(e);
                    reset_seeds.push(seed);
                }
            }
        }
    }
    Ok(results)
}

/// A worker's own scenario state, configured as the main thread's was and bound to the pool.
fn load_scenario(setup: &PlaySetup, pool: &Pool) -> anyhow::Result<Option<Scenario>> {
    let Some(sc) = &setup.scenario else {
        return Ok(None);
    };
    let mut bridge_setup = sc.setup.clone();
    let mut s = configure(&sc.path, sc.limits, setup.plugin.name(), &mut bridge_setup)?;
    s.bind(pool.spec(), pool.num_envs())?;
    Ok(Some(s))
}

/// Swap in a changed scenario file if it loads; keep the running one otherwise.
fn hot_reload(s: &mut Scenario) {
    match s.reload_if_changed() {
        Ok(true) => eprintln!("scenario reloaded: {}", s.path().display()),
        Ok(false) => {}
        Err(e) => eprintln!("scenario reload refused, the previous version keeps running: {e}"),
    }
}

fn finish(r: Running, setup: &PlaySetup, host_agent: bool) -> EpisodeResult {
    let me = setup.lineup.agent_player as i32;
    let outcome = match r.winner {
        Some(w) if w == me => Outcome::Win,
        Some(w) if w >= 0 => Outcome::Loss,
        _ => Outcome::Draw,
    };
    EpisodeResult {
        index: r.index,
        seed: r.seed,
        ret: host_agent.then_some(r.ret),
        cost: host_agent.then_some(r.cost),
        steps: r.steps,
        outcome,
        winner: r.winner,
    }
}
