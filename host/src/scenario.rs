//! The host side of Lua scenarios: finding the file, applying `on_init` to the flags, and
//! running a scenario's hooks over one env's rows of a pool after each bridge step.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use bot_host_scenario::{
    BridgeSetup, Limits, OnError, PlanesRef, Scenario, ScenarioError, StepOutcome, StepView,
};
use bot_host_sdk::{Dtype, EnvSpec, Frame, PoolBuffers, PoolError, RawPool};

/// Limits and error policy for every scenario the host runs, from the flags.
#[derive(Debug, Clone, Copy)]
pub struct ScenarioLimits(pub Limits);

impl ScenarioLimits {
    pub fn new(instructions: u64, memory_mib: usize, disable_failing_hooks: bool) -> Self {
        ScenarioLimits(Limits {
            instructions_per_call: instructions,
            memory_bytes: memory_mib << 20,
            on_error: if disable_failing_hooks {
                OnError::DisableHook
            } else {
                OnError::Stop
            },
        })
    }
}

/// `--scenario S`: an existing path, else `scenarios/<bridge>/<S>.lua` under the working
/// folder or `$BOT_HOST_SCENARIO_PATH`.
pub fn resolve(spec: &Path, bridge: Option<&str>) -> anyhow::Result<PathBuf> {
    if spec.exists() {
        return Ok(spec.to_path_buf());
    }
    let mut tried = vec![spec.to_path_buf()];
    let mut roots: Vec<PathBuf> = std::env::var_os("BOT_HOST_SCENARIO_PATH")
        .map(|v| std::env::split_paths(&v).collect())
        .unwrap_or_default();
    roots.push(PathBuf::from("scenarios"));
    let file = spec.with_extension("lua");
    for root in roots {
        let mut candidates = vec![root.join(&file)];
        if let Some(b) = bridge {
            candidates.push(root.join(b).join(&file));
        }
        for c in candidates {
            if c.is_file() {
                return Ok(c);
            }
            tried.push(c);
        }
    }
    let list: Vec<String> = tried.iter().map(|p| format!("  {}", p.display())).collect();
    bail!(
        "--scenario {}: no such file; looked at:\n{}",
        spec.display(),
        list.join("\n")
    )
}

/// Scenario files under `./scenarios/<bridge>/` and `$BOT_HOST_SCENARIO_PATH`, by bridge.
pub fn shipped() -> std::collections::BTreeMap<String, Vec<String>> {
    let mut roots: Vec<PathBuf> = std::env::var_os("BOT_HOST_SCENARIO_PATH")
        .map(|v| std::env::split_paths(&v).collect())
        .unwrap_or_default();
    roots.push(PathBuf::from("scenarios"));
    let mut found: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for root in roots {
        let Ok(bridges) = std::fs::read_dir(&root) else {
            continue;
        };
        for bridge in bridges.flatten().filter(|e| e.path().is_dir()) {
            let Ok(files) = std::fs::read_dir(bridge.path()) else {
                continue;
            };
            let mut names: Vec<String> = files
                .flatten()
                .map(|f| f.path())
                .filter(|p| p.extension().is_some_and(|e| e == "lua"))
                .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect();
            names.sort();
            if !names.is_empty() {
                let key = bridge.file_name().to_string_lossy().into_owned();
                found.entry(key).or_default().extend(names);
            }
        }
    }
    found
}

/// Load the scenario, check it is for `bridge`, and let its `on_init` change `setup`.
pub fn configure(
    path: &Path,
    limits: ScenarioLimits,
    bridge: &str,
    setup: &mut BridgeSetup,
) -> anyhow::Result<Scenario> {
    let mut s = Scenario::load(path, limits.0)?;
    if s.info().bridge != bridge {
        bail!(
            "{}: the scenario is for bridge `{}`, not `{bridge}`",
            path.display(),
            s.info().bridge
        );
    }
    s.configure(setup)
        .with_context(|| format!("{}: on_init", path.display()))?;
    Ok(s)
}

/// A pool with a Lua scenario's hooks applied to every env: `on_reset` after each reset (and a
/// hot reload of a changed file, once per reset call), then after every bridge step the
/// per-step hooks, which change the step's rewards, costs and flags in place before any
/// consumer reads them. Without a scenario it is the pool itself.
#[derive(Debug)]
pub struct ScenarioPool<P> {
    pool: P,
    scenario: Option<Scenario>,
    /// The pool's spec (the hooks read it while the pool's buffers are borrowed).
    spec: EnvSpec,
    /// Per env: steps of the current episode (the hooks' `step`).
    steps: Vec<u64>,
}

