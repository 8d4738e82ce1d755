//! One sandboxed Lua state: only the table, string, math, utf8 and coroutine libraries; a
//! globals table built from a whitelist (`prelude.lua`); read-only library tables and a locked
//! string metatable; text-only `load`; `require` of `<scenario dir>/<name>.lua` only; `print`
//! into a log the caller drains; the instruction hook and the memory limit.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use bot_host_sdk::event_kind;
use mlua::chunk::ChunkMode;
use mlua::{Function, Lua, LuaOptions, StdLib, Table, Value};

use crate::info::ScenarioInfo;
use crate::limits::{Budget, Limits};
use crate::random::{self, Rngs};
use crate::view::Live;

/// Event kind names, as the `kind` table and `on_event("NAME", …)` know them.
pub const EVENT_KINDS: &[(&str, u32)] = &[
    ("UNIT_CREATED", event_kind::UNIT_CREATED),
    ("UNIT_DIED", event_kind::UNIT_DIED),
    ("DAMAGE", event_kind::DAMAGE),
    ("RESOURCE_GATHERED", event_kind::RESOURCE_GATHERED),
    ("BUILDING_DONE", event_kind::BUILDING_DONE),
    ("HAZARD_TOUCHED", event_kind::HAZARD_TOUCHED),
    ("GAME_OVER", event_kind::GAME_OVER),
    ("LIFE_LOST", event_kind::LIFE_LOST),
    ("ACTION_FAILED", event_kind::ACTION_FAILED),
    ("PICKUP", event_kind::PICKUP),
    ("DELIVERY", event_kind::DELIVERY),
    ("COLLISION", event_kind::COLLISION),
    ("BRIDGE_DEFINED", event_kind::EVENT_BRIDGE_DEFINED),
];

/// The name of an event kind (`BRIDGE_DEFINED+3` for bridge-defined kinds).
pub fn kind_name(kind: u32) -> String {
    match EVENT_KINDS.iter().find(|(_, k)| *k == kind) {
        Some((n, _)) if kind != event_kind::EVENT_BRIDGE_DEFINED => (*n).to_owned(),
        _ if kind >= event_kind::EVENT_BRIDGE_DEFINED => {
            format!("BRIDGE_DEFINED+{}", kind - event_kind::EVENT_BRIDGE_DEFINED)
        }
        _ => kind.to_string(),
    }
}

const MAX_LOG_LINES: usize = 10_000;
const MAX_LOG_LINE: usize = 4096;
const MAX_MODULE_BYTES: u64 = 4 << 20;

/// `print` output not yet taken by the caller, bounded so a chatty script cannot fill memory.
#[derive(Debug, Default)]
pub(crate) struct Log {
    pub lines: Vec<String>,
    pub dropped: usize,
}

/// What the Rust functions inside a state share with the [`crate::Scenario`] that owns it.
#[derive(Debug)]
pub(crate) struct Shared {
    pub main: PathBuf,
    pub dir: PathBuf,
    pub budget: Arc<Budget>,
    pub rngs: Mutex<Rngs>,
    pub live: Mutex<Live>,
    pub log: Mutex<Log>,
    /// `on_event` registrations not yet picked up by the hook table.
    pub pending: Mutex<Vec<(u32, Function)>>,
    pub has_pending: AtomicBool,
    /// The env whose hook runs (its `math.random` generator), `usize::MAX` for none.
    current_env: AtomicUsize,
    pub info: Mutex<Option<ScenarioInfo>>,
    /// `scenario.info` is accepted only while the file's top level runs.
    pub loading: AtomicBool,
}

impl Shared {
    /// Hooks of `env` run from now on (`None`: the state's own hooks).
    pub(crate) fn set_env(&self, env: Option<usize>) {
        self.current_env
            .store(env.unwrap_or(usize::MAX), Ordering::Relaxed);
    }

    pub(crate) fn current_env(&self) -> usize {
        self.current_env.load(Ordering::Relaxed)
    }
}

/// Lock, ignoring poisoning (a panic in a callback is re-raised at the call site anyway).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A new state and the handles the rest of the crate needs from its prelude.
#[derive(Debug)]
pub(crate) struct Sandbox {
    pub lua: Lua,
    pub shared: Arc<Shared>,
    /// The scenario's globals.
    pub env: Table,
    pub deep_freeze: Function,
    pub view: Function,
}

fn rt(msg: impl Into<String>) -> mlua::Error {
    mlua::Error::RuntimeError(msg.into())
}

