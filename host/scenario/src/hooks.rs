//! The hooks a scenario defines (global functions named `on_init`, `on_reset`, `on_tick`,
//! `reward`, `cost`, `terminate`, `on_reload`, plus `on_event` handlers), and one guarded call
//! of a hook under the instruction budget.

use mlua::{FromLuaMulti, Function, IntoLuaMulti, Table, Value};

use crate::error::{Origin, ScenarioError};
use crate::sandbox::{Shared, kind_name, lock};

/// Every hook name a scenario may define as a global function.
pub const HOOK_NAMES: &[&str] = &[
    "on_init",
    "on_reset",
    "on_tick",
    "reward",
    "cost",
    "terminate",
    "on_reload",
];

/// A hook function and the line it starts on (for errors that carry no position).
#[derive(Debug, Clone)]
pub(crate) struct Hook {
    pub func: Function,
    pub line: Option<u32>,
}

impl Hook {
    fn new(func: Function) -> Hook {
        let line = func.info().line_defined.map(|l| l as u32);
        Hook { func, line }
    }
}

/// An `on_event(kind, fn)` registration; `hook` is `None` once disabled.
#[derive(Debug, Clone)]
pub(crate) struct Handler {
    pub kind: u32,
    pub label: String,
    pub hook: Option<Hook>,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Hooks {
    pub on_init: Option<Hook>,
    pub on_reset: Option<Hook>,
    pub on_tick: Option<Hook>,
    pub reward: Option<Hook>,
    pub cost: Option<Hook>,
    pub terminate: Option<Hook>,
    pub on_reload: Option<Hook>,
    pub handlers: Vec<Handler>,
}

impl Hooks {
    /// The hook functions defined in the scenario's globals now; other values are an error.
    pub(crate) fn read(env: &Table) -> Result<Hooks, String> {
        let get = |name: &str| -> Result<Option<Hook>, String> {
            match env.raw_get::<Value>(name).map_err(|e| e.to_string())? {
                Value::Nil => Ok(None),
                Value::Function(f) => Ok(Some(Hook::new(f))),
                other => Err(format!(
                    "`{name}` must be a function (it is a hook), got {}",
                    other.type_name()
                )),
            }
        };
        Ok(Hooks {
            on_init: get("on_init")?,
            on_reset: get("on_reset")?,
            on_tick: get("on_tick")?,
            reward: get("reward")?,
            cost: get("cost")?,
            terminate: get("terminate")?,
            on_reload: get("on_reload")?,
            handlers: Vec::new(),
        })
    }

    /// Pick up `on_event` registrations made since the last call.
    pub(crate) fn absorb(&mut self, shared: &Shared) {
        if !shared
            .has_pending
            .swap(false, std::sync::atomic::Ordering::Relaxed)
        {
            return;
        }
        let mut pending = lock(&shared.pending);
        for (kind, func) in pending.drain(..) {
            self.handlers.push(Handler {
                kind,
                label: format!("on_event({})", kind_name(kind)),
                hook: Some(Hook::new(func)),
            });
        }
    }

    /// Whether anything runs per step: without this, `after_step` returns at once.
    pub(crate) fn per_step(&self) -> bool {
        self.on_tick.is_some()
            || self.reward.is_some()
            || self.cost.is_some()
            || self.terminate.is_some()
            || self.handlers.iter().any(|h| h.hook.is_some())
    }

    /// Names of the hooks defined, then one `on_event(KIND)` per live handler.
    pub(crate) fn names(&self) -> Vec<String> {
        let all = [
            &self.on_init,
            &self.on_reset,
            &self.on_tick,
            &self.reward,
            &self.cost,
            &self.terminate,
            &self.on_reload,
        ];
        let mut names: Vec<String> = HOOK_NAMES
            .iter()
            .zip(all)
            .filter(|(_, h)| h.is_some())
            .map(|(n, _)| (*n).to_owned())
            .collect();
        names.extend(
            self.handlers
                .iter()
                .filter(|h| h.hook.is_some())
                .map(|h| h.label.clone()),
        );
        names
    }
}

/// Call `hook` with a fresh instruction budget; errors name the file, line and hook.
pub(crate) fn invoke<R: FromLuaMulti>(
    shared: &Shared,
    memory_limit: usize,
    hook: &Hook,
    name: &str,
    args: impl IntoLuaMulti,
) -> Result<R, ScenarioError> {
    invoke_via(shared, memory_limit, &hook.func, hook, name, args)
}

/// Like [`invoke`], calling `func` (a trampoline that runs `hook`) instead of the hook itself.
pub(crate) fn invoke_via<R: FromLuaMulti>(
    shared: &Shared,
    memory_limit: usize,
    func: &Function,
    hook: &Hook,
    name: &str,
    args: impl IntoLuaMulti,
) -> Result<R, ScenarioError> {
    shared.budget.start_call();
    func.call::<R>(args)
        .map_err(|e| origin(shared, memory_limit, name, hook.line).lua(&e))
}

pub(crate) fn origin<'a>(
    shared: &'a Shared,
    memory_limit: usize,
    hook: &'a str,
    line: Option<u32>,
) -> Origin<'a> {
    Origin {
        main: &shared.main,
        hook,
        fallback_line: line,
        out_of_instructions: shared.budget.exceeded(),
        memory_limit,
    }
}
