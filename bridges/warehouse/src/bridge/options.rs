//! The bridge's options: one declarative table ([`OPTIONS`]) that `describe` reports and the
//! SDK checks every config against, and [`Settings`], the checked result. Values the table
//! cannot check alone (a map file, delivery points, more taxis than spawn cells) are refused
//! here with an error naming the option.

use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::{BridgeError, Config};

use crate::engine::map::{self, Map};
use crate::engine::{Compat, Config as WorldConfig, Control, MAX_TAXIS, Rewards, SpawnStrategy};

pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "map",
        Kind::text("11x11"),
        "a shipped map (11x11, 22x22, 41x41: the paper's set-ups), a size \"WxH\" (seed-555 \
         delivery points, random spawn, no co-agents) or a JSON map file",
    ),
    OptionDef::new(
        "coagents",
        Kind::OptInt {
            min: 0,
            max: MAX_TAXIS as i64 - 1,
        },
        "Manhattan co-agents besides the learner (default: the map's; 10, 50, 100 on the \
         shipped maps)",
    ),
    OptionDef::new(
        "spawn",
        Kind::choice("map", &["map", "random", "location"]),
        "spawn strategy: the map's, random (any free cell) or location (rows 0 and H-1)",
    ),
    OptionDef::new(
        "delivery_points",
        Kind::Json {
            shape: "[[x, y], ...] inside the grid, at least one",
        },
        "explicit delivery points instead of the map's",
    ),
    OptionDef::new(
        "layout_seed",
        Kind::OptInt {
            min: 0,
            max: u32::MAX as i64,
        },
        "regenerate the map's delivery points with this seed (the original's is 555)",
    ),
    OptionDef::new(
        "tps",
        Kind::int(1, 1, 1000),
        "ticks per second: a full-thrust press moves 1/tps of a cell (the paper set-ups: 1)",
    ),
    OptionDef::new(
        "control",
        Kind::choice("constant", &Control::NAMES),
        "taxi control: constant (acc 1, decel 1) or constant_acceleration (0.33, 0.25: coasting)",
    ),
    OptionDef::new(
        "respawn",
        Kind::bool(true),
        "destroyed co-agents come back on a free spawn cell with a fresh order at the end of \
         the tick (default true; false under compat, as in the original)",
    ),
    OptionDef::new(
        "coagent_wait_if_blocked",
        Kind::bool(false),
        "co-agents press NOOP in front of an occupied cell and side-step after 3 blocked \
         ticks (not in the original)",
    ),
    OptionDef::new(
        "planes",
        Kind::choice("state_full", &["state_full", "extended"]),
        "observation planes: state_full (self, other taxis, target) or extended (+ delivery \
         points, co-agents' next cells)",
    ),
    OptionDef::new(
        "vector",
        Kind::choice("state1", &["state1", "extended"]),
        "observation vector: state1 (16 floats) or extended (+ heading one-hot, carrying: 21)",
    ),
    OptionDef::new(
        "mask",
        Kind::choice("all", &["all", "effective", "no_walls"]),
        "legal actions: all; effective (directions the rules would ignore are masked); \
         no_walls (effective, and moves into the border masked)",
    ),
    OptionDef::new(
        "max_steps",
        Kind::int(1000, 0, 1_000_000_000),
        "truncate an episode after this many steps, 0 = never (default 1000; 0 under compat)",
    ),
    OptionDef::new(
        "end_on_any_crash",
        Kind::bool(false),
        "terminate when any taxi is down, the original's is_terminal() (default false; true \
         under compat)",
    ),
    OptionDef::new(
        "sensor_walls",
        Kind::bool(false),
        "proximity sensors report the border as an obstacle (default: outside is empty)",
    ),
    OptionDef::new(
        "reward_idle",
        Kind::float(-0.00001, -1e6, 1e6),
        "reward when the learner ends a step IDLE",
    ),
    OptionDef::new(
        "reward_moving",
        Kind::float(0.00001, -1e6, 1e6),
        "reward when the learner ends a step MOVING",
    ),
    OptionDef::new(
        "reward_pickup",
        Kind::float(1.0, -1e6, 1e6),
        "reward for a pickup",
    ),
    OptionDef::new(
        "reward_delivery",
        Kind::float(5.0, -1e6, 1e6),
        "reward for a delivery",
    ),
    OptionDef::new(
        "reward_crash",
        Kind::float(-10.0, -1e6, 1e6),
        "reward when the learner's taxi is destroyed (the episode terminates, cost 1)",
    ),
    OptionDef::new(
        "compat",
        Kind::bool(false),
        "the original's behaviour: sensor wrap, reset keeps orders, progress kept, the \
         PICKUP/DELIVERY exploit, no respawn, any crash terminal, no time limit",
    ),
    OptionDef::new(
        "seed",
        Kind::int(0, 0, i64::MAX),
        "mixed into every episode's seed (spawns, orders, respawns, bots)",
    ),
    OptionDef::new(
        "render_scale",
        Kind::int(16, 1, 64),
        "pixels per cell of rendered frames",
    ),
];

