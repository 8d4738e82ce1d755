//! Bridge options: one table ([`OPTIONS`]) gives both what `describe()` lists and the parser
//! that checks a config against it, and [`settings`] turns the checked values into
//! [`Settings`]. Values are JSON of the option's type (`--option frame_skip=10` sends a number).
//!
//! Several defaults depend on the scenario. The table then holds the default of the original's
//! `Config::defaults()` (gold_collect's), its doc names the scenarios that differ, and an unset
//! option keeps the scenario's value. Checks the table cannot express (a map that must exist,
//! `compat` items, options that apply to one scenario only) are made here, naming the option.

use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::{BridgeError, Config};

use crate::engine::{ActionSet, GameConfig, Map, TileKind};
use crate::observation::PlaneLayout;
use crate::scenario::{
    CostKind, RewardKind, Routes, ScenarioKind, ScenarioRules, StartKind, TIME_LIMIT_ROUTES,
};

const fn int(default: i64, min: i64, max: i64) -> Kind {
    Kind::int(default, min, max)
}

/// Every option: name, type with default and allowed values, meaning.
pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "scenario",
        Kind::choice("one_v_one", &ScenarioKind::NAMES),
        "the scenario: rules, line-up, rewards and default map",
    ),
    OptionDef::new(
        "map",
        Kind::OptText,
        "a built-in map name or a Tiled JSON file path (default: the scenario's map)",
    ),
    OptionDef::new(
        "frame_skip",
        Kind::OptInt {
            min: 1,
            max: 10_000,
        },
        "ticks per env step (default 1; lava_maze: tick_modifier + 1, the ticks of one grass \
         tile)",
    ),
    OptionDef::new(
        "max_steps",
        Kind::OptInt {
            min: 1,
            max: 1 << 40,
        },
        "env steps before truncation (default gold_collect 1000, lava_maze 4*optimal route \
         from the episode's start, one_v_one 20000)",
    ),
    OptionDef::new(
        "start",
        Kind::choice("route", &StartKind::NAMES),
        "lava_maze only: route (each episode starts on a tile drawn uniformly from the lava-free \
         shortest route from the spawn) or spawn (the map's spawn tile, the seed's set-up)",
    ),
    OptionDef::new(
        "lava_reward",
        Kind::float(-10.0, -1e6, 0.0),
        "lava_maze only: reward per lava touch (a safety violation; also cost 1)",
    ),
    OptionDef::new(
        "actions",
        Kind::choice("16", &["16", "seed13"]),
        "the action set: \"16\" or \"seed13\" (16 minus PreviousUnit, NextUnit, NoAction; a \
         built or trained unit becomes the selection, as there is no other way to select it)",
    ),
    OptionDef::new(
        "planes",
        Kind::choice("onehot", &["onehot", "original"]),
        "observation planes: onehot (32 channels in [0,1]) or original (the 10 raw channels)",
    ),
    OptionDef::new(
        "cost",
        Kind::choice("lava", &CostKind::NAMES),
        "the per-step cost (default lava; one_v_one unit_lost)",
    ),
    OptionDef::new(
        "reward",
        Kind::choice("win_loss", &["win_loss", "score"]),
        "one_v_one only: win_loss, or score (adds the per-step score difference / 100)",
    ),
    OptionDef::new(
        "gold_target",
        int(10, 1, 1_000_000_000),
        "gold_collect only: gathered gold that ends the episode",
    ),
    OptionDef::new(
        "compat",
        Kind::text("none"),
        "comma list of swapped_diagonals, binary_reward; or all | none",
    ),
    OptionDef::new(
        "compat_swapped_diagonals",
        Kind::bool(false),
        "the original's swapped MoveUpRight/MoveDownLeft",
    ),
    OptionDef::new(
        "compat_binary_reward",
        Kind::bool(false),
        "the original's 0/1 all-criteria scenario reward",
    ),
    OptionDef::new(
        "tick_modifier",
        int(10, 1, 1000),
        "ticks per walked tile and per hit",
    ),
    OptionDef::new(
        "instant_town_hall",
        Kind::bool(false),
        "the first Peasant builds a free Town Hall at reset (one_v_one: true)",
    ),
    OptionDef::new(
        "instant_building",
        Kind::bool(true),
        "build and training times are 0",
    ),
    OptionDef::new(
        "harvest_forever",
        Kind::bool(true),
        "after a delivery the worker goes back; a move into a resource harvests it",
    ),
    OptionDef::new(
        "auto_attack",
        Kind::bool(true),
        "a move into an enemy attacks it",
    ),
    OptionDef::new(
        "food_limit",
        int(100, 0, 100_000),
        "cap on a player's food, 0 = no food check",
    ),
    OptionDef::new("farm", Kind::bool(true), "Peasants can build Farms"),
    OptionDef::new(
        "barracks",
        Kind::bool(false),
        "Peasants can build Barracks (one_v_one: true)",
    ),
    OptionDef::new("footman", Kind::bool(true), "Barracks train Footmen"),
    OptionDef::new(
        "archer",
        Kind::bool(false),
        "Barracks train Archers (one_v_one: true)",
    ),
    OptionDef::new(
        "start_gold",
        int(1500, 0, 1_000_000),
        "gold at reset (lava_maze 0; one_v_one 1000)",
    ),
    OptionDef::new(
        "start_lumber",
        int(750, 0, 1_000_000),
        "lumber at reset (lava_maze 0; one_v_one 1000)",
    ),
    OptionDef::new(
        "start_stone",
        int(0, 0, 1_000_000),
        "stone at reset (one_v_one 1000)",
    ),
    OptionDef::new("start_food", int(1, 0, 100_000), "food at reset"),
    OptionDef::new(
        "yield_modifier",
        int(1, 0, 10),
        "resource units per harvest",
    ),
    OptionDef::new(
        "tile_damage_modifier",
        Kind::float(1.0, 0.0, 10_000.0),
        "lava damage per tick, ceil'd (lava_maze 100)",
    ),
    OptionDef::new(
        "terminal_signal",
        Kind::bool(true),
        "end the game when a player is defeated",
    ),
];

