//! `Scenario`: one scenario file in its own sandboxed state — load, configure, bind, reset.
//! The per-step part is in `step.rs`, hot reload in `reload.rs`.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use bot_host_sdk::EnvSpec;
use bot_host_sdk::spec::SlotDriver;
use mlua::{Lua, Table};

use crate::config::BridgeSetup;
use crate::error::{ErrorKind, ScenarioError};
use crate::hooks::{Hooks, invoke, origin};
use crate::info::ScenarioInfo;
use crate::limits::Limits;
use crate::reload::FileStamp;
use crate::sandbox::{Sandbox, lock};
use crate::view::Views;

const MAX_SCENARIO_BYTES: u64 = 4 << 20;

/// The pool a scenario is bound to.
#[derive(Debug, Clone)]
pub(crate) struct Binding {
    pub spec: EnvSpec,
    pub num_envs: usize,
    pub slots: usize,
    pub features: usize,
}

/// One loaded scenario: its own Lua state (nothing is shared with any other scenario), its
/// hooks, and the views they read.
#[derive(Debug)]
pub struct Scenario {
    pub(crate) path: PathBuf,
    pub(crate) limits: Limits,
    pub(crate) sandbox: Sandbox,
    pub(crate) views: Views,
    pub(crate) info: ScenarioInfo,
    pub(crate) hooks: Hooks,
    pub(crate) binding: Option<Binding>,
    pub(crate) stamp: Option<FileStamp>,
    pub(crate) errors: Vec<ScenarioError>,
}

fn io_error(path: &Path, message: String) -> ScenarioError {
    ScenarioError {
        file: path.to_owned(),
        line: None,
        hook: "load".into(),
        kind: ErrorKind::Io,
        message,
    }
}

