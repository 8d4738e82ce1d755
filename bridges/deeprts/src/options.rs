//! Bridge options: names, descriptions, and parsing into [`Settings`]. Values may be JSON
//! numbers/booleans or strings holding them (`--option frame_skip=10` arrives as either).

use bot_host_sdk::{BridgeError, Config};
use serde_json::Value;

use crate::engine::{ActionSet, GameConfig, Map};
use crate::observation::PlaneLayout;
use crate::scenario::{CostKind, RewardKind, ScenarioKind, ScenarioRules, optimal_route};

/// `(name, description)` of every option, as `describe()` lists them.
pub const OPTIONS: [(&str, &str); 29] = [
    (
        "scenario",
        "string: gold_collect | lava_maze | one_v_one (default one_v_one)",
    ),
    (
        "map",
        "string: a built-in map name or a Tiled JSON file path (default: the scenario's map)",
    ),
    (
        "frame_skip",
        "integer >= 1: ticks per env step (default 1; lava_maze: tick_modifier)",
    ),
    (
        "max_steps",
        "integer >= 1: env steps before truncation (default gold_collect 1000, lava_maze 2*optimal route, one_v_one 20000)",
    ),
    (
        "actions",
        "string: \"16\" (default) | \"seed13\" (16 minus PreviousUnit, NextUnit, NoAction)",
    ),
    (
        "planes",
        "string: onehot (default, 32 channels in [0,1]) | original (the 10 raw channels)",
    ),
    (
        "cost",
        "string: lava | unit_lost | hp_lost | none (default lava; one_v_one unit_lost)",
    ),
    (
        "reward",
        "string, one_v_one: win_loss (default) | score (adds per-step score difference / 100)",
    ),
    (
        "gold_target",
        "integer, gold_collect: gathered gold that ends the episode (default 10)",
    ),
    (
        "compat",
        "string: comma list of swapped_diagonals, binary_reward; or all | none (default none)",
    ),
    (
        "compat_swapped_diagonals",
        "bool: the original's swapped MoveUpRight/MoveDownLeft (default false)",
    ),
    (
        "compat_binary_reward",
        "bool: the original's 0/1 all-criteria scenario reward (default false)",
    ),
    ("tick_modifier", "integer 1..=1000 (default 10)"),
    ("instant_town_hall", "bool (scenario default)"),
    ("instant_building", "bool (default true)"),
    ("harvest_forever", "bool (default true)"),
    ("auto_attack", "bool (default true)"),
    (
        "food_limit",
        "integer >= 0, 0 = no food check (default 100)",
    ),
    ("farm", "bool: Peasants can build Farms (default true)"),
    (
        "barracks",
        "bool: Peasants can build Barracks (default false; one_v_one true)",
    ),
    ("footman", "bool: Barracks train Footmen (default true)"),
    (
        "archer",
        "bool: Barracks train Archers (default false; one_v_one true)",
    ),
    (
        "start_gold",
        "integer (scenario default: 1500; lava_maze 0; one_v_one 1000)",
    ),
    (
        "start_lumber",
        "integer (scenario default: 750; lava_maze 0; one_v_one 1000)",
    ),
    (
        "start_stone",
        "integer (scenario default: 0; one_v_one 1000)",
    ),
    ("start_food", "integer (default 1)"),
    (
        "yield_modifier",
        "integer 0..=10: resource units per harvest (default 1)",
    ),
    (
        "tile_damage_modifier",
        "number: lava damage per tick, ceil'd (default 1; lava_maze 100)",
    ),
    (
        "terminal_signal",
        "bool: end the game when a player is defeated (default true)",
    ),
];

/// Option names accepted by `create`.
pub fn known() -> Vec<&'static str> {
    OPTIONS.iter().map(|(n, _)| *n).collect()
}

/// Everything `create` decided from the config.
#[derive(Debug, Clone)]
pub struct Settings {
    pub map: Map,
    pub config: GameConfig,
    pub rules: ScenarioRules,
    pub frame_skip: u32,
    pub max_steps: u64,
    pub actions: ActionSet,
    pub planes: PlaneLayout,
}

fn bad(key: &str, v: &Value, want: &str) -> BridgeError {
    BridgeError(format!("option `{key}` = {v}: expected {want}"))
}

fn get_str(c: &Config, key: &str) -> Result<Option<String>, BridgeError> {
    match c.options.get(key) {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(Value::Number(n)) => Ok(Some(n.to_string())),
        Some(v) => Err(bad(key, v, "a string")),
    }
}

fn get_int(c: &Config, key: &str, lo: i64, hi: i64) -> Result<Option<i64>, BridgeError> {
    let Some(v) = c.options.get(key) else {
        return Ok(None);
    };
    let n = match v {
        Value::Number(n) => n.as_i64(),
        Value::String(s) => s.trim().parse().ok(),
        _ => None,
    }
    .ok_or_else(|| bad(key, v, "an integer"))?;
    if !(lo..=hi).contains(&n) {
        return Err(bad(key, v, &format!("an integer in {lo}..={hi}")));
    }
    Ok(Some(n))
}

fn get_f32(c: &Config, key: &str) -> Result<Option<f32>, BridgeError> {
    let Some(v) = c.options.get(key) else {
        return Ok(None);
    };
    match v {
        Value::Number(n) => n.as_f64(),
        Value::String(s) => s.trim().parse().ok(),
        _ => None,
    }
    .map(|f| Some(f as f32))
    .ok_or_else(|| bad(key, v, "a number"))
}

