//! The conformance suite every bridge passes: this project's `check_env`, `api_test` and
//! `seed_test`, as a library generic over a [`PoolFactory`].
//!
//! `bot-host check --plugin P` runs it on a plugin through the C ABI; every bridge crate runs
//! it on itself in-process (`Direct::<MyBridge>::new()`) in its own tests, so a bridge is held
//! to the same contract both ways. It checks the description, the spec, observation bounds and
//! mask legality over random play, identical trajectories for the same seeds (in a second pool,
//! one env at a time, over two threads), that a finished episode cannot be stepped and that an
//! out-of-range action is refused (the pool carrying on after both), render, info, every
//! built-in bot (as an opponent and as a host slot's stand-in, reporting legal actions it
//! played), and create/destroy cycles.
//!
//! It must never depend on a particular bridge, an agent crate or the host.

mod trajectory;

use bot_host_env::{EpisodeCounter, Episodes, PoolEnv, VecEnv};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{ACTION_DELEGATE, PlayerSlot, PoolFactory, RawPool};

use trajectory::{Digests, random_actions, run};

/// The result of one check: a detail line, or what is wrong.
pub type Outcome = Result<String, String>;

/// What the suite checks and how hard.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Bridge options every pool is created with.
    pub options: serde_json::Value,
    /// Vector steps of random play per trajectory.
    pub steps: u64,
    /// Envs of the main pool (episodes per determinism check).
    pub envs: usize,
    /// Agents the host provides besides the bridge's bots (`best` may name one).
    pub host_agents: Vec<String>,
    /// The most envs one pool of this bridge can hold (an SC2 server takes one client), if
    /// the bridge has such a limit; checks that need more envs say they were skipped.
    pub max_envs: Option<usize>,
}

impl Settings {
    /// `want` envs, or the bridge's limit.
    fn envs(&self, want: usize) -> usize {
        self.max_envs.map_or(want, |m| want.min(m.max(1)))
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            options: serde_json::json!({}),
            steps: 200,
            envs: 4,
            host_agents: vec!["random".into(), "uniform".into()],
            max_envs: None,
        }
    }
}

/// The result of every check on one bridge.
#[derive(Debug)]
pub struct Report {
    pub bridge: String,
    pub items: Vec<(&'static str, Outcome)>,
}

impl Report {
    pub fn passed(&self) -> bool {
        self.items.iter().all(|(_, r)| r.is_ok())
    }

    /// The failed checks, one line each.
    pub fn failures(&self) -> Vec<String> {
        self.items
            .iter()
            .filter_map(|(n, r)| r.as_ref().err().map(|e| format!("{n}: {e}")))
            .collect()
    }

    pub fn render(&self) -> String {
        let mut s = format!("check {}\n", self.bridge);
        for (name, r) in &self.items {
            match r {
                Ok(detail) => s.push_str(&format!("  ok   {name:<22} {detail}\n")),
                Err(e) => s.push_str(&format!("  FAIL {name:<22} {e}\n")),
            }
        }
        s.push_str(if self.passed() {
            "  passed\n"
        } else {
            "  FAILED\n"
        });
        s
    }

