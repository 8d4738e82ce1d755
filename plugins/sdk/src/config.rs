//! The common part of the JSON config the host passes to `create`.

use serde::Deserialize;

use crate::BridgeError;
pub use crate::spec::SlotDriver as Driver;

/// `{"players": ["host", "expert"], "auto_reset": false, "options": {..}}`.
///
/// `players` names, in game order, who drives each slot: `"host"`, `"external"` or the name of a
/// bot of this bridge. Missing means the bridge's default line-up. `options` is bridge-specific.
#[derive(Debug, Clone, Default)]
pub struct Config {
    pub players: Option<Vec<Driver>>,
    pub auto_reset: bool,
    pub options: serde_json::Map<String, serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    #[serde(default)]
    players: Option<Vec<String>>,
    #[serde(default)]
    auto_reset: bool,
    #[serde(default)]
    options: serde_json::Map<String, serde_json::Value>,
}

impl Config {
    /// Parse the host's config bytes; an empty input is the default config.
    pub fn parse(bytes: &[u8]) -> Result<Config, BridgeError> {
        if bytes.iter().all(u8::is_ascii_whitespace) {
            return Ok(Config::default());
        }
        let raw: RawConfig =
            serde_json::from_slice(bytes).map_err(|e| BridgeError(format!("config JSON: {e}")))?;
        let players = raw.players.map(|names| {
            names
                .into_iter()
                .map(|n| match n.as_str() {
                    "host" => Driver::Host,
                    "external" => Driver::External,
                    _ => Driver::Bridge(n),
                })
                .collect()
        });
        Ok(Config {
            players,
            auto_reset: raw.auto_reset,
            options: raw.options,
        })
    }

    /// Typed option `key`, or `default` when absent; a wrong type is an error naming the key.
    pub fn option<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
        default: T,
    ) -> Result<T, BridgeError> {
        match self.options.get(key) {
            None => Ok(default),
            Some(v) => serde_json::from_value(v.clone())
                .map_err(|e| BridgeError(format!("option `{key}` = {v}: {e}"))),
        }
    }

    /// Refuse options outside `known`, naming the first unknown one.
    pub fn check_known_options(&self, known: &[&str]) -> Result<(), BridgeError> {
        match self.options.keys().find(|k| !known.contains(&k.as_str())) {
            Some(k) => Err(BridgeError(format!(
                "unknown option `{k}` (known: {})",
                known.join(", ")
            ))),
            None => Ok(()),
        }
    }
}