impl Scenario {
    /// Read and run `path` in a new sandboxed state; it must call `scenario.info{...}`.
    pub fn load(path: &Path, limits: Limits) -> Result<Scenario, ScenarioError> {
        let stamp = FileStamp::of(path).map_err(|e| io_error(path, e.to_string()))?;
        if stamp.len > MAX_SCENARIO_BYTES {
            return Err(io_error(
                path,
                format!("the file is larger than {MAX_SCENARIO_BYTES} bytes"),
            ));
        }
        let source = std::fs::read(path).map_err(|e| io_error(path, e.to_string()))?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| io_error(path, "not a file name".into()))?;
        let setup_error = |e: mlua::Error| ScenarioError {
            file: path.to_owned(),
            line: None,
            hook: "load".into(),
            kind: ErrorKind::Runtime,
            message: format!("cannot set up the sandbox: {e}"),
        };
        let sandbox = Sandbox::new(path, &limits).map_err(setup_error)?;
        let views =
            Views::new(&sandbox.lua, &sandbox.shared, &sandbox.view).map_err(setup_error)?;
        let shared = sandbox.shared.clone();
        let at = |line| origin(&shared, limits.memory_bytes, "load", line);
        let chunk = sandbox
            .compile(&name, &source)
            .map_err(|e| at(None).lua(&e))?;
        shared.loading.store(true, Ordering::Relaxed);
        shared.budget.start_call();
        let ran = chunk.call::<()>(());
        shared.loading.store(false, Ordering::Relaxed);
        ran.map_err(|e| at(None).lua(&e))?;
        let info = lock(&shared.info).take().ok_or_else(|| {
            at(None).error(
                ErrorKind::Api,
                "the file never calls scenario.info{name = ..., bridge = ..., api = 1}",
            )
        })?;
        let mut hooks = Hooks::read(&sandbox.env).map_err(|m| at(None).error(ErrorKind::Api, m))?;
        hooks.absorb(&shared);
        Ok(Scenario {
            path: path.to_owned(),
            limits,
            sandbox,
            views,
            info,
            hooks,
            binding: None,
            stamp: Some(stamp),
            errors: Vec::new(),
        })
    }

    pub fn info(&self) -> &ScenarioInfo {
        &self.info
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Whether any hook runs per step (`on_tick`, `reward`, `cost`, `terminate`, `on_event`).
    /// Without one, [`Scenario::after_step`] returns at once and the runner may skip it.
    pub fn has_hooks(&self) -> bool {
        self.hooks.per_step()
    }

    /// The hooks defined (and not disabled), e.g. `["on_init", "reward", "on_event(LIFE_LOST)"]`.
    pub fn hook_names(&self) -> Vec<String> {
        self.hooks.names()
    }

    /// `print` output since the last call, oldest first (with a line counting any dropped).
    pub fn take_log(&mut self) -> Vec<String> {
        let mut log = lock(&self.sandbox.shared.log);
        let mut lines = std::mem::take(&mut log.lines);
        if log.dropped > 0 {
            lines.push(format!("({} more lines dropped)", log.dropped));
            log.dropped = 0;
        }
        lines
    }

    /// Errors of hooks disabled under [`crate::OnError::DisableHook`], oldest first.
    pub fn take_errors(&mut self) -> Vec<ScenarioError> {
        std::mem::take(&mut self.errors)
    }

    /// Bytes the state uses now.
    pub fn used_memory(&self) -> usize {
        self.sandbox.lua.used_memory()
    }

    pub(crate) fn lua(&self) -> &Lua {
        &self.sandbox.lua
    }

    pub(crate) fn error(&self, hook: &str, kind: ErrorKind, msg: String) -> ScenarioError {
        origin(&self.sandbox.shared, self.limits.memory_bytes, hook, None).error(kind, msg)
    }

    /// Call `on_init(cfg)` with `cfg` as a table and read back what Lua changed. Setup errors
    /// are always returned, whatever [`crate::OnError`] says.
    pub fn configure(&mut self, cfg: &mut BridgeSetup) -> Result<(), ScenarioError> {
        let Some(hook) = self.hooks.on_init.clone() else {
            return Ok(());
        };
        let shared = self.sandbox.shared.clone();
        let mem = self.limits.memory_bytes;
        let table = cfg
            .to_lua(self.lua())
            .map_err(|e| origin(&shared, mem, "on_init", hook.line).lua(&e))?;
        shared.set_env(None);
        invoke::<()>(&shared, mem, &hook, "on_init", &table)?;
        let new = BridgeSetup::read_lua(&table)
            .map_err(|m| origin(&shared, mem, "on_init", hook.line).error(ErrorKind::Api, m))?;
        *cfg = new;
        let mut hooks =
            Hooks::read(&self.sandbox.env).map_err(|m| self.error("on_init", ErrorKind::Api, m))?;
        hooks.handlers = std::mem::take(&mut self.hooks.handlers);
        hooks.absorb(&shared);
        self.hooks = hooks;
        Ok(())
    }

    /// Prepare per-env state for a pool of `num_envs` envs of `spec`: the `obs` constants,
    /// the global `spec` table, one `math.random` generator per env. `storage` is one table
    /// per state (shared by the state's envs, kept across episodes: Factorio's meaning).
    pub fn bind(&mut self, spec: &EnvSpec, num_envs: usize) -> Result<(), ScenarioError> {
        if spec.name != self.info.bridge {
            return Err(self.error(
                "bind",
                ErrorKind::Binding,
                format!(
                    "the scenario is written for bridge `{}`, but the pool is `{}`",
                    self.info.bridge, spec.name
                ),
            ));
        }
        let shared = self.sandbox.shared.clone();
        lock(&shared.live).bind(spec, self.info.planes);
        lock(&shared.rngs).bind(num_envs);
        let lua_err =
            |e: mlua::Error| origin(&shared, self.limits.memory_bytes, "bind", None).lua(&e);
        self.views.bind(self.lua(), spec).map_err(lua_err)?;
        let table = spec_table(self.lua(), spec, num_envs).map_err(lua_err)?;
        let frozen: Table = self
            .sandbox
            .deep_freeze
            .call((table, "spec"))
            .map_err(lua_err)?;
        self.sandbox.env.raw_set("spec", frozen).map_err(lua_err)?;
        self.binding = Some(Binding {
            spec: spec.clone(),
            num_envs,
            slots: spec.host_slots(),
            features: spec.vector.len(),
        });
        Ok(())
    }

    pub(crate) fn check_env(&self, hook: &str, env: usize) -> Result<&Binding, ScenarioError> {
        match &self.binding {
            None => Err(self.error(
                hook,
                ErrorKind::Binding,
                "the scenario is not bound to a pool yet (call bind first)".into(),
            )),
            Some(b) if env >= b.num_envs => Err(self.error(
                hook,
                ErrorKind::Binding,
                format!(
                    "env {env} is out of range: the pool has {} envs",
                    b.num_envs
                ),
            )),
            Some(b) => Ok(b),
        }
    }

    /// A new episode in `env`: reseed its `math.random` from `seed`, then `on_reset(seed, env)`.
    pub fn on_reset(&mut self, env: usize, seed: u64) -> Result<(), ScenarioError> {
        self.check_env("on_reset", env)?;
        let shared = self.sandbox.shared.clone();
        lock(&shared.rngs).reseed_env(env, seed);
        let Some(hook) = &self.hooks.on_reset else {
            return Ok(());
        };
        shared.set_env(Some(env));
        let r = invoke::<()>(
            &shared,
            self.limits.memory_bytes,
            hook,
            "on_reset",
            (seed as i64, env),
        );
        shared.set_env(None);
        self.hooks.absorb(&shared);
        match r {
            Ok(()) => Ok(()),
            Err(e) => self.fail(e, |h| h.on_reset = None),
        }
    }

    /// Apply the error policy: return the error, or disable what failed and keep it.
    pub(crate) fn fail(
        &mut self,
        err: ScenarioError,
        disable: impl FnOnce(&mut Hooks),
    ) -> Result<(), ScenarioError> {
        match self.limits.on_error {
            crate::OnError::Stop => Err(err),
            crate::OnError::DisableHook => {
                disable(&mut self.hooks);
                self.errors.push(err);
                Ok(())
            }
        }
    }
}

