//! Bridge options (`--option key=value`, `--map`): one table ([`OPTIONS`]) gives both what
//! `describe` lists and the parser; [`Options::parse`] adds what the table cannot check (the
//! `serve` object). The map is resolved (built-in name or file) when the pool is created.

use bot_host_sdk::options::{self, Kind, OptionDef};
use bot_host_sdk::{BridgeError, Config};

use crate::units::{ConflictStrategy, UnitTypeTable};

/// Every option of the bridge: name, type with default and allowed values, meaning.
pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "map",
        Kind::text(crate::map::DEFAULT_MAP),
        "a built-in map name or a map XML file",
    ),
    OptionDef::new(
        "utt",
        Kind::int(2, 1, 2),
        "unit type table version (2 = finetuned)",
    ),
    OptionDef::new(
        "max_cycles",
        Kind::int(5000, 1, i32::MAX as i64),
        "cycles until the game is a draw",
    ),
    OptionDef::new(
        "partial_obs",
        Kind::bool(false),
        "hide cells outside own sight radius",
    ),
    OptionDef::new(
        "conflicts",
        Kind::choice("cancel_both", &["cancel_both", "alternating"]),
        "how same-cycle move conflicts are resolved",
    ),
    OptionDef::new(
        "cost",
        Kind::choice("unit_lost", &["unit_lost", "hp_lost"]),
        "per-step safety cost: own units lost, or own hit points lost",
    ),
    OptionDef::new(
        "trace",
        Kind::OptText,
        "file to write one engine-JSON state line per cycle",
    ),
    OptionDef::new(
        "serve",
        Kind::Json {
            shape: "{\"host\": string (default 127.0.0.1), \"port\": 0..=65535 (default 9898)}",
        },
        "play inside the real engine through SocketAI",
    ),
    OptionDef::new(
        "margin_ms",
        Kind::int(15, 0, i64::MAX),
        "serve reply deadline = budget - margin, in milliseconds",
    ),
    OptionDef::new(
        "skip_busy",
        Kind::bool(false),
        "native mode plays on through cycles in which no host unit can be given anything but \
         NONE, so a step is one decision (false: a step is one cycle)",
    ),
];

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
    /// Native mode: a step runs on until a host unit has a choice (see `OPTIONS`).
    pub skip_busy: bool,
}

impl Options {
    pub fn parse(config: &Config) -> Result<Options, BridgeError> {
        let o = options::Options::parse(OPTIONS, config)?;
        // The table bounds `utt` to 1..=2, `max_cycles` to i32 and `margin_ms` to >= 0.
        let mut utt = UnitTypeTable::new(o.int("utt") as u8);
        utt.conflicts = match o.str("conflicts") {
            "alternating" => ConflictStrategy::Alternating,
            _ => ConflictStrategy::CancelBoth,
        };
        let cost = match o.str("cost") {
            "hp_lost" => CostKind::HpLost,
            _ => CostKind::UnitLost,
        };
        // Missing fields take their defaults, as before the table.
        let serve = match o.value("serve") {
            serde_json::Value::Null => None,
            v => {
                let host = v
                    .get("host")
                    .and_then(|h| h.as_str())
                    .unwrap_or("127.0.0.1")
                    .to_owned();
                let port = v.get("port").and_then(|p| p.as_u64()).unwrap_or(9898);
                let port = u16::try_from(port).map_err(|_| {
                    BridgeError(format!(
                        "option `serve` = {v}: port {port} is outside 0..=65535"
                    ))
                })?;
                Some((host, port))
            }
        };
        Ok(Options {
            map: o.str("map").to_owned(),
            utt,
            max_cycles: o.int("max_cycles") as i32,
            partial_obs: o.bool("partial_obs"),
            cost,
            trace: o.opt_str("trace").map(str::to_owned),
            serve,
            margin_ms: o.int("margin_ms") as u64,
            skip_busy: o.bool("skip_busy"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(options: &str) -> Result<Options, String> {
        let c = Config::parse(format!(r#"{{"options": {options}}}"#).as_bytes()).unwrap();
        Options::parse(&c).map_err(|e| e.0)
    }

    /// Protects the documented defaults.
    #[test]
    fn defaults() {
        let o = parse("{}").unwrap();
        assert_eq!(o.map, crate::map::DEFAULT_MAP);
        assert_eq!((o.utt.version, o.max_cycles, o.margin_ms), (2, 5000, 15));
        assert!(!o.partial_obs && !o.skip_busy);
        assert_eq!(o.utt.conflicts, ConflictStrategy::CancelBoth);
        assert_eq!(o.cost, CostKind::UnitLost);
        assert_eq!((o.trace, o.serve), (None, None));
        let o = parse(r#"{"serve": {"port": 7}}"#).unwrap();
        assert_eq!(o.serve, Some(("127.0.0.1".into(), 7)));
    }

    /// Protects the error contract: a bad value names the option, the value and what is
    /// allowed, whether the table or the bridge refuses it.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (options, want) in [
            (r#"{"utt": 3}"#, "option `utt` = 3: expected integer 1..=2"),
            (
                r#"{"max_cycles": 0}"#,
                "option `max_cycles` = 0: expected integer 1..=2147483647",
            ),
            (
                r#"{"conflicts": "x"}"#,
                "option `conflicts` = \"x\": expected choice cancel_both | alternating",
            ),
            (
                r#"{"cost": "hp"}"#,
                "option `cost` = \"hp\": expected choice unit_lost | hp_lost",
            ),
            (
                r#"{"margin_ms": -1}"#,
                "option `margin_ms` = -1: expected integer 0..=9223372036854775807",
            ),
            (
                r#"{"trace": 5}"#,
                "option `trace` = 5: expected string any string",
            ),
            (
                r#"{"serve": {"port": 70000}}"#,
                "option `serve` = {\"port\":70000}: port 70000 is outside 0..=65535",
            ),
        ] {
            assert_eq!(parse(options).unwrap_err(), want, "for {options}");
        }
        let e = parse(r#"{"bogus": 1}"#).unwrap_err();
        assert!(
            e.starts_with("unknown option `bogus` (known: map, utt, "),
            "{e}"
        );
    }
}
