//! Hyperparameters: a JSON object of overrides merged over an algorithm's defaults, refusing
//! unknown keys, ill-typed values and values out of range by name ([`Hyper`]).

use serde::{Serialize, de::DeserializeOwned};
use serde_json::{Map, Value};

use crate::LearnError;

/// An algorithm's hyperparameters: serialisable with a default for every field (the defaults
/// are the algorithm's sources'), and range checks.
pub trait Hyper: Serialize + DeserializeOwned + Default {
    /// The algorithm they are for (its registered name).
    const ALGORITHM: &'static str;

    /// Each check as `(holds, what must hold)`, in the order they are reported.
    fn checks(&self) -> Vec<(bool, &'static str)> {
        Vec::new()
    }

    /// The defaults with `overrides` merged over them, refused by name where a key is
    /// unknown, a value ill-typed or a check fails.
    fn from_overrides(overrides: &Map<String, Value>) -> Result<Self, LearnError> {
        let h: Self = merge(Self::ALGORITHM, &Self::default(), overrides)?;
        match h.checks().into_iter().find(|(holds, _)| !holds) {
            Some((_, what)) => Err(LearnError::Hyper {
                algo: Self::ALGORITHM,
                what: what.to_owned(),
            }),
            None => Ok(h),
        }
    }

    /// Every hyperparameter with its default, as JSON.
    fn defaults() -> Value {
        serde_json::to_value(Self::default()).unwrap_or(Value::Null)
    }
}

/// `defaults` with every key of `overrides` replaced.
fn merge<T: Serialize + DeserializeOwned>(
    algo: &'static str,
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