impl<P: RawPool> ScenarioPool<P> {
    /// `scenario` (already configured by its `on_init`) is bound to the pool's spec here.
    pub fn new(pool: P, scenario: Option<Scenario>) -> Result<ScenarioPool<P>, ScenarioError> {
        let mut scenario = scenario;
        if let Some(s) = scenario.as_mut() {
            s.bind(pool.spec(), pool.num_envs())?;
        }
        Ok(ScenarioPool {
            spec: pool.spec().clone(),
            steps: vec![0; pool.num_envs()],
            pool,
            scenario,
        })
    }

    pub fn inner(&self) -> &P {
        &self.pool
    }

    pub fn into_inner(self) -> P {
        self.pool
    }

    fn error(&self, call: &'static str, e: impl std::fmt::Display) -> PoolError {
        let name = self
            .scenario
            .as_ref()
            .map_or_else(String::new, |s| s.path().display().to_string());
        PoolError::new(format!("scenario {name}"), call, e.to_string())
    }
}

impl<P: RawPool> RawPool for ScenarioPool<P> {
    fn spec(&self) -> &EnvSpec {
        self.pool.spec()
    }

    fn num_envs(&self) -> usize {
        self.pool.num_envs()
    }

    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        self.pool.reset(ids, seeds)?;
        let Some(s) = self.scenario.as_mut() else {
            return Ok(());
        };
        let mut failed = None;
        for (&id, &seed) in ids.iter().zip(seeds) {
            self.steps[id as usize] = 0;
            if let Err(e) = s.on_reset(id as usize, seed) {
                failed = Some(e);
                break;
            }
        }
        if let Some(e) = failed {
            return Err(self.error("on_reset", e));
        }
        hot_reload(s);
        Ok(())
    }

    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        self.pool.step(ids, actions)?;
        let Some(s) = self.scenario.as_mut() else {
            return Ok(());
        };
        let mut failed = None;
        for &id in ids {
            let env = id as usize;
            self.steps[env] += 1;
            let r = after_step(s, &self.spec, self.pool.buffers_mut(), env, self.steps[env]);
            drain_log(s);
            if let Err(e) = r {
                failed = Some(e);
                break;
            }
        }
        if let Some(e) = failed {
            return Err(self.error("step hooks", e));
        }
        Ok(())
    }

    fn buffers(&self) -> &PoolBuffers {
        self.pool.buffers()
    }

    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        self.pool.buffers_mut()
    }

    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        self.pool.info()
    }

    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        self.pool.render(env)
    }
}

/// Run the scenario's per-step hooks for env `env`, changing its reward, cost and flags in
/// `b` in place. `step` is the env's step count in the episode.
pub fn after_step(
    scenario: &mut Scenario,
    spec: &EnvSpec,
    b: &mut PoolBuffers,
    env: usize,
    step: u64,
) -> Result<(), ScenarioError> {
    let slots = spec.host_slots();
    let rows = |per_row: usize| env * slots * per_row..(env + 1) * slots * per_row;
    let (pl, vl) = (spec.planes.len(), spec.vector.len());
    let n = (b.event_counts[env] as usize).min(b.events_per_env);
    let events = &b.events[env * b.events_per_env..env * b.events_per_env + n];
    let planes = match spec.planes.dtype {
        Dtype::U8 => PlanesRef::U8(&b.planes_u8[rows(pl)]),
        Dtype::F32 => PlanesRef::F32(&b.planes_f32[rows(pl)]),
    };
    let view = StepView {
        planes,
        vector: &b.vector[rows(vl)],
        events,
        step,
    };
    let out = StepOutcome {
        reward: &mut b.reward[rows(1)],
        cost: &mut b.cost[rows(1)],
        terminated: &mut b.terminated[env],
        truncated: &mut b.truncated[env],
    };
    scenario.after_step(env, view, out)
}

/// Swap in a changed scenario file if it loads; keep the running one otherwise.
fn hot_reload(s: &mut Scenario) {
    match s.reload_if_changed() {
        Ok(true) => eprintln!("scenario reloaded: {}", s.path().display()),
        Ok(false) => {}
        Err(e) => eprintln!("scenario reload refused, the previous version keeps running: {e}"),
    }
}

/// Print what the scenario logged and the hooks it disabled.
pub fn drain_log(scenario: &mut Scenario) {
    for line in scenario.take_log() {
        eprintln!("[{}] {line}", scenario.info().name);
    }
    for e in scenario.take_errors() {
        eprintln!("scenario hook disabled: {e}");
    }
}
