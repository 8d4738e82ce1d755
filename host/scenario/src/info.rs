//! `scenario.info{name, bridge, api, description, planes}`: what a scenario says about itself.

use mlua::Value;

/// The scenario API version this runtime implements.
pub const API_VERSION: i64 = 1;

const FIELDS: &[&str] = &["name", "bridge", "api", "description", "planes"];

/// What a scenario declares with `scenario.info{...}` while it loads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioInfo {
    pub name: String,
    /// The bridge (plugin) name the scenario is written for, e.g. `linewars`.
    pub bridge: String,
    /// Always [`API_VERSION`].
    pub api: i64,
    pub description: String,
    /// Whether hooks read observation planes (`obs:plane`). Planes are copied into the view
    /// on every step only when this is set, because that copy grows with the map.
    pub planes: bool,
}

impl ScenarioInfo {
    pub(crate) fn from_lua(v: &Value) -> Result<ScenarioInfo, String> {
        let Value::Table(t) = v else {
            return Err(format!(
                "scenario.info expects a table, e.g. scenario.info{{name = \"x\", bridge = \"linewars\", api = 1}}; got {}",
                v.type_name()
            ));
        };
        let mut info = ScenarioInfo {
            name: String::new(),
            bridge: String::new(),
            api: 0,
            description: String::new(),
            planes: false,
        };
        let mut api = None;
        for pair in t.pairs::<Value, Value>() {
            let (k, v) = pair.map_err(|e| e.to_string())?;
            let key = match &k {
                Value::String(s) => s.to_string_lossy(),
                other => return Err(format!("scenario.info: unexpected key {other:?}")),
            };
            let text = |v: &Value| match v {
                Value::String(s) => Ok(s.to_string_lossy()),
                other => Err(format!(
                    "scenario.info: `{key}` must be a string, got {}",
                    other.type_name()
                )),
            };
            match key.as_str() {
                "name" => info.name = text(&v)?,
                "bridge" => info.bridge = text(&v)?,
                "description" => info.description = text(&v)?,
                "api" => {
                    api = Some(match v {
                        Value::Integer(i) => i,
                        Value::Number(n) if n.fract() == 0.0 => n as i64,
                        other => {
                            return Err(format!(
                                "scenario.info: `api` must be an integer, got {}",
                                other.type_name()
                            ));
                        }
                    })
                }
                "planes" => {
                    info.planes = match v {
                        Value::Boolean(b) => b,
                        other => {
                            return Err(format!(
                                "scenario.info: `planes` must be a boolean, got {}",
                                other.type_name()
                            ));
                        }
                    }
                }
                _ => {
                    return Err(format!(
                        "scenario.info: unknown field `{key}` (known: {})",
                        FIELDS.join(", ")
                    ));
                }
            }
        }
        for (field, value) in [("name", &info.name), ("bridge", &info.bridge)] {
            if value.trim().is_empty() {
                return Err(format!("scenario.info: `{field}` is missing or empty"));
            }
        }
        match api {
            None => Err(format!(
                "scenario.info: `api` is missing (this host implements api = {API_VERSION})"
            )),
            Some(a) if a != API_VERSION => Err(format!(
                "scenario.info: api = {a} is not supported (this host implements api = {API_VERSION})"
            )),
            Some(a) => {
                info.api = a;
                Ok(info)
            }
        }
    }
}
