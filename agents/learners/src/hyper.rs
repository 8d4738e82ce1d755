//! Hyperparameter overrides: a JSON object merged over an algorithm's defaults, refusing
//! unknown keys and ill-typed values by name.

use serde::{Serialize, de::DeserializeOwned};
use serde_json::{Map, Value};

use crate::{Algo, LearnError};

/// `defaults` with every key of `overrides` replaced.
pub(crate) fn merge<T: Serialize + DeserializeOwned>(
    algo: Algo,
    defaults: &T,
    overrides: &Map<String, Value>,
) -> Result<T, LearnError> {
    let err = |what: String| LearnError::Hyper { algo, what };
    let Ok(Value::Object(base)) = serde_json::to_value(defaults) else {
        return Err(err("defaults are not a JSON object".into()));
    };
    let mut merged = base.clone();
    for (k, v) in overrides {
        if !base.contains_key(k) {
            let mut valid: Vec<&str> = base.keys().map(String::as_str).collect();
            valid.sort_unstable();
            return Err(err(format!(
                "unknown hyperparameter `{k}` (valid: {})",
                valid.join(", ")
            )));
        }
        let mut alone = base.clone();
        alone.insert(k.clone(), v.clone());
        if let Err(e) = serde_json::from_value::<T>(Value::Object(alone)) {
            return Err(err(format!("`{k}` = {v}: {e} (default {})", base[k])));
        }
        merged.insert(k.clone(), v.clone());
    }
    serde_json::from_value(Value::Object(merged)).map_err(|e| err(e.to_string()))
}

/// Refuse a value outside its range, naming it.
pub(crate) fn check(algo: Algo, ok: bool, what: &str) -> Result<(), LearnError> {
    if ok {
        Ok(())
    } else {
        Err(LearnError::Hyper {
            algo,
            what: what.to_owned(),
        })
    }
}

/// Parse a `key=value` override (for a CLI's `--set`): the value as JSON (`0.001`, `true`,
/// `[32, 64]`, `null`), else as a string.
pub fn parse_override(s: &str) -> Option<(String, Value)> {
    let (k, v) = s.split_once('=')?;
    let k = k.trim();
    if k.is_empty() {
        return None;
    }
    let v = v.trim();
    let value = serde_json::from_str(v).unwrap_or_else(|_| Value::String(v.to_owned()));
    Some((k.to_owned(), value))
}
