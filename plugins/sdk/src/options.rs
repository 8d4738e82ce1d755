//! Declarative bridge options: one table per bridge ([`OptionDef`]s) yields both what
//! `describe` tells the host (`bot-host list --plugin P` prints it) and the parser that checks
//! a config's `options` against it.
//!
//! A value outside its type, range or choices is refused with an error that names the option,
//! the value and what is allowed; an option the table does not know is refused with the list of
//! known ones. The typed getters of [`Options`] then read the checked values or the defaults.
//!
//! ```
//! use bot_host_sdk::options::{Kind, OptionDef, Options};
//! use bot_host_sdk::Config;
//!
//! const TABLE: &[OptionDef] = &[
//!     OptionDef::new("frame_skip", Kind::int(10, 1, 1000), "ticks per env step"),
//!     OptionDef::new("fog", Kind::bool(false), "hide what no own unit sees"),
//! ];
//! let config = Config::parse(br#"{"options": {"frame_skip": 20}}"#).unwrap();
//! let o = Options::parse(TABLE, &config).unwrap();
//! assert_eq!((o.int("frame_skip"), o.bool("fog")), (20, false));
//! let bad = Config::parse(br#"{"options": {"frame_skip": 0}}"#).unwrap();
//! let e = Options::parse(TABLE, &bad).unwrap_err().to_string();
//! assert!(e.contains("frame_skip") && e.contains("1..=1000"));
//! ```

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::{BridgeError, Config};

/// The type, default and allowed values of one option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Bool {
        default: bool,
    },
    /// An integer in `min..=max`.
    Int {
        default: i64,
        min: i64,
        max: i64,
    },
    /// An integer in `min..=max`, or absent (no default).
    OptInt {
        min: i64,
        max: i64,
    },
    /// A finite number in `min..=max`.
    Float {
        default: f64,
        min: f64,
        max: f64,
    },
    /// One of `choices`.
    Choice {
        default: &'static str,
        choices: &'static [&'static str],
    },
    /// Any string (a name or a path the bridge resolves itself, and refuses by name).
    Text {
        default: &'static str,
    },
    /// Any string, or absent.
    OptText,
    /// Structured JSON the bridge checks itself; absent by default. `shape` says what it takes.
    Json {
        shape: &'static str,
    },
}

impl Kind {
    pub const fn bool(default: bool) -> Kind {
        Kind::Bool { default }
    }

    pub const fn int(default: i64, min: i64, max: i64) -> Kind {
        Kind::Int { default, min, max }
    }

    pub const fn float(default: f64, min: f64, max: f64) -> Kind {
        Kind::Float { default, min, max }
    }

    pub const fn choice(default: &'static str, choices: &'static [&'static str]) -> Kind {
        Kind::Choice { default, choices }
    }

    pub const fn text(default: &'static str) -> Kind {
        Kind::Text { default }
    }

    /// The type name shown in `describe`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Bool { .. } => "bool",
            Kind::Int { .. } | Kind::OptInt { .. } => "integer",
            Kind::Float { .. } => "number",
            Kind::Choice { .. } => "choice",
            Kind::Text { .. } | Kind::OptText => "string",
            Kind::Json { .. } => "json",
        }
    }

    /// The default as JSON (`null` where there is none).
    pub fn default_value(&self) -> Value {
        match *self {
            Kind::Bool { default } => default.into(),
            Kind::Int { default, .. } => default.into(),
            Kind::Float { default, .. } => default.into(),
            Kind::Choice { default, .. } | Kind::Text { default } => default.into(),
            Kind::OptInt { .. } | Kind::OptText | Kind::Json { .. } => Value::Null,
        }
    }

    /// What values are allowed, for people.
    pub fn allowed(&self) -> String {
        match self {
            Kind::Bool { .. } => "true | false".into(),
            Kind::Int { min, max, .. } | Kind::OptInt { min, max } => format!("{min}..={max}"),
            Kind::Float { min, max, .. } => format!("{min}..={max}"),
            Kind::Choice { choices, .. } => choices.join(" | "),
            Kind::Text { .. } | Kind::OptText => "any string".into(),
            Kind::Json { shape } => (*shape).into(),
        }
    }

    /// Check `v` against the kind; `Err` says what is allowed.
    fn check(&self, v: &Value) -> Result<(), String> {
        let ok = match self {
            Kind::Bool { .. } => v.is_boolean(),
            Kind::Int { min, max, .. } | Kind::OptInt { min, max } => {
                v.as_i64().is_some_and(|x| (*min..=*max).contains(&x))
            }
            Kind::Float { min, max, .. } => v
                .as_f64()
                .is_some_and(|x| x.is_finite() && *min <= x && x <= *max),
            Kind::Choice { choices, .. } => v.as_str().is_some_and(|s| choices.contains(&s)),
            Kind::Text { .. } | Kind::OptText => v.is_string(),
            Kind::Json { .. } => true,
        };
        if ok {
            Ok(())
        } else {
            Err(format!("expected {} {}", self.type_name(), self.allowed()))
        }
    }
}