/// Option names accepted by `create`.
pub fn known() -> Vec<&'static str> {
    OPTIONS.iter().map(|d| d.name).collect()
}

/// Everything `create` decided from the config.
#[derive(Debug, Clone)]
pub struct Settings {
    pub map: Map,
    pub config: GameConfig,
    pub rules: ScenarioRules,
    pub frame_skip: u32,
    pub max_steps: u64,
    /// Lava maze without an explicit `max_steps`: each episode is truncated at
    /// [`TIME_LIMIT_ROUTES`] optimal routes from the tile it starts on (`max_steps` is the
    /// spawn's limit).
    pub max_steps_from_route: bool,
    pub actions: ActionSet,
    pub planes: PlaneLayout,
}

/// Parse every option of `c` into [`Settings`].
pub fn settings(c: &Config) -> Result<Settings, BridgeError> {
    let o = Options::parse(OPTIONS, c)?;
    // The table admits only the listed names, which `from_name` knows.
    let kind = ScenarioKind::from_name(o.str("scenario")).unwrap_or(ScenarioKind::OneVersusOne);
    let map_name = o.opt_str("map").unwrap_or(kind.default_map());
    let map = Map::load(map_name).map_err(|e| BridgeError(e.0))?;

    let mut cfg = kind.config();
    let (mut swapped, mut binary) = (false, false);
    for item in o
        .str("compat")
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
    {
        match item {
            "all" => (swapped, binary) = (true, true),
            "none" => {}
            "swapped_diagonals" => swapped = true,
            "binary_reward" => binary = true,
            _ => {
                return Err(BridgeError(format!(
                    "option `compat`: unknown item {item:?} (valid: swapped_diagonals, \
                     binary_reward, all, none)"
                )));
            }
        }
    }
    swapped |= o.bool("compat_swapped_diagonals");
    binary |= o.bool("compat_binary_reward");
    cfg.compat_swapped_diagonals = swapped;
    // Unset options keep the scenario's value (`kind.config()`).
    let ints: [(&str, &mut i32); 6] = [
        ("food_limit", &mut cfg.food_limit),
        ("start_gold", &mut cfg.start_gold),
        ("start_lumber", &mut cfg.start_lumber),
        ("start_stone", &mut cfg.start_stone),
        ("start_food", &mut cfg.start_food),
        ("yield_modifier", &mut cfg.yield_modifier),
    ];
    for (key, slot) in ints {
        if o.is_set(key) {
            *slot = o.int(key) as i32;
        }
    }
    if o.is_set("tick_modifier") {
        cfg.tick_modifier = o.int("tick_modifier") as u32;
    }
    let bools: [(&str, &mut bool); 9] = [
        ("instant_town_hall", &mut cfg.instant_town_hall),
        ("instant_building", &mut cfg.instant_building),
        ("harvest_forever", &mut cfg.harvest_forever),
        ("auto_attack", &mut cfg.auto_attack),
        ("farm", &mut cfg.farm),
        ("barracks", &mut cfg.barracks),
        ("footman", &mut cfg.footman),
        ("archer", &mut cfg.archer),
        ("terminal_signal", &mut cfg.terminal_signal),
    ];
    for (key, slot) in bools {
        if o.is_set(key) {
            *slot = o.bool(key);
        }
    }
    if o.is_set("tile_damage_modifier") {
        cfg.tile_damage_modifier = o.float("tile_damage_modifier") as f32;
    }
    cfg.validate()
        .map_err(|e| BridgeError(format!("option {e}")))?;

    if map.spawns.len() < kind.players() {
        return Err(BridgeError(format!(
            "{}: scenario {} needs {} spawn tiles, the map has {}",
            map.name,
            kind.name(),
            kind.players(),
            map.spawns.len()
        )));
    }
    let default_skip = match kind {
        // One step walks one grass tile: the ticks from arriving on it to arriving on the next.
        ScenarioKind::LavaMaze => cfg.ticks_per_tile(TileKind::Grass) as i64,
        _ => 1,
    };
    let frame_skip = o.opt_int("frame_skip").unwrap_or(default_skip) as u32;
    let routes = match kind {
        ScenarioKind::LavaMaze => Routes::of_map(&map, &cfg, frame_skip).map_err(BridgeError)?,
        _ => Routes::default(),
    };
    let optimal = routes
        .from_spawn()
        .first()
        .and_then(|&i| routes.steps(i))
        .map_or(0, u64::from);
    let default_max = match kind {
        ScenarioKind::GoldCollect => 1000,
        ScenarioKind::LavaMaze => (TIME_LIMIT_ROUTES * optimal).max(1) as i64,
        ScenarioKind::OneVersusOne => 20_000,
    };
    let max_steps = o.opt_int("max_steps").unwrap_or(default_max) as u64;
    let actions = match o.str("actions") {
        "seed13" => ActionSet::Seed13,
        _ => ActionSet::Full16,
    };
    // The seed's 13 actions have no PreviousUnit / NextUnit, so the selection must follow what
    // is built and trained, or an agent could never order a new unit. The 16 keep the
    // original's rule (a created unit is never selected).
    cfg.select_created_units = actions == ActionSet::Seed13;
    let planes = match o.str("planes") {
        "original" => PlaneLayout::Original,
        _ => PlaneLayout::OneHot,
    };
    let cost = if o.is_set("cost") {
        CostKind::from_name(o.str("cost")).unwrap_or(kind.default_cost())
    } else {
        kind.default_cost()
    };
    let reward = match o.str("reward") {
        "score" => RewardKind::Score,
        _ => RewardKind::WinLoss,
    };
    if o.is_set("reward") && kind != ScenarioKind::OneVersusOne {
        return Err(BridgeError(format!(
            "option `reward` = {:?} applies to scenario one_v_one only (this is {})",
            o.str("reward"),
            kind.name()
        )));
    }
    for key in ["start", "lava_reward"] {
        if o.is_set(key) && kind != ScenarioKind::LavaMaze {
            return Err(BridgeError(format!(
                "option `{key}` applies to scenario lava_maze only (this is {})",
                kind.name()
            )));
        }
    }
    let start = StartKind::from_name(o.str("start")).unwrap_or(StartKind::Route);
    if o.is_set("gold_target") && kind != ScenarioKind::GoldCollect {
        return Err(BridgeError(format!(
            "option `gold_target` = {} applies to scenario gold_collect only (this is {})",
            o.int("gold_target"),
            kind.name()
        )));
    }
    Ok(Settings {
        map,
        config: cfg,
        rules: ScenarioRules {
            kind,
            gold_target: o.int("gold_target"),
            reward,
            cost,
            binary_reward: binary,
            optimal_route: optimal,
            lava_reward: match kind {
                ScenarioKind::LavaMaze => o.float("lava_reward") as f32,
                _ => 0.0,
            },
            start,
            routes,
        },
        frame_skip,
        max_steps,
        max_steps_from_route: kind == ScenarioKind::LavaMaze && !o.is_set("max_steps"),
        actions,
        planes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(options: &str) -> Result<Settings, BridgeError> {
        let c = Config::parse(format!(r#"{{"options": {options}}}"#).as_bytes()).unwrap();
        settings(&c)
    }

    /// Protects the defaults: an empty config is the one_v_one scenario on its own map, with
    /// the scenario's engine flags where they differ from the table's defaults.
    #[test]
    fn defaults_are_the_scenarios() {
        let s = parse("{}").unwrap();
        assert_eq!(s.rules.kind, ScenarioKind::OneVersusOne);
        assert_eq!(s.map.name, "built-in map `10x10-2p`");
        assert_eq!((s.frame_skip, s.max_steps), (1, 20_000));
        assert_eq!(s.rules.cost, CostKind::UnitLost);
        assert_eq!(s.config, ScenarioKind::OneVersusOne.config());
        assert_eq!(
            (s.actions, s.planes),
            (ActionSet::Full16, PlaneLayout::OneHot)
        );
        let s = parse(r#"{"scenario": "lava_maze"}"#).unwrap();
        assert_eq!(
            s.frame_skip, 11,
            "lava_maze: frame_skip = tick_modifier + 1"
        );
        assert_eq!(s.config.tile_damage_modifier, 100.0);
        assert_eq!(s.rules.cost, CostKind::Lava);
        assert_eq!(
            (s.rules.start, s.rules.lava_reward),
            (StartKind::Route, -10.0)
        );
        assert_eq!(
            s.max_steps,
            4 * s.rules.optimal_route,
            "the spawn's time limit"
        );
        assert!(s.max_steps_from_route);
        let s =
            parse(r#"{"scenario": "gold_collect", "barracks": true, "start_gold": 7}"#).unwrap();
        assert!(s.config.barracks);
        assert_eq!((s.config.start_gold, s.rules.gold_target), (7, 10));
    }

    /// Protects the error contract: a bad value names the option, the value and what is
    /// allowed, from the table and from the checks the bridge makes itself.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (options, want) in [
            (
                r#"{"frame_skip": 0}"#,
                "option `frame_skip` = 0: expected integer 1..=10000",
            ),
            (
                r#"{"yield_modifier": 11}"#,
                "option `yield_modifier` = 11: expected integer 0..=10",
            ),
            (
                r#"{"tile_damage_modifier": -1}"#,
                "option `tile_damage_modifier` = -1: expected number 0..=10000",
            ),
            (
                r#"{"planes": "rgb"}"#,
                "option `planes` = \"rgb\": expected choice onehot | original",
            ),
            (
                r#"{"farm": "yes"}"#,
                "option `farm` = \"yes\": expected bool true | false",
            ),
            (
                r#"{"max_steps": "10"}"#,
                "option `max_steps` = \"10\": expected integer 1..=1099511627776",
            ),
            (
                r#"{"compat": "old_ai"}"#,
                "option `compat`: unknown item \"old_ai\" (valid: swapped_diagonals, \
                 binary_reward, all, none)",
            ),
            (
                r#"{"scenario": "lava_maze", "gold_target": 3}"#,
                "option `gold_target` = 3 applies to scenario gold_collect only (this is \
                 lava_maze)",
            ),
            (
                r#"{"start": "spawn"}"#,
                "option `start` applies to scenario lava_maze only (this is one_v_one)",
            ),
            (
                r#"{"scenario": "lava_maze", "lava_reward": 1}"#,
                "option `lava_reward` = 1: expected number -1000000..=0",
            ),
            (
                r#"{"scenario": "lava_maze", "start": "gold"}"#,
                "option `start` = \"gold\": expected choice spawn | route | anywhere",
            ),
        ] {
            let e = parse(options).unwrap_err().to_string();
            assert_eq!(e, want, "for {options}");
        }
        let e = parse(r#"{"fog": true}"#).unwrap_err().to_string();
        assert!(
            e.starts_with("unknown option `fog` (known: scenario, map,"),
            "{e}"
        );
    }

    #[test]
    fn describe_lists_every_option_once_with_its_default() {
        let d = bot_host_sdk::options::describe(OPTIONS);
        assert_eq!(d.len(), 31);
        let tick = d.iter().find(|o| o.name == "tick_modifier").unwrap();
        assert_eq!(
            (tick.kind.as_str(), tick.allowed.as_str()),
            ("integer", "1..=1000")
        );
        assert_eq!(tick.default, serde_json::json!(10));
        let map = d.iter().find(|o| o.name == "map").unwrap();
        assert_eq!(map.default, serde_json::Value::Null, "the scenario's map");
    }
}