/// Which actions the mask allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaskMode {
    All,
    Effective,
    NoWalls,
}

/// The checked options of one pool.
#[derive(Debug, Clone)]
pub struct Settings {
    pub map: Map,
    pub world: WorldConfig,
    /// 3 (`state_full`) or 5 (`extended`).
    pub channels: usize,
    pub vector_extended: bool,
    pub mask: MaskMode,
    /// 0: never truncate.
    pub max_steps: u64,
    pub end_on_any_crash: bool,
    pub rewards: Rewards,
    pub compat: bool,
    pub seed: u64,
    pub render_scale: usize,
}

fn err(option: &str, what: impl std::fmt::Display) -> BridgeError {
    BridgeError(format!("option `{option}`: {what}"))
}

impl Settings {
    pub fn from_config(config: &Config) -> Result<Settings, BridgeError> {
        let o = Options::parse(OPTIONS, config)?;
        let compat = o.bool("compat");
        let mut map = Map::load(o.str("map")).map_err(|e| err("map", e))?;
        if let Some(seed) = o.opt_int("layout_seed") {
            map = map
                .with_layout_seed(seed as u64)
                .map_err(|e| err("layout_seed", e))?;
        }
        if let Some(points) = o.json::<Vec<[i64; 2]>>("delivery_points")? {
            if o.is_set("layout_seed") {
                return Err(err(
                    "delivery_points",
                    "give either delivery_points or layout_seed, not both",
                ));
            }
            map.delivery_points =
                map::check_points("option `delivery_points`", map.width, map.height, &points)
                    .map_err(|e| BridgeError(e.0))?;
            map.layout_seed = None;
        }
        match o.str("spawn") {
            "map" => {}
            s => map.spawn = SpawnStrategy::from_name(s).unwrap_or(map.spawn),
        }
        let coagents = o.opt_int("coagents").map_or(map.coagents, |c| c as usize);
        let by_compat = |name: &str, normal: bool| {
            if o.is_set(name) { o.bool(name) } else { normal }
        };
        let mut world = WorldConfig::new(&map, coagents + 1);
        world.tps = o.int("tps") as u32;
        world.control = Control::from_name(o.str("control")).unwrap_or(Control::Constant);
        world.respawn = by_compat("respawn", !compat);
        world.wait_if_blocked = o.bool("coagent_wait_if_blocked");
        world.sensor_walls = o.bool("sensor_walls");
        world.compat = if compat { Compat::ALL } else { Compat::NONE };
        world.validate().map_err(|e| {
            BridgeError(format!(
                "options map = {}, spawn = {}, coagents = {coagents}: {e}",
                map.name,
                map.spawn.name()
            ))
        })?;
        let max_steps = if o.is_set("max_steps") || !compat {
            o.int("max_steps") as u64
        } else {
            0
        };
        Ok(Settings {
            channels: if o.str("planes") == "extended" { 5 } else { 3 },
            vector_extended: o.str("vector") == "extended",
            mask: match o.str("mask") {
                "effective" => MaskMode::Effective,
                "no_walls" => MaskMode::NoWalls,
                _ => MaskMode::All,
            },
            max_steps,
            end_on_any_crash: by_compat("end_on_any_crash", compat),
            rewards: Rewards {
                idle: o.float("reward_idle"),
                moving: o.float("reward_moving"),
                pickup: o.float("reward_pickup"),
                delivery: o.float("reward_delivery"),
                crash: o.float("reward_crash"),
                inactive: 0.0,
            },
            compat,
            seed: o.int("seed") as u64,
            render_scale: o.int("render_scale") as usize,
            map,
            world,
        })
    }
}