/// One row of a bridge's option table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptionDef {
    pub name: &'static str,
    pub kind: Kind,
    pub doc: &'static str,
}

impl OptionDef {
    pub const fn new(name: &'static str, kind: Kind, doc: &'static str) -> OptionDef {
        OptionDef { name, kind, doc }
    }
}

/// An option as `describe` reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptionDoc {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: String,
    /// `null` where the option has no default (absent unless given).
    pub default: Value,
    pub allowed: String,
    pub doc: String,
}

/// The `describe` rows of a table, in table order.
pub fn describe(table: &[OptionDef]) -> Vec<OptionDoc> {
    table
        .iter()
        .map(|d| OptionDoc {
            name: d.name.into(),
            kind: d.kind.type_name().into(),
            default: d.kind.default_value(),
            allowed: d.kind.allowed(),
            doc: d.doc.into(),
        })
        .collect()
}

/// A config's options checked against a table.
#[derive(Debug, Clone)]
pub struct Options {
    table: &'static [OptionDef],
    values: Map<String, Value>,
}

impl Options {
    /// Check every option of `config` against `table`.
    pub fn parse(table: &'static [OptionDef], config: &Config) -> Result<Options, BridgeError> {
        Options::from_map(table, &config.options)
    }

    /// As [`Options::parse`], from an options object.
    pub fn from_map(
        table: &'static [OptionDef],
        options: &Map<String, Value>,
    ) -> Result<Options, BridgeError> {
        // An explicit `null` leaves the option at its default (JSON's "no value").
        let mut values: Map<String, Value> = options
            .iter()
            .filter(|(_, v)| !v.is_null())
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        for (key, value) in values.iter_mut() {
            let Some(def) = table.iter().find(|d| d.name == key) else {
                let known: Vec<&str> = table.iter().map(|d| d.name).collect();
                return Err(BridgeError(format!(
                    "unknown option `{key}` (known: {})",
                    known.join(", ")
                )));
            };
            // `--option actions=16` arrives as the number 16: a choice is named by its text.
            if let (Kind::Choice { choices, .. }, Value::Number(_) | Value::Bool(_)) =
                (&def.kind, &*value)
            {
                let text = value.to_string();
                if choices.contains(&text.as_str()) {
                    *value = Value::String(text);
                }
            }
            def.kind
                .check(value)
                .map_err(|what| BridgeError(format!("option `{key}` = {value}: {what}")))?;
        }
        Ok(Options { table, values })
    }

    fn def(&self, name: &str) -> &OptionDef {
        self.table
            .iter()
            .find(|d| d.name == name)
            .unwrap_or_else(|| panic!("option `{name}` is not in the bridge's table"))
    }

    /// Whether the config set `name` (rather than leaving it to its default).
    pub fn is_set(&self, name: &str) -> bool {
        self.def(name);
        self.values.contains_key(name)
    }

    /// The raw value of `name`: the config's, else the default (`null` if none).
    pub fn value(&self, name: &str) -> Value {
        let def = self.def(name);
        self.values
            .get(name)
            .cloned()
            .unwrap_or_else(|| def.kind.default_value())
    }

    pub fn bool(&self, name: &str) -> bool {
        match self.def(name).kind {
            Kind::Bool { default } => self
                .values
                .get(name)
                .and_then(Value::as_bool)
                .unwrap_or(default),
            k => panic!("option `{name}` is {}, not bool", k.type_name()),
        }
    }

    pub fn int(&self, name: &str) -> i64 {
        match self.def(name).kind {
            Kind::Int { default, .. } => self
                .values
                .get(name)
                .and_then(Value::as_i64)
                .unwrap_or(default),
            k => panic!(
                "option `{name}` is {}, not a defaulted integer",
                k.type_name()
            ),
        }
    }

    pub fn opt_int(&self, name: &str) -> Option<i64> {
        match self.def(name).kind {
            Kind::OptInt { .. } | Kind::Int { .. } => self.values.get(name).and_then(Value::as_i64),
            k => panic!("option `{name}` is {}, not an integer", k.type_name()),
        }
    }

    pub fn float(&self, name: &str) -> f64 {
        match self.def(name).kind {
            Kind::Float { default, .. } => self
                .values
                .get(name)
                .and_then(Value::as_f64)
                .unwrap_or(default),
            k => panic!("option `{name}` is {}, not a number", k.type_name()),
        }
    }

