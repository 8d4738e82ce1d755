//! Bridge options (`--option key=value`, `--map`), validated at `create`.

use bot_host_sdk::{BridgeError, Config};

use crate::units::{ConflictStrategy, UnitTypeTable};

pub const KNOWN: &[&str] = &[
    "map",
    "utt",
    "max_cycles",
    "partial_obs",
    "conflicts",
    "cost",
    "trace",
    "serve",
    "margin_ms",
    "skip_busy",
];

/// What `describe().options` says about each option.
pub fn describe() -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    let mut put = |k: &str, v: &str| {
        m.insert(k.into(), v.into());
    };
    put(
        "map",
        "string: a built-in map name or a map XML file (default bases8x8)",
    );
    put(
        "utt",
        "int 1|2: unit type table version (default 2, finetuned)",
    );
    put(
        "max_cycles",
        "int: cycles until the game is a draw (default 5000)",
    );
    put(
        "partial_obs",
        "bool: hide cells outside own sight radius (default false)",
    );
    put(
        "conflicts",
        "string cancel_both|alternating: move conflicts (default cancel_both)",
    );
    put(
        "cost",
        "string unit_lost|hp_lost: per-step safety cost (default unit_lost)",
    );
    put(
        "trace",
        "string: file to write one engine-JSON state line per cycle",
    );
    put(
        "serve",
        "object {host, port}: play inside the real engine through SocketAI",
    );
    put(
        "skip_busy",
        "bool: native mode plays on through cycles in which no host unit can be given anything \
         but NONE, so a step is one decision (default false: a step is one cycle)",
    );
    put(
        "margin_ms",
        "int: serve reply deadline = budget - margin (default 15)",
    );
    m
}

/// Which per-step cost is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostKind {
    UnitLost,
    HpLost,
}

#[derive(Debug, Clone)]
pub struct Options {
    pub map: String,
    pub utt: UnitTypeTable,
    pub max_cycles: i32,
    pub partial_obs: bool,
    pub cost: CostKind,
    pub trace: Option<String>,
    pub serve: Option<(String, u16)>,
    pub margin_ms: u64,
    /// Native mode: a step runs on until a host unit has a choice (see `describe`).
    pub skip_busy: bool,
}

impl Options {
    pub fn parse(config: &Config) -> Result<Options, BridgeError> {
        config.check_known_options(KNOWN)?;
        let map: String = config.option("map", crate::map::DEFAULT_MAP.to_owned())?;
        let version: u8 = config.option("utt", 2)?;
        if version != 1 && version != 2 {
            return Err(BridgeError(format!(
                "option `utt` = {version}: valid values are 1 and 2"
            )));
        }
        let mut utt = UnitTypeTable::new(version);
        let conflicts: String = config.option("conflicts", "cancel_both".to_owned())?;
        utt.conflicts = match conflicts.as_str() {
            "cancel_both" => ConflictStrategy::CancelBoth,
            "alternating" => ConflictStrategy::Alternating,
            o => {
                return Err(BridgeError(format!(
                    "option `conflicts` = {o}: valid values are cancel_both, alternating"
                )));
            }
        };
        let max_cycles: i32 = config.option("max_cycles", 5000)?;
        if max_cycles < 1 {
            return Err(BridgeError(format!(
                "option `max_cycles` = {max_cycles}: must be >= 1"
            )));
        }
        let cost: String = config.option("cost", "unit_lost".to_owned())?;
        let cost = match cost.as_str() {
            "unit_lost" => CostKind::UnitLost,
            "hp_lost" => CostKind::HpLost,
            o => {
                return Err(BridgeError(format!(
                    "option `cost` = {o}: valid values are unit_lost, hp_lost"
                )));
            }
        };
        let serve = match config.options.get("serve") {
            None | Some(serde_json::Value::Null) => None,
            Some(v) => {
                let host = v
                    .get("host")
                    .and_then(|h| h.as_str())
                    .unwrap_or("127.0.0.1")
                    .to_owned();
                let port = v.get("port").and_then(|p| p.as_u64()).unwrap_or(9898);
                let port = u16::try_from(port).map_err(|_| {
                    BridgeError(format!("option `serve`: port {port} is not 0..=65535"))
                })?;
                Some((host, port))
            }
        };
        Ok(Options {
            map,
            utt,
            max_cycles,
            partial_obs: config.option("partial_obs", false)?,
            cost,
            trace: config.option("trace", None)?,
            serve,
            margin_ms: config.option("margin_ms", 15)?,
            skip_busy: config.option("skip_busy", false)?,
        })
    }
}