/// The global `spec` table: what the hooks may want to precompute from.
fn spec_table(lua: &Lua, spec: &EnvSpec, num_envs: usize) -> mlua::Result<Table> {
    let t = lua.create_table()?;
    t.raw_set("name", spec.name.as_str())?;
    t.raw_set("num_envs", num_envs)?;
    t.raw_set("slot_count", spec.host_slots())?;
    t.raw_set("max_events_per_step", spec.max_events_per_step)?;
    t.raw_set("max_episode_steps", spec.max_episode_steps)?;
    let players = lua.create_table()?;
    for (i, p) in spec.players.iter().enumerate() {
        let slot = lua.create_table()?;
        slot.raw_set("name", p.name.as_str())?;
        let (driver, bot) = match &p.driver {
            SlotDriver::Host => ("host", None),
            SlotDriver::Bridge(b) => ("bridge", Some(b.as_str())),
            SlotDriver::External => ("external", None),
        };
        slot.raw_set("driver", driver)?;
        slot.raw_set("bot", bot)?;
        players.raw_set(i + 1, slot)?;
    }
    t.raw_set("players", players)?;
    let names = |names: &[String]| -> mlua::Result<(Table, Table)> {
        let list = lua.create_table()?;
        let index = lua.create_table()?;
        for (i, n) in names.iter().enumerate() {
            list.raw_set(i + 1, n.as_str())?;
            index.raw_set(n.as_str(), i + 1)?;
        }
        Ok((list, index))
    };
    let (vector, vector_index) = names(&spec.vector.names)?;
    t.raw_set("vector", vector)?;
    t.raw_set("vector_index", vector_index)?;
    let (planes, plane_index) = names(&spec.planes.names)?;
    t.raw_set("planes", planes)?;
    t.raw_set("plane_index", plane_index)?;
    t.raw_set("channels", spec.planes.channels)?;
    t.raw_set("height", spec.planes.height)?;
    t.raw_set("width", spec.planes.width)?;
    Ok(t)
}
