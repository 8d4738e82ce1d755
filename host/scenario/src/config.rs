//! `BridgeSetup`, the bridge configuration `on_init(cfg)` may change, and its Lua table form
//! (with the JSON ↔ Lua conversion of bridge options).

use mlua::{Lua, Table, Value};
use serde_json::{Map, Number, Value as Json};

/// What a scenario may set before the pool is created (slow path only).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BridgeSetup {
    /// `cfg.map`: the bridge's map name or file (`--map`).
    pub map: Option<String>,
    /// `cfg.options.<name>`: bridge options (flags), as the bridge's `describe` lists them.
    pub options: Map<String, Json>,
    /// `cfg.opponent`: who drives the other slots (`--opponent`), e.g. `expert`.
    pub opponent: Option<String>,
    /// `cfg.agent_seat`: the 0-based player slot of `--agent` (`--seat`).
    pub agent_seat: Option<usize>,
}

const FIELDS: &[&str] = &["map", "options", "opponent", "agent_seat"];
const MAX_DEPTH: usize = 32;

impl BridgeSetup {
    pub(crate) fn to_lua(&self, lua: &Lua) -> mlua::Result<Table> {
        let t = lua.create_table()?;
        t.raw_set("map", self.map.as_deref())?;
        t.raw_set("opponent", self.opponent.as_deref())?;
        t.raw_set("agent_seat", self.agent_seat)?;
        let options = lua.create_table()?;
        for (k, v) in &self.options {
            options.raw_set(k.as_str(), json_to_lua(lua, v)?)?;
        }
        t.raw_set("options", options)?;
        Ok(t)
    }

    /// Read back what `on_init` left in `cfg`; errors name the field.
    pub(crate) fn read_lua(t: &Table) -> Result<BridgeSetup, String> {
        for pair in t.pairs::<Value, Value>() {
            let (k, _) = pair.map_err(|e| e.to_string())?;
            let known = matches!(&k, Value::String(s) if FIELDS.contains(&&*s.to_string_lossy()));
            if !known {
                return Err(format!(
                    "cfg: unknown field {} (known: {})",
                    describe_key(&k),
                    FIELDS.join(", ")
                ));
            }
        }
        let text = |field: &str| -> Result<Option<String>, String> {
            match t.raw_get::<Value>(field).map_err(|e| e.to_string())? {
                Value::Nil => Ok(None),
                Value::String(s) => Ok(Some(s.to_str().map_err(|e| e.to_string())?.to_owned())),
                other => Err(format!(
                    "cfg.{field} must be a string or nil, got {}",
                    other.type_name()
                )),
            }
        };
        let agent_seat = match t
            .raw_get::<Value>("agent_seat")
            .map_err(|e| e.to_string())?
        {
            Value::Nil => None,
            Value::Integer(i) if i >= 0 => Some(i as usize),
            Value::Number(n) if n >= 0.0 && n.fract() == 0.0 && n < 1e9 => Some(n as usize),
            other => {
                return Err(format!(
                    "cfg.agent_seat must be a 0-based player slot (integer >= 0) or nil, got {}",
                    other
                        .to_string()
                        .unwrap_or_else(|_| other.type_name().to_owned())
                ));
            }
        };
        let options = match t.raw_get::<Value>("options").map_err(|e| e.to_string())? {
            Value::Nil => Map::new(),
            Value::Table(o) => match lua_to_json(&Value::Table(o), "cfg.options", 0)? {
                Json::Object(m) => m,
                Json::Array(a) if a.is_empty() => Map::new(),
                _ => return Err("cfg.options must be a table of name = value".into()),
            },
            other => {
                return Err(format!(
                    "cfg.options must be a table, got {}",
                    other.type_name()
                ));
            }
        };
        Ok(BridgeSetup {
            map: text("map")?,
            options,
            opponent: text("opponent")?,
            agent_seat,
        })
    }
}

fn describe_key(k: &Value) -> String {
    match k {
        Value::String(s) => format!("`{}`", s.to_string_lossy()),
        other => other
            .to_string()
            .unwrap_or_else(|_| other.type_name().to_owned()),
    }
}

pub(crate) fn json_to_lua(lua: &Lua, v: &Json) -> mlua::Result<Value> {
    Ok(match v {
        Json::Null => Value::Nil,
        Json::Bool(b) => Value::Boolean(*b),
        Json::Number(n) => match n.as_i64() {
            Some(i) => Value::Integer(i),
            None => Value::Number(n.as_f64().unwrap_or(f64::NAN)),
        },
        Json::String(s) => Value::String(lua.create_string(s)?),
        Json::Array(a) => {
            let t = lua.create_table_with_capacity(a.len(), 0)?;
            for (i, x) in a.iter().enumerate() {
                t.raw_set(i + 1, json_to_lua(lua, x)?)?;
            }
            Value::Table(t)
        }
        Json::Object(o) => {
            let t = lua.create_table_with_capacity(0, o.len())?;
            for (k, x) in o {
                t.raw_set(k.as_str(), json_to_lua(lua, x)?)?;
            }
            Value::Table(t)
        }
    })
}

/// Plain data only: booleans, numbers (integral floats become integers), UTF-8 strings,
/// sequences and string-keyed tables; `path` names the field in errors.
pub(crate) fn lua_to_json(v: &Value, path: &str, depth: usize) -> Result<Json, String> {
    if depth > MAX_DEPTH {
        return Err(format!("{path}: nested deeper than {MAX_DEPTH} tables"));
    }
    Ok(match v {
        Value::Nil => Json::Null,
        Value::Boolean(b) => Json::Bool(*b),
        Value::Integer(i) => Json::Number((*i).into()),
        Value::Number(n) if n.fract() == 0.0 && n.abs() < 9.0e15 => {
            Json::Number((*n as i64).into())
        }
        Value::Number(n) => Json::Number(
            Number::from_f64(*n).ok_or_else(|| format!("{path}: {n} is not a finite number"))?,
        ),
        Value::String(s) => Json::String(
            s.to_str()
                .map_err(|_| format!("{path}: the string is not valid UTF-8"))?
                .to_owned(),
        ),
        Value::Table(t) => {
            let n = t.raw_len();
            let mut count = 0usize;
            let mut object = Map::new();
            for pair in t.pairs::<Value, Value>() {
                let (k, x) = pair.map_err(|e| e.to_string())?;
                count += 1;
                if let Value::String(s) = &k {
                    let key = s.to_string_lossy();
                    let x = lua_to_json(&x, &format!("{path}.{key}"), depth + 1)?;
                    object.insert(key, x);
                } else if !matches!(k, Value::Integer(i) if i >= 1 && i as usize <= n) {
                    return Err(format!("{path}: keys must be strings (or 1..n for a list)"));
                }
            }
            if n > 0 && count == n {
                let mut list = Vec::with_capacity(n);
                for i in 1..=n {
                    let x: Value = t.raw_get(i).map_err(|e| e.to_string())?;
                    list.push(lua_to_json(&x, &format!("{path}[{i}]"), depth + 1)?);
                }
                Json::Array(list)
            } else if n > 0 {
                return Err(format!(
                    "{path}: a table is either a list or a name = value map"
                ));
            } else {
                Json::Object(object)
            }
        }
        other => {
            return Err(format!(
                "{path}: a {} cannot be a bridge option (plain data only)",
                other.type_name()
            ));
        }
    })
}