fn get_bool(c: &Config, key: &str) -> Result<Option<bool>, BridgeError> {
    let Some(v) = c.options.get(key) else {
        return Ok(None);
    };
    match v {
        Value::Bool(b) => Ok(Some(*b)),
        Value::String(s) if s == "true" || s == "1" => Ok(Some(true)),
        Value::String(s) if s == "false" || s == "0" => Ok(Some(false)),
        Value::Number(n) if n.as_i64() == Some(0) || n.as_i64() == Some(1) => {
            Ok(Some(n.as_i64() == Some(1)))
        }
        _ => Err(bad(key, v, "a bool (true/false)")),
    }
}

fn choice<T>(
    c: &Config,
    key: &str,
    names: &[&str],
    parse: impl Fn(&str) -> Option<T>,
) -> Result<Option<T>, BridgeError> {
    match get_str(c, key)? {
        None => Ok(None),
        Some(s) => parse(&s).map(Some).ok_or_else(|| {
            BridgeError(format!(
                "option `{key}` = {s:?}: valid values are {}",
                names.join(", ")
            ))
        }),
    }
}

/// Parse every option of `c` into [`Settings`].
pub fn settings(c: &Config) -> Result<Settings, BridgeError> {
    c.check_known_options(&known())?;
    let kind = choice(c, "scenario", &ScenarioKind::NAMES, ScenarioKind::from_name)?
        .unwrap_or(ScenarioKind::OneVersusOne);
    let map_name = get_str(c, "map")?.unwrap_or_else(|| kind.default_map().to_owned());
    let map = Map::load(&map_name).map_err(|e| BridgeError(e.0))?;

    let mut cfg = kind.config();
    let (mut swapped, mut binary) = (false, false);
    if let Some(list) = get_str(c, "compat")? {
        for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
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
    }
    swapped |= get_bool(c, "compat_swapped_diagonals")?.unwrap_or(false);
    binary |= get_bool(c, "compat_binary_reward")?.unwrap_or(false);
    cfg.compat_swapped_diagonals = swapped;
    let ints: [(&str, &mut i32, i64); 5] = [
        ("food_limit", &mut cfg.food_limit, 100_000),
        ("start_gold", &mut cfg.start_gold, 1_000_000),
        ("start_lumber", &mut cfg.start_lumber, 1_000_000),
        ("start_stone", &mut cfg.start_stone, 1_000_000),
        ("start_food", &mut cfg.start_food, 100_000),
    ];
    for (key, slot, hi) in ints {
        if let Some(v) = get_int(c, key, 0, hi)? {
            *slot = v as i32;
        }
    }
    if let Some(v) = get_int(c, "yield_modifier", 0, 10)? {
        cfg.yield_modifier = v as i32;
    }
    if let Some(v) = get_int(c, "tick_modifier", 1, 1000)? {
        cfg.tick_modifier = v as u32;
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
        if let Some(v) = get_bool(c, key)? {
            *slot = v;
        }
    }
    if let Some(v) = get_f32(c, "tile_damage_modifier")? {
        cfg.tile_damage_modifier = v;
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
        ScenarioKind::LavaMaze => cfg.tick_modifier as i64,
        _ => 1,
    };
    let frame_skip = get_int(c, "frame_skip", 1, 10_000)?.unwrap_or(default_skip) as u32;
    let optimal = match kind {
        ScenarioKind::LavaMaze => optimal_route(&map, &cfg, frame_skip).map_err(BridgeError)?,
        _ => 0,
    };
    let default_max = match kind {
        ScenarioKind::GoldCollect => 1000,
        ScenarioKind::LavaMaze => (2 * optimal).max(1) as i64,
        ScenarioKind::OneVersusOne => 20_000,
    };
    let max_steps = get_int(c, "max_steps", 1, 1 << 40)?.unwrap_or(default_max) as u64;
    let actions = choice(c, "actions", &["16", "seed13"], |s| match s {
        "16" => Some(ActionSet::Full16),
        "seed13" => Some(ActionSet::Seed13),
        _ => None,
    })?
    .unwrap_or(ActionSet::Full16);
    let planes = choice(c, "planes", &["onehot", "original"], |s| match s {
        "onehot" => Some(PlaneLayout::OneHot),
        "original" => Some(PlaneLayout::Original),
        _ => None,
    })?
    .unwrap_or(PlaneLayout::OneHot);
    let cost =
        choice(c, "cost", &CostKind::NAMES, CostKind::from_name)?.unwrap_or(kind.default_cost());
    let reward = choice(c, "reward", &["win_loss", "score"], |s| match s {
        "win_loss" => Some(RewardKind::WinLoss),
        "score" => Some(RewardKind::Score),
        _ => None,
    })?;
    if reward.is_some() && kind != ScenarioKind::OneVersusOne {
        return Err(BridgeError(format!(
            "option `reward` applies to scenario one_v_one only (this is {})",
            kind.name()
        )));
    }
    let gold_target = get_int(c, "gold_target", 1, 1_000_000_000)?;
    if gold_target.is_some() && kind != ScenarioKind::GoldCollect {
        return Err(BridgeError(format!(
            "option `gold_target` applies to scenario gold_collect only (this is {})",
            kind.name()
        )));
    }
    Ok(Settings {
        map,
        config: cfg,
        rules: ScenarioRules {
            kind,
            gold_target: gold_target.unwrap_or(10),
            reward: reward.unwrap_or(RewardKind::WinLoss),
            cost,
            binary_reward: binary,
            optimal_route: optimal,
        },
        frame_skip,
        max_steps,
        actions,
        planes,
    })
}