impl Sandbox {
    pub(crate) fn new(main: &Path, limits: &Limits) -> mlua::Result<Sandbox> {
        let libs = StdLib::TABLE | StdLib::STRING | StdLib::MATH | StdLib::UTF8 | StdLib::COROUTINE;
        let lua = Lua::new_with(libs, LuaOptions::default())?;
        let dir = main
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_owned();
        let shared = Arc::new(Shared {
            main: main.to_owned(),
            dir,
            budget: Arc::new(Budget::new(limits.instructions_per_call)),
            rngs: Mutex::new(Rngs::new()),
            live: Mutex::new(Live::default()),
            log: Mutex::new(Log::default()),
            pending: Mutex::new(Vec::new()),
            has_pending: AtomicBool::new(false),
            current_env: AtomicUsize::new(usize::MAX),
            info: Mutex::new(None),
            loading: AtomicBool::new(false),
        });
        let globals = lua.globals();
        random::install(&lua, &globals.raw_get::<Table>("math")?, &shared)?;
        let host = host_functions(&lua, &shared)?;
        let prelude = lua
            .load(include_str!("prelude.lua"))
            .set_name("=sandbox")
            .set_mode(ChunkMode::Text);
        let (env, deep_freeze, view): (Table, Function, Function) = prelude.call(host)?;
        // The real globals are unreachable from here on; drop what no one needs.
        for lib in [
            "load",
            "loadfile",
            "dofile",
            "collectgarbage",
            "require",
            "print",
        ] {
            globals.raw_set(lib, Value::Nil)?;
        }
        Budget::install(&lua, shared.budget.clone())?;
        if limits.memory_bytes > 0 {
            let floor = lua.used_memory();
            lua.set_memory_limit(limits.memory_bytes.max(floor + 1))?;
        }
        Ok(Sandbox {
            lua,
            shared,
            env,
            deep_freeze,
            view,
        })
    }

    /// Compile a text chunk of the scenario (or one of its modules) into its sandbox.
    pub(crate) fn compile(&self, name: &str, source: &[u8]) -> mlua::Result<Function> {
        compile(&self.lua, name, source, self.env.clone())
    }
}

fn compile(lua: &Lua, name: &str, source: &[u8], env: Table) -> mlua::Result<Function> {
    if source.first() == Some(&0x1b) {
        return Err(rt(format!(
            "{name}: binary chunks are not allowed in scenarios (text only)"
        )));
    }
    lua.load(source)
        .set_name(format!("@{name}"))
        .set_mode(ChunkMode::Text)
        .set_environment(env)
        .into_function()
}

/// The Rust functions the prelude wires into the sandbox.
fn host_functions(lua: &Lua, shared: &Arc<Shared>) -> mlua::Result<Table> {
    let host = lua.create_table()?;
    let s = shared.clone();
    host.raw_set(
        "log",
        lua.create_function(move |_, line: mlua::LuaString| {
            let mut log = lock(&s.log);
            if log.lines.len() >= MAX_LOG_LINES {
                log.dropped += 1;
                return Ok(());
            }
            let mut text = line.to_string_lossy();
            if text.len() > MAX_LOG_LINE {
                let mut cut = MAX_LOG_LINE;
                while !text.is_char_boundary(cut) {
                    cut -= 1;
                }
                text.truncate(cut);
                text.push('…');
            }
            log.lines.push(text);
            Ok(())
        })?,
    )?;
    host.raw_set(
        "load",
        lua.create_function(
            |lua, (chunk, name, mode, env): (Value, Option<String>, Option<String>, Table)| {
                let Value::String(code) = chunk else {
                    return Err(rt(format!(
                        "load: only string chunks are allowed in scenarios (got {})",
                        chunk.type_name()
                    )));
                };
                if let Some(m) = mode.as_deref().filter(|m| !m.contains('t')) {
                    return Err(rt(format!(
                        "load: mode \"{m}\" is not allowed: scenarios load text chunks only"
                    )));
                }
                let bytes = code.as_bytes();
                if bytes.first() == Some(&0x1b) {
                    return Err(rt("load: binary chunks are not allowed in scenarios"));
                }
                let name = name.unwrap_or_else(|| "=(load)".to_owned());
                let f = lua
                    .load(&bytes[..])
                    .set_name(name)
                    .set_mode(ChunkMode::Text)
                    .set_environment(env)
                    .into_function();
                match f {
                    Ok(f) => Ok((Value::Function(f), Value::Nil)),
                    Err(mlua::Error::SyntaxError { message, .. }) => {
                        Ok((Value::Nil, Value::String(lua.create_string(message)?)))
                    }
                    Err(e) => Err(e),
                }
            },
        )?,
    )?;
    let s = shared.clone();
    host.raw_set(
        "compile_module",
        lua.create_function(move |lua, (name, env): (String, Table)| {
            let path = module_path(&s, &name)?;
            let source = read_module(&path, &name)?;
            compile(lua, &format!("{name}.lua"), &source, env)
        })?,
    )?;
    let s = shared.clone();
    host.raw_set(
        "on_event",
        lua.create_function(move |_, (kind, f): (Value, Value)| {
            let kind = parse_kind("on_event", &kind)?;
            let Value::Function(f) = f else {
                return Err(rt(format!(
                    "on_event: the handler must be a function, got {}",
                    f.type_name()
                )));
            };
            lock(&s.pending).push((kind, f));
            s.has_pending.store(true, Ordering::Relaxed);
            Ok(())
        })?,
    )?;
    let s = shared.clone();
    host.raw_set(
        "info",
        lua.create_function(move |_, t: Value| {
            if !s.loading.load(Ordering::Relaxed) {
                return Err(rt(
                    "scenario.info{...} may only be called while the file loads",
                ));
            }
            let info = ScenarioInfo::from_lua(&t).map_err(rt)?;
            let mut slot = lock(&s.info);
            if slot.is_some() {
                return Err(rt("scenario.info{...} was called twice"));
            }
            *slot = Some(info);
            Ok(())
        })?,
    )?;
    let s = shared.clone();
    host.raw_set(
        "exceeded",
        lua.create_function(move |_, ()| Ok(s.budget.message()))?,
    )?;
    let kinds = lua.create_table()?;
    for (name, k) in EVENT_KINDS {
        kinds.raw_set(*name, *k)?;
    }
    host.raw_set("kinds", kinds)?;
    Ok(host)
}

