//! `bot-host check`: this project's `check_env`/`api_test`/`seed_test` for a bridge.
//!
//! Spec sanity, observation bounds, mask shape and legality, identical trajectories for the
//! same seeds across two pools, across batch sizes and across threads, stepping after the end,
//! an out-of-range action, render, info, every built-in bot, and create/destroy cycles.

use std::process::ExitCode;
use std::sync::Arc;

use bot_host_policy::{Agent, Random};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{ActionLayout, EnvSpec};

use crate::cli::CheckArgs;
use crate::lineup::{HOST_AGENTS, default_players};
use crate::plugin::{LoadError, Plugin, Pool, SearchPath};
use crate::runner::episode_seed;

type Outcome = Result<String, String>;

/// The result of every check on one plugin.
#[derive(Debug)]
pub struct CheckReport {
    pub plugin: String,
    pub items: Vec<(&'static str, Outcome)>,
}

impl CheckReport {
    pub fn passed(&self) -> bool {
        self.items.iter().all(|(_, r)| r.is_ok())
    }

    pub fn render(&self) -> String {
        let mut s = format!("check {}\n", self.plugin);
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
}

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

/// Run every check on `plugin` with bridge `options`.
pub fn check_plugin(plugin: &Arc<Plugin>, options: &serde_json::Value, steps: u64) -> CheckReport {
    let mut items: Vec<(&'static str, Outcome)> = Vec::new();
    let name = format!("{} ({})", plugin.name(), plugin.path().display());
    items.push(("describe", check_describe(plugin)));
    let defaults = match default_players(plugin, options) {
        Ok(p) => p,
        Err(e) => {
            items.push(("create", Err(format!("{e:#}"))));
            return CheckReport {
                plugin: name,
                items,
            };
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
    let all_host = serde_json::json!({ "players": lineup, "options": options });
    let envs = 4;
    let mut pool = match Pool::create(plugin, &all_host, envs) {
        Ok(p) => p,
        Err(e) => {
            items.push(("create", Err(e.to_string())));
            return CheckReport {
                plugin: name,
                items,
            };
        }
    };
    items.push(("create", Ok(format!("{envs} envs, {players} host slot(s)"))));
    items.push(("spec", check_spec(pool.spec(), players)));
    let seeds: Vec<u64> = (0..envs).map(|i| episode_seed(0xC4EC, i)).collect();
    let first = trajectories(&mut pool, &seeds, steps, true);
    let base = match &first {
        Ok(t) => {
            items.push((
                "trajectory",
                Ok(format!(
                    "{} steps over {envs} envs, {} episodes ended, observations in bounds, masks legal",
                    t.steps, t.ended
                )),
            ));
            Some(t.digests.clone())
        }
        Err(e) => {
            items.push(("trajectory", Err(e.clone())));
            None
        }
    };
    if let Some(base) = &base {
        items.push((
            "same seed, two pools",
            same_in_new_pool(plugin, &all_host, &seeds, steps, base),
        ));
        items.push((
            "same seed, batch 1",
            same_alone(plugin, &all_host, &seeds, steps, base),
        ));
        items.push((
            "same seed, 2 threads",
            same_threaded(plugin, &all_host, &seeds, steps, base),
        ));
    }
    items.push((
        "step after done",
        check_step_after_done(&mut pool, first.as_ref().ok()),
    ));
    items.push(("out-of-range action", check_bad_action(&mut pool)));
    items.push(("render", check_render(&mut pool)));
    items.push((
        "info",
        pool.info()
            .map(|v| format!("{} bytes of JSON", v.to_string().len()))
            .map_err(|e| e.to_string()),
    ));
    items.push((
        "built-in bots",
        check_bots(plugin, &defaults, options, steps),
    ));
    drop(pool);
    items.push(("create/destroy", check_create_destroy(plugin, &all_host)));
    CheckReport {
        plugin: name,
        items,
    }
}

fn check_describe(plugin: &Plugin) -> Outcome {
    let d = plugin.describe();
    if d.name.is_empty() || d.version.is_empty() {
        return Err("describe has an empty name or version".into());
    }
    if !d.bots.contains(&d.best) && !HOST_AGENTS.contains(&d.best.as_str()) {
        return Err(format!(
            "best agent `{}` is neither a bot of the bridge nor a host agent",
            d.best
        ));
    }
    Ok(format!(
        "{} {}, bots [{}], best {}",
        d.name,
        d.version,
        d.bots.join(", "),
        d.best
    ))
}

fn check_spec(spec: &EnvSpec, players: usize) -> Outcome {
    let p = &spec.planes;
    let v = &spec.vector;
    let a = &spec.action;
    let mut problems = Vec::new();
    if p.names.len() != p.channels {
        problems.push(format!(
            "{} plane names for {} channels",
            p.names.len(),
            p.channels
        ));
    }
    if p.low.partial_cmp(&p.high).is_none_or(|o| o.is_gt()) {
        problems.push(format!("plane bounds {}..{}", p.low, p.high));
    }
    if v.low.len() != v.len() || v.high.len() != v.len() {
        problems.push("vector names/low/high lengths differ".into());
    }
    if let Some(i) = (0..v.low.len().min(v.high.len()))
        .find(|&i| v.low[i].partial_cmp(&v.high[i]).is_none_or(|o| o.is_gt()))
    {
        problems.push(format!(
            "vector bound {i} ({}) is {}..{}",
            v.names.get(i).map_or("?", |s| s),
            v.low[i],
            v.high[i]
        ));
    }
    let want_cells = match a.layout {
        ActionLayout::Global => 1,
        ActionLayout::PerCell => p.height * p.width,
    };
    if a.cells != want_cells {
        problems.push(format!(
            "{:?} action has {} cells, expected {want_cells}",
            a.layout, a.cells
        ));
    }
    if !a.names.is_empty() && a.names.len() != a.nvec.len() {
        problems.push("action names do not match nvec".into());
    }
    if spec.host_slots() != players {
        problems.push(format!(
            "{} host slots for {players} host players",
            spec.host_slots()
        ));
    }
    if spec.max_events_per_step == 0 {
        problems.push("no room for events".into());
    }
    if problems.is_empty() {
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
    } else {
        Err(problems.join("; "))
    }
}

/// Per-env digests of one episode each (stopped at its end or after `steps` steps).
#[derive(Debug, Clone)]
struct Trajectories {
    digests: Vec<u64>,
    steps: u64,
    ended: usize,
    /// An env whose episode ended (for the step-after-done check).
    done_env: Option<usize>,
}

fn fnv(h: &mut u64, bytes: &[u8]) {
    for &b in bytes {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x100_0000_01b3);
    }
}

fn digest_env(pool: &Pool, env: usize, h: &mut u64) {
    let spec = pool.spec();
    let s = spec.host_slots();
    let b = &pool.buffers;
    let rows = |len: usize| env * s * len..(env + 1) * s * len;
    let pl = spec.planes.len();
    fnv(
        h,
        &b.planes_u8[rows(pl).start.min(b.planes_u8.len())..rows(pl).end.min(b.planes_u8.len())],
    );
    for x in
        &b.planes_f32[rows(pl).start.min(b.planes_f32.len())..rows(pl).end.min(b.planes_f32.len())]
    {
        fnv(h, &x.to_bits().to_le_bytes());
    }
    for x in &b.vector[rows(spec.vector.len())] {
        fnv(h, &x.to_bits().to_le_bytes());
    }
    fnv(h, &b.mask[rows(spec.action.mask_len())]);
    for x in b.reward[rows(1)].iter().chain(&b.cost[rows(1)]) {
        fnv(h, &x.to_bits().to_le_bytes());
    }
    fnv(h, &[b.terminated[env], b.truncated[env]]);
    for e in b.env_events(env) {
        fnv(h, &e.kind.to_le_bytes());
        fnv(h, &[e.player as u8, e.unit as u8, e.x as u8, e.y as u8]);
        fnv(h, &e.value.to_bits().to_le_bytes());
    }
}

fn validate(pool: &Pool, env: usize) -> Result<(), String> {
    let spec = pool.spec();
    let s = spec.host_slots();
    let b = &pool.buffers;
    let (lo, hi) = (spec.planes.low, spec.planes.high);
    let pl = spec.planes.len();
    for row in env * s..(env + 1) * s {
        let out = |i: usize, x: f32| {
            format!("env {env} row {row}: plane value {x} at {i} outside {lo}..{hi}")
        };
        if let Some((i, &x)) = b
            .planes_u8
            .get(row * pl..(row + 1) * pl)
            .unwrap_or(&[])
            .iter()
            .enumerate()
            .find(|&(_, &x)| !(lo..=hi).contains(&f32::from(x)))
        {
            return Err(out(i, f32::from(x)));
        }
        if let Some((i, &x)) = b
            .planes_f32
            .get(row * pl..(row + 1) * pl)
            .unwrap_or(&[])
            .iter()
            .enumerate()
            .find(|&(_, &x)| !(lo..=hi).contains(&x))
        {
            return Err(out(i, x));
        }
        let f = spec.vector.len();
        for (i, &x) in b.vector[row * f..(row + 1) * f].iter().enumerate() {
            if !(spec.vector.low[i]..=spec.vector.high[i]).contains(&x) {
                return Err(format!(
                    "env {env} row {row}: vector `{}` = {x} outside {}..{}",
                    spec.vector.names[i], spec.vector.low[i], spec.vector.high[i]
                ));
            }
        }
        let m = spec.action.mask_len();
        let mask = &b.mask[row * m..(row + 1) * m];
        let mut off = 0;
        for c in 0..spec.action.cells {
            for (k, &n) in spec.action.nvec.iter().enumerate() {
                let n = n as usize;
                if mask[off..off + n].iter().all(|&x| x == 0) {
                    return Err(format!(
                        "env {env} row {row}: cell {c} component {k} has no legal value"
                    ));
                }
                if let Some(&x) = mask[off..off + n].iter().find(|&&x| x > 1) {
                    return Err(format!("env {env} row {row}: mask byte {x} is not 0/1"));
                }
                off += n;
            }
        }
        if !b.reward[row].is_finite() || !b.cost[row].is_finite() {
            return Err(format!(
                "env {env} row {row}: non-finite reward {} or cost {}",
                b.reward[row], b.cost[row]
            ));
        }
    }
    if b.terminated[env] > 1 || b.truncated[env] > 1 {
        return Err(format!("env {env}: flags must be 0/1"));
    }
    if b.event_counts[env] as usize > b.events_per_env {
        return Err(format!(
            "env {env}: {} events, capacity {}",
            b.event_counts[env], b.events_per_env
        ));
    }
    Ok(())
}

/// Run one episode per env from `seeds` with seeded random agents.
fn trajectories(
    pool: &mut Pool,
    seeds: &[u64],
    steps: u64,
    validate_all: bool,
) -> Result<Trajectories, String> {
    let n = seeds.len();
    let s = pool.spec().host_slots();
    let ids: Vec<u32> = (0..n as u32).collect();
    pool.reset(&ids, seeds).map_err(|e| e.to_string())?;
    let mut agents: Vec<Random> = (0..s).map(|_| Random::new()).collect();
    for (env, &seed) in seeds.iter().enumerate() {
        for (slot, a) in agents.iter_mut().enumerate() {
            a.reset(env * s + slot, seed ^ slot as u64);
        }
    }
    let mut digests = vec![0xcbf2_9ce4_8422_2325u64; n];
    for (env, digest) in digests.iter_mut().enumerate() {
        digest_env(pool, env, digest);
        if validate_all {
            validate(pool, env).map_err(|e| format!("after reset: {e}"))?;
        }
    }
    let mut live: Vec<u32> = ids.clone();
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let mut total = 0;
    let mut done_env = None;
    let mut ended = 0;
    for _ in 0..steps {
        if live.is_empty() {
            break;
        }
        for (slot, a) in agents.iter_mut().enumerate() {
            let rows: Vec<usize> = live.iter().map(|&e| e as usize * s + slot).collect();
            a.act(&pool.batch(), &rows, &mut actions);
        }
        pool.step(&live, &actions)
            .map_err(|e| format!("a legal action was refused: {e}"))?;
        total += live.len() as u64;
        for &e in &live {
            let env = e as usize;
            digest_env(pool, env, &mut digests[env]);
            if validate_all {
                validate(pool, env)?;
            }
            if pool.buffers.is_done(env) {
                ended += 1;
                done_env.get_or_insert(env);
            }
        }
        live.retain(|&e| !pool.buffers.is_done(e as usize));
    }
    Ok(Trajectories {
        digests,
        steps: total,
        ended,
        done_env,
    })
}

fn compare(what: &str, got: &[u64], want: &[u64]) -> Outcome {
    match got.iter().zip(want).position(|(a, b)| a != b) {
        None => Ok(format!("{} identical trajectories", got.len())),
        Some(i) => Err(format!("env {i}: trajectory differs {what}")),
    }
}

fn same_in_new_pool(
    plugin: &Arc<Plugin>,
    config: &serde_json::Value,
    seeds: &[u64],
    steps: u64,
    base: &[u64],
) -> Outcome {
    let mut pool = Pool::create(plugin, config, seeds.len()).map_err(|e| e.to_string())?;
    let t = trajectories(&mut pool, seeds, steps, false)?;
    compare("in a second pool", &t.digests, base)
}

fn same_alone(
    plugin: &Arc<Plugin>,
    config: &serde_json::Value,
    seeds: &[u64],
    steps: u64,
    base: &[u64],
) -> Outcome {
    let mut got = Vec::new();
    for &seed in seeds {
        let mut pool = Pool::create(plugin, config, 1).map_err(|e| e.to_string())?;
        got.push(trajectories(&mut pool, &[seed], steps, false)?.digests[0]);
    }
    compare("when run alone in a one-env pool", &got, base)
}

fn same_threaded(
    plugin: &Arc<Plugin>,
    config: &serde_json::Value,
    seeds: &[u64],
    steps: u64,
    base: &[u64],
) -> Outcome {
    let halves: Vec<&[u64]> = seeds.chunks(seeds.len().div_ceil(2)).collect();
    let got: Result<Vec<Vec<u64>>, String> = std::thread::scope(|scope| {
        let handles: Vec<_> = halves
            .iter()
            .map(|half| {
                scope.spawn(move || {
                    let mut pool =
                        Pool::create(plugin, config, half.len()).map_err(|e| e.to_string())?;
                    trajectories(&mut pool, half, steps, false).map(|t| t.digests)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().map_err(|_| "worker panicked".to_string())?)
            .collect()
    });
    compare("when split over two threads", &got?.concat(), base)
}

fn check_step_after_done(pool: &mut Pool, first: Option<&Trajectories>) -> Outcome {
    let Some(env) = first.and_then(|t| t.done_env) else {
        return Ok("skipped: no episode ended within the step budget (raise --steps)".into());
    };
    // The pool still holds env's finished episode from the trajectory check.
    let e = env as u32;
    let legal = legal_actions(pool);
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
    let legal = legal_actions(pool);
    pool.step(&[e], &legal)
        .map_err(|err| format!("step after reset failed: {err}"))?;
    Ok("refused with an error; the pool carried on after reset".into())
}

fn legal_actions(pool: &Pool) -> Vec<i32> {
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let mut agent = Random::new();
    let rows: Vec<usize> = (0..pool.num_envs() * pool.spec().host_slots()).collect();
    agent.act(&pool.batch(), &rows, &mut actions);
    actions
}

fn check_bad_action(pool: &mut Pool) -> Outcome {
    let ids: Vec<u32> = (0..pool.num_envs() as u32).collect();
    let seeds: Vec<u64> = ids.iter().map(|&i| u64::from(i) + 11).collect();
    pool.reset(&ids, &seeds).map_err(|e| e.to_string())?;
    let mut actions = legal_actions(pool);
    actions[0] = pool.spec().action.nvec[0] as i32;
    match pool.step(&[0], &actions) {
        Ok(()) => {
            return Err(format!(
                "action value {} (outside 0..{}) was accepted",
                actions[0], actions[0]
            ));
        }
        Err(e) if e.is_panic() => return Err(format!("bridge panicked: {e}")),
        Err(_) => {}
    }
    let actions = legal_actions(pool);
    pool.step(&[0], &actions)
        .map_err(|e| format!("the pool did not carry on: {e}"))?;
    Ok("refused with an error; the pool carried on".into())
}

fn check_render(pool: &mut Pool) -> Outcome {
    match pool.render(0) {
        Ok(None) => Ok("not offered".into()),
        Ok(Some((w, h, rgb))) => {
            if rgb.iter().all(|&b| b == rgb[0]) {
                Err(format!("{w}x{h} frame is a single colour"))
            } else {
                Ok(format!("{w}x{h} RGB frame"))
            }
        }
        Err(e) => Err(e.to_string()),
    }
}

/// Each built-in bot plays a short game: against a host agent where the game has a second
/// slot the host may drive, else alone against the outside world.
fn check_bots(
    plugin: &Arc<Plugin>,
    defaults: &[bot_host_sdk::PlayerSlot],
    options: &serde_json::Value,
    steps: u64,
) -> Outcome {
    let bots: Vec<&String> = plugin
        .describe()
        .bots
        .iter()
        .filter(|b| !matches!(b.as_str(), "external" | "host"))
        .collect();
    if bots.is_empty() {
        return Ok("none".into());
    }
    let ours: Vec<usize> = (0..defaults.len())
        .filter(|&i| defaults[i].driver != SlotDriver::External)
        .collect();
    for bot in &bots {
        let lineup: Vec<&str> = (0..defaults.len())
            .map(|i| match ours.iter().position(|&o| o == i) {
                None => "external",
                Some(0) if ours.len() > 1 => "host",
                Some(_) => bot.as_str(),
            })
            .collect();
        let config = serde_json::json!({ "players": lineup, "options": options });
        let mut pool = Pool::create(plugin, &config, 2).map_err(|e| format!("{bot}: {e}"))?;
        trajectories(&mut pool, &[1, 2], steps, true).map_err(|e| format!("{bot}: {e}"))?;
    }
    let names: Vec<&str> = bots.iter().map(|b| b.as_str()).collect();
    Ok(format!("{} played without error", names.join(", ")))
}

fn check_create_destroy(plugin: &Arc<Plugin>, config: &serde_json::Value) -> Outcome {
    for i in 0..16 {
        let pool =
            Pool::create(plugin, config, 1 + i % 4).map_err(|e| format!("cycle {i}: {e}"))?;
        drop(pool);
    }
    Ok("16 pools created and destroyed".into())
}