    /// A `Choice` or `Text` option (its default when unset).
    pub fn str(&self, name: &str) -> &str {
        match self.def(name).kind {
            Kind::Choice { default, .. } | Kind::Text { default } => self
                .values
                .get(name)
                .and_then(Value::as_str)
                .unwrap_or(default),
            k => panic!(
                "option `{name}` is {}, not a defaulted string",
                k.type_name()
            ),
        }
    }

    /// An `OptText` option, or any string option the config set.
    pub fn opt_str(&self, name: &str) -> Option<&str> {
        self.def(name);
        self.values.get(name).and_then(Value::as_str)
    }

    /// A `Json` option, deserialised; `None` when unset. A wrong shape names the option.
    pub fn json<T: serde::de::DeserializeOwned>(
        &self,
        name: &str,
    ) -> Result<Option<T>, BridgeError> {
        let def = self.def(name);
        match self.values.get(name) {
            None => Ok(None),
            Some(v) => serde_json::from_value(v.clone()).map(Some).map_err(|e| {
                BridgeError(format!(
                    "option `{name}` = {v}: expected {} ({e})",
                    def.kind.allowed()
                ))
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &[OptionDef] = &[
        OptionDef::new("n", Kind::int(3, 1, 9), "a count"),
        OptionDef::new("x", Kind::float(0.5, 0.0, 1.0), "a share"),
        OptionDef::new("mode", Kind::choice("a", &["a", "b"]), "a mode"),
        OptionDef::new("seed", Kind::OptInt { min: 0, max: 99 }, "an optional seed"),
        OptionDef::new("on", Kind::bool(true), "a switch"),
    ];

    fn parse(json: &str) -> Result<Options, BridgeError> {
        let c = Config::parse(format!(r#"{{"options": {json}}}"#).as_bytes()).unwrap();
        Options::parse(TABLE, &c)
    }

    /// Protects the defaults: an empty config reads every option's documented default.
    #[test]
    fn defaults_come_from_the_table() {
        let o = parse("{}").unwrap();
        assert_eq!(o.int("n"), 3);
        assert_eq!(o.float("x"), 0.5);
        assert_eq!(o.str("mode"), "a");
        assert_eq!(o.opt_int("seed"), None);
        assert!(o.bool("on"));
        assert!(!o.is_set("n"));
    }

    /// Protects the error contract: the option, the value and what is allowed are named.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (json, want) in [
            (r#"{"n": 10}"#, "option `n` = 10: expected integer 1..=9"),
            (
                r#"{"n": "3"}"#,
                "option `n` = \"3\": expected integer 1..=9",
            ),
            (r#"{"x": 2.0}"#, "option `x` = 2.0: expected number 0..=1"),
            (
                r#"{"mode": "c"}"#,
                "option `mode` = \"c\": expected choice a | b",
            ),
            (
                r#"{"on": 1}"#,
                "option `on` = 1: expected bool true | false",
            ),
            (
                r#"{"nope": 1}"#,
                "unknown option `nope` (known: n, x, mode, seed, on)",
            ),
        ] {
            let e = parse(json).unwrap_err().to_string();
            assert_eq!(e, want, "for {json}");
        }
    }

    #[test]
    fn describe_lists_type_default_and_allowed_values() {
        let d = describe(TABLE);
        assert_eq!(d[0].kind, "integer");
        assert_eq!(d[0].default, Value::from(3));
        assert_eq!(d[0].allowed, "1..=9");
        assert_eq!(d[3].default, Value::Null);
    }

    #[test]
    fn null_leaves_an_option_at_its_default() {
        const T: &[OptionDef] = &[OptionDef::new("trace", Kind::OptText, "a trace file")];
        let mut m = Map::new();
        m.insert("trace".into(), Value::Null);
        let o = Options::from_map(T, &m).unwrap();
        assert!(!o.is_set("trace"));
        assert_eq!(o.opt_str("trace"), None);
    }

    /// `--option actions=16` reaches the bridge as a JSON number; a choice named "16" takes it.
    #[test]
    fn a_choice_is_named_by_its_text_even_when_it_arrives_as_a_number() {
        const T: &[OptionDef] = &[OptionDef::new(
            "actions",
            Kind::choice("7", &["7", "16"]),
            "action set",
        )];
        let mut m = Map::new();
        m.insert("actions".into(), serde_json::json!(16));
        assert_eq!(Options::from_map(T, &m).unwrap().str("actions"), "16");
        m.insert("actions".into(), serde_json::json!(15));
        let e = Options::from_map(T, &m).unwrap_err().to_string();
        assert!(e.contains("`actions` = 15") && e.contains("7 | 16"), "{e}");
    }
}
