//! Bridge options (`--option key=value`, `--map`): one table ([`OPTIONS`]) gives both what
//! `describe` lists and the parser; [`ElfOptions::from_config`] adds the checks a table cannot
//! express (a map file that must load, `latest_start` within `max_tick`).

use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::{BridgeError, Config};

use crate::bots::{BOT_NAMES, BotKind};
use crate::game::Rules;
use crate::mapfile;
use crate::matchup::{Backup, MapSource, MaskKind};
use crate::observation::FeatureSet;

/// The safety cost reported per host slot and step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostKind {
    /// Own units (not resource fields) lost this step.
    UnitsLost,
    /// Own hit points lost this step, divided by 100.
    HpLost,
    None,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ElfOptions {
    pub frame_skip: i32,
    pub bot_frame_skip: i32,
    pub map: MapSource,
    pub map_name: String,
    pub features: FeatureSet,
    pub fow: bool,
    pub cheat: bool,
    pub mask: MaskKind,
    pub cost: CostKind,
    pub rules: Rules,
    pub backup: Option<Backup>,
}

const TICKS: i64 = i32::MAX as i64;

/// Every option of the bridge: name, type with default and allowed values, meaning.
pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "frame_skip",
        Kind::int(50, 1, TICKS),
        "ticks per env step; the host and `random` decide once per step (ELF's learner uses 50)",
    ),
    OptionDef::new(
        "bot_frame_skip",
        Kind::int(20, 1, TICKS),
        "`simple`, `hitandrun` and `rangerush` decide every N ticks (ELF trains against AI_SIMPLE with 20)",
    ),
    OptionDef::new(
        "max_tick",
        Kind::int(30_000, 1, TICKS),
        "the game is cut after this many ticks, a draw (truncated)",
    ),
    OptionDef::new(
        "map",
        Kind::text("generated"),
        "\"generated\" (ELF's seeded random map) or a path to a map file",
    ),
    OptionDef::new(
        "starting_units",
        Kind::bool(true),
        "the generated map adds ELF's random starting workers, barracks and troops",
    ),
    OptionDef::new(
        "features",
        Kind::choice("basic", &["basic", "history", "prev_seen"]),
        "observation planes: basic (13), history (ELF's 22) or prev_seen (35, with fog memory)",
    ),
    OptionDef::new(
        "fow",
        Kind::bool(true),
        "enemy units appear in the observation only when in sight",
    ),
    OptionDef::new(
        "cheat",
        Kind::bool(true),
        "as in ELF, the rule actor behind the nine actions (for every player) sees all enemy \
         units and knows the enemy base; false = only what the player sees (the enemy base once \
         seen, else a guess: the point mirror of its own base) and attacks into the fog drop",
    ),
    OptionDef::new(
        "mask",
        Kind::choice("effective", &["effective", "all"]),
        "effective: an action is legal when it would give an order; all: all nine always legal, \
         as ELF; also what `random` draws from",
    ),
    OptionDef::new(
        "cost",
        Kind::choice("units_lost", &["units_lost", "hp_lost", "none"]),
        "the per-step safety cost of each host slot: units lost, hit points lost / 100, or none",
    ),
    OptionDef::new(
        "int_range_check",
        Kind::bool(false),
        "compatibility with ELF's integer-truncated attack range test (melee hits from up to \
         sqrt(2))",
    ),
    OptionDef::new(
        "stall_limit",
        Kind::float(250.0, 0.0, f64::INFINITY),
        "end the game, truncated, when this many moves failed in 30 ticks (ELF's game error); \
         0 = never",
    ),
    OptionDef::new(
        "latest_start",
        Kind::float(0.0, 0.0, f64::INFINITY),
        "ELF's curriculum (MixedAI), 0 = off: from the second game of an env on, `backup` plays \
         the host seats up to a tick drawn from 0..=latest_start (at most max_tick), then the \
         host takes over (its first observation)",
    ),
    OptionDef::new(
        "latest_start_decay",
        Kind::float(0.7, 0.0, 1.0),
        "latest_start is multiplied by it after every game of an env (ELF's 0.7)",
    ),
    OptionDef::new(
        "backup",
        Kind::choice("simple", &BOT_NAMES),
        "who plays the host seats before latest_start's tick (ELF's: simple)",
    ),
];

