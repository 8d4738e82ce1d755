//! Hot reload: a changed file is loaded into a new state and swapped in only if it loads, is
//! for the same bridge, binds to the same pool and runs `on_reload`; otherwise the old state
//! keeps running and the error is returned for logging.

use std::collections::HashMap;
use std::ffi::c_void;
use std::path::Path;
use std::time::SystemTime;

use mlua::{Lua, Table, Value};

use crate::error::ErrorKind;
use crate::hooks::{invoke, origin};
use crate::sandbox::lock;
use crate::{Scenario, ScenarioError};

const MAX_DEPTH: usize = 64;

/// What "the file changed" compares: modification time and length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FileStamp {
    pub modified: Option<SystemTime>,
    pub len: u64,
}

impl FileStamp {
    pub(crate) fn of(path: &Path) -> std::io::Result<FileStamp> {
        let meta = std::fs::metadata(path)?;
        Ok(FileStamp {
            modified: meta.modified().ok(),
            len: meta.len(),
        })
    }
}

/// Copy plain data (booleans, numbers, strings, tables of them; shared and cyclic tables kept
/// as such) from one state into another. Functions, userdata and coroutines are left out and
/// named in `skipped`.
struct Copier<'a> {
    to: &'a Lua,
    seen: HashMap<*const c_void, Table>,
    skipped: Vec<String>,
}

impl Copier<'_> {
    fn value(&mut self, v: &Value, path: &str, depth: usize) -> mlua::Result<Option<Value>> {
        Ok(Some(match v {
            Value::Nil => Value::Nil,
            Value::Boolean(b) => Value::Boolean(*b),
            Value::Integer(i) => Value::Integer(*i),
            Value::Number(n) => Value::Number(*n),
            Value::String(s) => Value::String(self.to.create_string(s.as_bytes())?),
            Value::Table(t) if depth < MAX_DEPTH => {
                if let Some(done) = self.seen.get(&t.to_pointer()) {
                    return Ok(Some(Value::Table(done.clone())));
                }
                let copy = self.to.create_table()?;
                self.seen.insert(t.to_pointer(), copy.clone());
                for pair in t.pairs::<Value, Value>() {
                    let (k, x) = pair?;
                    let here = format!("{path}.{}", k.to_string().unwrap_or_default());
                    let (Some(k), Some(x)) = (
                        self.value(&k, &here, depth + 1)?,
                        self.value(&x, &here, depth + 1)?,
                    ) else {
                        continue;
                    };
                    copy.raw_set(k, x)?;
                }
                Value::Table(copy)
            }
            other => {
                self.skipped.push(format!("{path} ({})", other.type_name()));
                return Ok(None);
            }
        }))
    }
}

impl Scenario {
    /// If the file changed since it was loaded (or last tried), load it into a new state and
    /// swap it in: `Ok(true)`. `Ok(false)`: unchanged. `Err`: the new file failed (the old
    /// state keeps running; the same version is not retried).
    ///
    /// The new state keeps the old one's `storage` (plain data only), `math.random` positions,
    /// binding, log and kept errors; `on_init` is not called again (the pool exists already),
    /// `on_reload()` is, if defined. Episodes in progress go on without `on_reset`.
    pub fn reload_if_changed(&mut self) -> Result<bool, ScenarioError> {
        let stamp = match FileStamp::of(&self.path) {
            Ok(s) => s,
            Err(e) => {
                return Err(self.error("reload", ErrorKind::Io, e.to_string()));
            }
        };
        if self.stamp == Some(stamp) {
            return Ok(false);
        }
        self.stamp = Some(stamp);
        let mut new = Scenario::load(&self.path, self.limits)?;
        new.stamp = Some(stamp);
        if new.info.bridge != self.info.bridge {
            return Err(new.error(
                "reload",
                ErrorKind::Binding,
                format!(
                    "the changed file is for bridge `{}`, the running scenario for `{}`: not swapped",
                    new.info.bridge, self.info.bridge
                ),
            ));
        }
        if let Some(b) = &self.binding {
            new.bind(&b.spec, b.num_envs)?;
        }
        self.carry_state_to(&mut new)?;
        if let Some(hook) = new.hooks.on_reload.clone() {
            let shared = new.sandbox.shared.clone();
            invoke::<()>(&shared, new.limits.memory_bytes, &hook, "on_reload", ())?;
            new.hooks.absorb(&shared);
        }
        new.errors = std::mem::take(&mut self.errors);
        let old_log = self.take_log();
        {
            let mut log = lock(&new.sandbox.shared.log);
            let newer = std::mem::replace(&mut log.lines, old_log);
            log.lines.extend(newer);
        }
        *self = new;
        Ok(true)
    }

    fn carry_state_to(&self, new: &mut Scenario) -> Result<(), ScenarioError> {
        let old_rngs = lock(&self.sandbox.shared.rngs);
        lock(&new.sandbox.shared.rngs).copy_from(&old_rngs);
        drop(old_rngs);
        let storage: Value = self
            .sandbox
            .env
            .raw_get("storage")
            .map_err(|e| self.error("reload", ErrorKind::Runtime, e.to_string()))?;
        let mut copier = Copier {
            to: new.lua(),
            seen: HashMap::new(),
            skipped: Vec::new(),
        };
        let copy = copier.value(&storage, "storage", 0).map_err(|e| {
            origin(&new.sandbox.shared, new.limits.memory_bytes, "reload", None).lua(&e)
        })?;
        let mut log = lock(&new.sandbox.shared.log);
        for s in &copier.skipped {
            log.lines.push(format!(
                "reload: {s} is not plain data and was not carried over"
            ));
        }
        drop(log);
        if let Some(copy @ Value::Table(_)) = copy {
            new.sandbox
                .env
                .raw_set("storage", copy)
                .map_err(|e| new.error("reload", ErrorKind::Runtime, e.to_string()))?;
        }
        Ok(())
    }
}