    /// Panic with every failure (for a bridge's own `#[test]`).
    pub fn assert_passed(&self) {
        assert!(self.passed(), "{}", self.render());
    }
}

/// Run every check on the bridge `factory` makes.
pub fn check<F: PoolFactory>(factory: &F, settings: &Settings) -> Report {
    let mut items: Vec<(&'static str, Outcome)> = Vec::new();
    let bridge = factory.origin();
    items.push(("describe", check_describe(factory, settings)));
    let defaults = match default_players(factory, &settings.options) {
        Ok(p) => p,
        Err(e) => {
            items.push(("create", Err(e)));
            return Report { bridge, items };
        }
    };
    // Every slot the host may drive is driven by the host; outside-world slots stay outside.
    let lineup: Vec<&str> = defaults
        .iter()
        .map(|p| match p.driver {
            SlotDriver::External => "external",
            _ => "host",
        })
        .collect();
    let players = lineup.iter().filter(|&&d| d == "host").count();
    let all_host = config(&lineup, &[], &settings.options);
    let envs = settings.envs(settings.envs.max(2));
    let pool = match factory.create(&all_host, envs) {
        Ok(p) => p,
        Err(e) => {
            items.push(("create", Err(e.to_string())));
            return Report { bridge, items };
        }
    };
    items.push(("create", Ok(format!("{envs} envs, {players} host slot(s)"))));
    items.push(("spec", check_spec(pool.spec(), players)));
    let first = run_episodes(pool, 0..envs, settings.steps, true);
    let (base, pool) = match first {
        Ok((t, pool)) => {
            items.push((
                "trajectory",
                Ok(format!(
                    "{} steps over {envs} envs, {} episodes ended, observations in bounds, masks legal",
                    t.steps, t.ended
                )),
            ));
            (Some(t), Some(pool))
        }
        Err(e) => {
            items.push(("trajectory", Err(e)));
            (None, None)
        }
    };
    if let Some(base) = &base {
        items.push((
            "same seed, two pools",
            same_in_new_pool(factory, &all_host, envs, settings.steps, base),
        ));
        items.push((
            "same seed, batch 1",
            same_alone(factory, &all_host, envs, settings.steps, base),
        ));
        items.push((
            "same seed, 2 threads",
            if envs < 2 {
                Ok("skipped: a pool of this bridge holds one env".into())
            } else {
                same_threaded(factory, &all_host, envs, settings.steps, base)
            },
        ));
    }
    if let Some(mut pool) = pool {
        let done_env = base.as_ref().and_then(|t| t.done_env);
        items.push((
            "step after done",
            check_step_after_done(&mut pool, done_env),
        ));
        items.push(("out-of-range action", check_bad_action(&mut pool)));
        items.push(("render", check_render(&mut pool)));
        items.push((
            "info",
            pool.info()
                .map(|v| format!("{} bytes of JSON", v.to_string().len()))
                .map_err(|e| e.to_string()),
        ));
    }
    items.push(("built-in bots", check_bots(factory, &defaults, settings)));
    items.push((
        "stand-in bots",
        check_stand_ins(factory, &defaults, settings),
    ));
    items.push((
        "create/destroy",
        check_create_destroy(factory, &all_host, settings),
    ));
    Report { bridge, items }
}

/// A bridge config: line-up, stand-ins (may be empty) and options; the pool never resets
/// itself (the `PoolEnv` does).
fn config(
    players: &[&str],
    stand_ins: &[Option<&str>],
    options: &serde_json::Value,
) -> serde_json::Value {
    let mut c = serde_json::json!({ "players": players, "auto_reset": false, "options": options });
    if !stand_ins.is_empty() {
        c["stand_ins"] = serde_json::json!(stand_ins);
    }
    c
}

/// The player slots of the bridge's default line-up (probed with a one-env pool).
pub fn default_players<F: PoolFactory>(
    factory: &F,
    options: &serde_json::Value,
) -> Result<Vec<PlayerSlot>, String> {
    let pool = factory
        .create(&serde_json::json!({ "options": options }), 1)
        .map_err(|e| e.to_string())?;
    Ok(pool.spec().players.clone())
}

fn check_describe<F: PoolFactory>(factory: &F, settings: &Settings) -> Outcome {
    let d = factory.describe();
    if d.name.is_empty() || d.version.is_empty() {
        return Err("describe has an empty name or version".into());
    }
    if !d.bots.contains(&d.best) && !settings.host_agents.contains(&d.best) {
        return Err(format!(
            "best agent `{}` is neither a bot of the bridge nor a host agent",
            d.best
        ));
    }
    let names: Vec<&str> = d.options.iter().map(|o| o.name.as_str()).collect();
    if let Some(dup) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(format!("option `{}` is described twice", dup.1));
    }
    Ok(format!(
        "{} {}, bots [{}], best {}, {} options",
        d.name,
        d.version,
        d.bots.join(", "),
        d.best,
        d.options.len()
    ))
}

fn check_spec(spec: &bot_host_sdk::EnvSpec, players: usize) -> Outcome {
    spec.validate()?;
    if spec.host_slots() != players {
        return Err(format!(
            "{} host slots for {players} host players",
            spec.host_slots()
        ));
    }
    if spec.max_events_per_step == 0 {
        return Err("no room for events (max_events_per_step is 0)".into());
    }
    let (p, v, a) = (&spec.planes, &spec.vector, &spec.action);
    Ok(format!(
        "planes {}x{}x{} {:?}, vector {}, action {:?} nvec {:?}",
        p.channels,
        p.height,
        p.width,
        p.dtype,
        v.len(),
        a.layout,
        a.nvec
    ))
}

/// Episodes `range` of the suite's seed, one per env of `pool`, under random play.
fn run_episodes<P: RawPool>(
    pool: P,
    range: std::ops::Range<usize>,
    steps: u64,
    validate: bool,
) -> Result<(Digests, P), String> {
    let mut env = PoolEnv::over(pool);
    let plan = Episodes::Numbered(EpisodeCounter::range(SEED, range));
    let t = run(&mut env, plan, steps, validate)?;
    Ok((t, env.into_pool()))
}

/// The seed of the suite's episodes.
const SEED: u64 = 0xC4EC;

fn compare(what: &str, got: &Digests, want: &Digests) -> Outcome {
    match got
        .by_episode
        .iter()
        .zip(&want.by_episode)
        .position(|(a, b)| a != b)
    {
        None if got.by_episode.len() == want.by_episode.len() => {
            let n = got.by_episode.len();
            Ok(format!(
                "{n} identical {}",
                if n == 1 { "trajectory" } else { "trajectories" }
            ))
        }
        None => Err(format!(
            "{} episodes {what}, {} in the first pool",
            got.by_episode.len(),
            want.by_episode.len()
        )),
        Some(i) => Err(format!("episode {i}: trajectory differs {what}")),
    }
}

fn same_in_new_pool<F: PoolFactory>(
    factory: &F,
    config: &serde_json::Value,
    envs: usize,
    steps: u64,
    base: &Digests,
) -> Outcome {
    let pool = factory.create(config, envs).map_err(|e| e.to_string())?;
    let (t, _) = run_episodes(pool, 0..envs, steps, false)?;
    compare("in a second pool", &t, base)
}

fn same_alone<F: PoolFactory>(
    factory: &F,
    config: &serde_json::Value,
    envs: usize,
    steps: u64,
    base: &Digests,
) -> Outcome {
    let mut got = Digests::default();
    for i in 0..envs {
        let pool = factory.create(config, 1).map_err(|e| e.to_string())?;
        let (t, _) = run_episodes(pool, i..i + 1, steps, false)?;
        got.by_episode.extend(t.by_episode);
    }
    compare("when run alone in a one-env pool", &got, base)
}

fn same_threaded<F: PoolFactory>(
    factory: &F,
    config: &serde_json::Value,
    envs: usize,
    steps: u64,
    base: &Digests,
) -> Outcome {
    let half = envs.div_ceil(2);
    let ranges = [0..half, half..envs];
    let got: Result<Vec<Digests>, String> = std::thread::scope(|scope| {
        let handles: Vec<_> = ranges
            .iter()
            .cloned()
            .map(|r| {
                scope.spawn(move || {
                    let pool = factory.create(config, r.len()).map_err(|e| e.to_string())?;
                    run_episodes(pool, r, steps, false).map(|(t, _)| t)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().map_err(|_| "worker panicked".to_string())?)
            .collect()
    });
    let mut all = Digests::default();
    for t in got? {
        all.by_episode.extend(t.by_episode);
    }
    compare("when split over two threads", &all, base)
}

fn check_step_after_done<P: RawPool>(pool: &mut P, done_env: Option<usize>) -> Outcome {
    let Some(env) = done_env else {
        return Ok("skipped: no episode ended within the step budget (raise --steps)".into());
    };
    // The pool still holds env's finished episode from the trajectory check (it went idle).
    let e = env as u32;
    let legal = random_actions(pool, 1);
    match pool.step(&[e], &legal) {
        Ok(()) => {
            return Err(format!(
                "env {env}: stepping a finished episode was accepted"
            ));
        }
        Err(err) if err.is_panic() => return Err(format!("bridge panicked: {err}")),
        Err(_) => {}
    }
    pool.reset(&[e], &[7])
        .map_err(|err| format!("reset after the refusal failed: {err}"))?;
    let legal = random_actions(pool, 2);
    pool.step(&[e], &legal)
        .map_err(|err| format!("step after reset failed: {err}"))?;
    Ok("refused with an error; the pool carried on after reset".into())
}

fn check_bad_action<P: RawPool>(pool: &mut P) -> Outcome {
    let ids: Vec<u32> = (0..pool.num_envs() as u32).collect();
    let seeds: Vec<u64> = ids.iter().map(|&i| u64::from(i) + 11).collect();
    pool.reset(&ids, &seeds).map_err(|e| e.to_string())?;
    let mut actions = random_actions(pool, 3);
    let too_big = pool.spec().action.nvec[0] as i32;
    actions[0] = too_big;
    match pool.step(&[0], &actions) {
        Ok(()) => {
            return Err(format!(
                "action value {too_big} (outside 0..{too_big}) was accepted"
            ));
        }
        Err(e) if e.is_panic() => return Err(format!("bridge panicked: {e}")),
        Err(_) => {}
    }
    // Delegating without a stand-in is refused too.
    actions[0] = ACTION_DELEGATE;
    if pool.step(&[0], &actions).is_ok() {
        return Err("a delegated row was accepted from a slot without a stand-in bot".into());
    }
    let actions = random_actions(pool, 4);
    pool.step(&[0], &actions)
        .map_err(|e| format!("the pool did not carry on: {e}"))?;
    Ok("refused with an error (also a delegation without a stand-in); the pool carried on".into())
}

fn check_render<P: RawPool>(pool: &mut P) -> Outcome {
    match pool.render(0) {
        Ok(None) => Ok("not offered".into()),
        Ok(Some(f)) => {
            if f.rgb.len() != f.width * f.height * 3 {
                Err(format!("{f} has {} bytes", f.rgb.len()))
            } else if f.rgb.iter().all(|&b| b == f.rgb[0]) {
                Err(format!("{f} is a single colour"))
            } else {
                Ok(f.to_string())
            }
        }
        Err(e) => Err(e.to_string()),
    }
}

/// The bridge's bots (names a line-up may use).
fn bots<F: PoolFactory>(factory: &F) -> Vec<String> {
    factory
        .describe()
        .bots
        .iter()
        .filter(|b| !matches!(b.as_str(), "external" | "host"))
        .cloned()
        .collect()
}

/// Each built-in bot drives a slot in a short game: against a host slot where the game has a
/// second slot the host may drive, else alone (against the outside world). Whatever it played
/// must come back in `taken` as legal values.
fn check_bots<F: PoolFactory>(
    factory: &F,
    defaults: &[PlayerSlot],
    settings: &Settings,
) -> Outcome {
    let bots = bots(factory);
    if bots.is_empty() {
        return Ok("none".into());
    }
    let ours: Vec<usize> = (0..defaults.len())
        .filter(|&i| defaults[i].driver != SlotDriver::External)
        .collect();
    if ours.len() < 2 {
        return Ok("skipped: the game has one slot the host may drive (see stand-in bots)".into());
    }
    for bot in &bots {
        let lineup: Vec<&str> = (0..defaults.len())
            .map(|i| match ours.iter().position(|&o| o == i) {
                None => "external",
                Some(0) => "host",
                Some(_) => bot.as_str(),
            })
            .collect();
        let c = config(&lineup, &[], &settings.options);
        let n = settings.envs(2);
        let pool = factory.create(&c, n).map_err(|e| format!("{bot}: {e}"))?;
        let (t, _) =
            run_episodes(pool, 0..n, settings.steps, true).map_err(|e| format!("{bot}: {e}"))?;
        if let Some(e) = t.bad_taken {
            return Err(format!("{bot}: {e}"));
        }
    }
    Ok(format!(
        "{} played against a host slot and reported legal actions",
        bots.join(", ")
    ))
}

/// Each built-in bot stands in for the first host slot, which delegates every decision: the
/// bot's choices come back in `taken`.
fn check_stand_ins<F: PoolFactory>(
    factory: &F,
    defaults: &[PlayerSlot],
    settings: &Settings,
) -> Outcome {
    let bots = bots(factory);
    let Some(first) = defaults
        .iter()
        .position(|p| p.driver != SlotDriver::External)
    else {
        return Ok("skipped: no slot the host may drive".into());
    };
    if bots.is_empty() {
        return Ok("none".into());
    }
    let lineup: Vec<&str> = defaults
        .iter()
        .map(|p| match p.driver {
            SlotDriver::External => "external",
            _ => "host",
        })
        .collect();
    for bot in &bots {
        let stand_ins: Vec<Option<&str>> = (0..defaults.len())
            .map(|i| (i == first).then_some(bot.as_str()))
            .collect();
        let c = config(&lineup, &stand_ins, &settings.options);
        let n = settings.envs(2);
        let pool = factory.create(&c, n).map_err(|e| format!("{bot}: {e}"))?;
        let mut env = PoolEnv::over(pool);
        let plan = Episodes::Numbered(EpisodeCounter::range(SEED, 0..n));
        trajectory::run_delegating(&mut env, plan, settings.steps, 0)
            .map_err(|e| format!("{bot}: {e}"))?;
        let _ = env.rows();
    }
    Ok(format!(
        "{} stood in for slot {first} and reported what they played",
        bots.join(", ")
    ))
}

fn check_create_destroy<F: PoolFactory>(
    factory: &F,
    config: &serde_json::Value,
    settings: &Settings,
) -> Outcome {
    for i in 0..16 {
        let pool = factory
            .create(config, settings.envs(1 + i % 4))
            .map_err(|e| format!("cycle {i}: {e}"))?;
        drop(pool);
    }
    Ok("16 pools created and destroyed".into())
}