impl ElfOptions {
    pub fn from_config(config: &Config) -> Result<Self, BridgeError> {
        let o = Options::parse(OPTIONS, config)?;
        // The table bounds these to 1..=i32::MAX.
        let frame_skip = o.int("frame_skip") as i32;
        let bot_frame_skip = o.int("bot_frame_skip") as i32;
        let max_tick = o.int("max_tick") as i32;
        let map_name = o.str("map").to_string();
        let map = if map_name == "generated" {
            MapSource::Generated {
                starting_units: o.bool("starting_units"),
            }
        } else {
            MapSource::Fixed(
                mapfile::load(&map_name).map_err(|e| BridgeError(format!("option `map`: {e}")))?,
            )
        };
        let features = FeatureSet::from_name(o.str("features")).expect("a choice of the table");
        let mask = match o.str("mask") {
            "all" => MaskKind::All,
            _ => MaskKind::Effective,
        };
        let cost = match o.str("cost") {
            "hp_lost" => CostKind::HpLost,
            "none" => CostKind::None,
            _ => CostKind::UnitsLost,
        };
        let latest_start = o.float("latest_start");
        if latest_start > f64::from(max_tick) {
            return Err(BridgeError(format!(
                "option `latest_start` = {latest_start}: must be a tick from 0 to max_tick \
                 ({max_tick})"
            )));
        }
        let bot = BotKind::from_name(o.str("backup")).expect("a choice of the table");
        let backup = (latest_start > 0.0).then_some(Backup {
            bot,
            latest_start: latest_start as f32,
            decay: o.float("latest_start_decay") as f32,
        });
        Ok(ElfOptions {
            backup,
            frame_skip,
            bot_frame_skip,
            map,
            map_name,
            features,
            fow: o.bool("fow"),
            cheat: o.bool("cheat"),
            mask,
            cost,
            rules: Rules {
                max_tick,
                int_range_check: o.bool("int_range_check"),
                know_all: true,
                stall_limit: o.float("stall_limit") as f32,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(options: &str) -> Result<ElfOptions, String> {
        let c = Config::parse(format!(r#"{{"options": {options}}}"#).as_bytes()).unwrap();
        ElfOptions::from_config(&c).map_err(|e| e.0)
    }

    /// Protects the documented defaults: ELF's learner settings against AI_SIMPLE.
    #[test]
    fn defaults_are_elfs_training_settings() {
        let o = parse("{}").unwrap();
        assert_eq!((o.frame_skip, o.bot_frame_skip), (50, 20));
        assert_eq!(o.rules.max_tick, 30_000);
        assert_eq!(o.rules.stall_limit, 250.0);
        assert!(!o.rules.int_range_check);
        assert_eq!(
            o.map,
            MapSource::Generated {
                starting_units: true
            }
        );
        assert_eq!(o.features, FeatureSet::Basic);
        assert!(o.fow && o.cheat);
        assert_eq!((o.mask, o.cost), (MaskKind::Effective, CostKind::UnitsLost));
        assert_eq!(o.backup, None);
        let d = bot_host_sdk::options::describe(OPTIONS);
        assert_eq!(d.len(), 15);
        assert_eq!(d[0].default, serde_json::json!(50));
    }

    /// Protects the error contract: a bad value names the option, the value and what is
    /// allowed, whether the table or the bridge refuses it.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (options, want) in [
            (
                r#"{"frame_skip": 0}"#,
                "option `frame_skip` = 0: expected integer 1..=2147483647",
            ),
            (
                r#"{"features": "all"}"#,
                "option `features` = \"all\": expected choice basic | history | prev_seen",
            ),
            (
                r#"{"latest_start_decay": 1.5}"#,
                "option `latest_start_decay` = 1.5: expected number 0..=1",
            ),
            (
                r#"{"stall_limit": -1}"#,
                "option `stall_limit` = -1: expected number 0..=inf",
            ),
            (
                r#"{"backup": "rusher"}"#,
                "option `backup` = \"rusher\": expected choice simple | hitandrun | random | rangerush",
            ),
            (
                r#"{"latest_start": 40000}"#,
                "option `latest_start` = 40000: must be a tick from 0 to max_tick (30000)",
            ),
        ] {
            assert_eq!(parse(options).unwrap_err(), want, "for {options}");
        }
        let e = parse(r#"{"colour": 1}"#).unwrap_err();
        assert!(
            e.starts_with("unknown option `colour` (known: frame_skip, "),
            "{e}"
        );
    }
}
