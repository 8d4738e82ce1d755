//! The common part of the JSON config the host passes to `create`.

use serde::Deserialize;

use crate::BridgeError;
pub use crate::spec::SlotDriver as Driver;

/// `{"players": ["host", "expert"], "stand_ins": ["rules", null], "auto_reset": false,
/// "options": {..}}`.
///
/// `players` names, in game order, who drives each slot: `"host"`, `"external"` or the name of a
/// bot of this bridge. Missing means the bridge's default line-up. `stand_ins` (ABI 2, optional)
/// names, per slot, a bot of this bridge that plays a *host* slot whenever the host delegates
/// its action row ([`crate::abi::ACTION_DELEGATE`]). `options` is bridge-specific.
#[derive(Debug, Clone, Default)]
pub struct Config {
    pub players: Option<Vec<Driver>>,
    /// Empty, or one entry per slot of `players`.
    pub stand_ins: Vec<Option<String>>,
    pub auto_reset: bool,
    pub options: serde_json::Map<String, serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    #[serde(default)]
    players: Option<Vec<String>>,
    #[serde(default)]
    stand_ins: Vec<Option<String>>,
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
        let players: Option<Vec<Driver>> = raw.players.map(|names| {
            names
                .into_iter()
                .map(|n| match n.as_str() {
                    "host" => Driver::Host,
                    "external" => Driver::External,
                    _ => Driver::Bridge(n),
                })
                .collect()
        });
        if !raw.stand_ins.is_empty() {
            let Some(players) = &players else {
                return Err(BridgeError::new(
                    "config `stand_ins` needs an explicit `players` line-up",
                ));
            };
            if raw.stand_ins.len() != players.len() {
                return Err(BridgeError(format!(
                    "config `stand_ins` has {} entries for {} players",
                    raw.stand_ins.len(),
                    players.len()
                )));
            }
            for (slot, (s, d)) in raw.stand_ins.iter().zip(players).enumerate() {
                if s.is_some() && *d != Driver::Host {
                    return Err(BridgeError(format!(
                        "config `stand_ins`: slot {slot} is not a host slot, only host slots \
                         can have a stand-in bot"
                    )));
                }
            }
        }
        Ok(Config {
            players,
            stand_ins: raw.stand_ins,
            auto_reset: raw.auto_reset,
            options: raw.options,
        })
    }

    /// The stand-in bot of slot `player`, if the config names one.
    pub fn stand_in(&self, player: usize) -> Option<&str> {
        self.stand_ins.get(player).and_then(|s| s.as_deref())
    }

    /// The bridge bot that plays slot `player` of line-up `players`: the slot's own bot, or
    /// the stand-in of a host slot. A bridge builds one bot for every slot that has one.
    pub fn bot_of<'a>(&'a self, players: &'a [Driver], player: usize) -> Option<&'a str> {
        match players.get(player)? {
            Driver::Bridge(name) => Some(name),
            Driver::Host => self.stand_in(player),
            Driver::External => None,
        }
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