pub(crate) fn parse_kind(what: &str, v: &Value) -> mlua::Result<u32> {
    match v {
        Value::Integer(k) if (0..=u32::MAX as i64).contains(k) => Ok(*k as u32),
        Value::Number(k) if k.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(k) => {
            Ok(*k as u32)
        }
        Value::String(s) => {
            let s = s.to_string_lossy();
            EVENT_KINDS
                .iter()
                .find(|(n, _)| *n == s)
                .map(|(_, k)| *k)
                .ok_or_else(|| {
                    let names: Vec<&str> = EVENT_KINDS.iter().map(|(n, _)| *n).collect();
                    rt(format!(
                        "{what}: unknown event kind \"{s}\" (known: {})",
                        names.join(", ")
                    ))
                })
        }
        other => Err(rt(format!(
            "{what}: the kind must be a kind.NAME constant, a name or a number, got {}",
            other
                .to_string()
                .unwrap_or_else(|_| other.type_name().to_owned())
        ))),
    }
}

/// `<scenario dir>/<name>.lua` for a plain module name; anything else is refused.
fn module_path(s: &Shared, name: &str) -> mlua::Result<PathBuf> {
    let plain = !name.is_empty()
        && name.len() <= 64
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if !plain {
        return Err(rt(format!(
            "require(\"{name}\"): refused: a module name is letters, digits, `_` and `-` \
             (no `.`, `/` or `..`); modules are the .lua files next to the scenario"
        )));
    }
    let path = s.dir.join(format!("{name}.lua"));
    if s.main.file_name() == path.file_name() {
        return Err(rt(format!(
            "require(\"{name}\"): refused: that is the scenario file itself"
        )));
    }
    let (Ok(real), Ok(real_dir)) = (path.canonicalize(), s.dir.canonicalize()) else {
        return Err(rt(format!(
            "require(\"{name}\"): no module {name}.lua next to the scenario (in {})",
            s.dir.display()
        )));
    };
    if real.parent() != Some(real_dir.as_path()) {
        return Err(rt(format!(
            "require(\"{name}\"): refused: {} leads outside the scenario's folder",
            path.display()
        )));
    }
    Ok(path)
}

fn read_module(path: &Path, name: &str) -> mlua::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)
        .map_err(|e| rt(format!("require(\"{name}\"): {}: {e}", path.display())))?;
    if meta.len() > MAX_MODULE_BYTES {
        return Err(rt(format!(
            "require(\"{name}\"): {} is larger than {MAX_MODULE_BYTES} bytes",
            path.display()
        )));
    }
    std::fs::read(path).map_err(|e| rt(format!("require(\"{name}\"): {}: {e}", path.display())))
}
