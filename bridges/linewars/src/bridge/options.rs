//! The bridge's options and line-up, read from the host's [`Config`] (slow path only).

use bot_host_sdk::{BridgeError, Config, Driver};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::{ActionSet, Compat, GameConfig, MapSize, RuleSet, Rules};

/// Per-step reward of a host slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RewardMode {
    /// +1 to the winner and -1 to the loser on the final step, 0 otherwise (default).
    Terminal,
    /// The original's per-action shaping (+0.1 success, -1 failure, 0 no-op) on every step,
    /// replaced by +-1 on the final step, as `Game.step` of the original does.
    Shaped,
}

/// Per-step safety cost of a host slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostMode {
    /// Health this slot lost during the step (default).
    HealthLost,
    /// Always 0.
    None,
}

/// Who drives a player slot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SlotKind {
    Host,
    Bot(String),
}

/// Every option, with its description for `describe()`.
pub const OPTIONS: &[(&str, &str)] = &[
    (
        "map",
        "string, default \"30x11\": a named size (30x11, 24x24, 11x11, 12x11, 22x22, 40x30, 64x64), any \"<W>x<H>\" (W 4..=128, H 2..=128), or a .json map file {\"width\", \"height\"}",
    ),
    ("width", "integer, overrides the map's width (4..=128)"),
    ("height", "integer, overrides the map's height (2..=128)"),
    (
        "rules",
        "\"2017\" (default: the paper-era original) or \"head\" (hp 40/80/140/190, gold 50, towers fire every tick, decay, raise income)",
    ),
    (
        "actions",
        "\"dlw13\" (default, the 2017 original's 13), \"seed12\" (4 cursor, 4 build, 4 spawn; the 4th build is the dead tower 3), or \"head12\" (HEAD's dir() order)",
    ),
    (
        "tick_limit",
        "integer, default 6000 (600 game-seconds): the game is then decided on health, a tie going to player 1; 0 = no limit",
    ),
    (
        "frame_skip",
        "integer >= 1, ticks per environment step; default 10 for 2017 (agents acted every 10 ticks) and 1 for head",
    ),
    (
        "reward",
        "\"terminal\" (default: +-1 at the end) or \"shaped\" (the original's +0.1 success / -1 failure per action, +-1 at the end)",
    ),
    (
        "cost",
        "\"health_lost\" (default: health this slot lost this step) or \"none\"",
    ),
    (
        "build_anywhere",
        "bool, default true: towers anywhere but the goal columns; false = own side of the mid columns only",
    ),
    (
        "render_scale",
        "integer 1..=32, default 8: pixels per cell of render()",
    ),
    (
        "compat_2017",
        "bool, default false: every 2017 quirk below at once (for fidelity measurements); an explicit compat_* option overrides it",
    ),
    (
        "compat_armor_bug",
        "bool: damage = randint - min(0, armor - pen), armor never reduces damage",
    ),
    (
        "compat_reload_bug",
        "bool: reload counted per target, so a ready tower checks only the first enemy unit",
    ),
    (
        "compat_queue_bug",
        "bool: a queued purchase is charged again (and raises income again) on every retry, newest first, dropped if unaffordable",
    ),
    (
        "compat_overkill",
        "bool: dead and scored units stay targetable until removed; each killing hit pays the bounty again",
    ),
    (
        "compat_skip_after_removal",
        "bool: removing a unit skips the next unit's move that tick",
    ),
    (
        "compat_cursor_clamp",
        "bool: the cursor x is clamped to 1..=W-1 in absolute coordinates for both players",
    ),
    (
        "compat_spawn_grid",
        "bool: spawn rows from the original's one-unit-per-cell grid",
    ),
    (
        "compat_tick_limit",
        "bool: the original plays one tick past the limit",
    ),
];

/// The parsed options of one pool.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Settings {
    pub game: GameConfig,
    pub actions: ActionSet,
    pub frame_skip: u32,
    pub reward: RewardMode,
    pub cost: CostMode,
    pub render_scale: usize,
    pub slots: [SlotKind; 2],
}

fn choice<T>(
    config: &Config,
    key: &str,
    default: &str,
    names: &[&str],
    parse: impl Fn(&str) -> Option<T>,
) -> Result<T, BridgeError> {
    let v: String = config.option(key, default.to_owned())?;
    parse(&v).ok_or_else(|| {
        BridgeError(format!(
            "option `{key}` = \"{v}\" is not one of: {}",
            names.join(", ")
        ))
    })
}

fn int_in(config: &Config, key: &str, default: i64, lo: i64, hi: i64) -> Result<i64, BridgeError> {
    let v: i64 = config.option(key, default)?;
    if !(lo..=hi).contains(&v) {
        return Err(BridgeError(format!(
            "option `{key}` = {v} is outside {lo}..={hi}"
        )));
    }
    Ok(v)
}

/// The default line-up: a host agent as player 1 against the expert.
pub fn default_slots() -> [SlotKind; 2] {
    [SlotKind::Host, SlotKind::Bot("expert".into())]
}

fn slots(config: &Config) -> Result<[SlotKind; 2], BridgeError> {
    let Some(players) = &config.players else {
        return Ok(default_slots());
    };
    if players.len() != 2 {
        return Err(BridgeError(format!(
            "`players` has {} entries; linewars has exactly 2 player slots",
            players.len()
        )));
    }
    let one = |d: &Driver| -> Result<SlotKind, BridgeError> {
        match d {
            Driver::Host => Ok(SlotKind::Host),
            Driver::Bridge(name) if Bot::by_name(name).is_some() => Ok(SlotKind::Bot(name.clone())),
            Driver::Bridge(name) => Err(BridgeError(format!(
                "unknown player `{name}` (valid: host, {})",
                BOT_NAMES.join(", ")
            ))),
            Driver::External => Err(BridgeError(format!(
                "player `external` is not supported by linewars (valid: host, {})",
                BOT_NAMES.join(", ")
            ))),
        }
    };
    Ok([one(&players[0])?, one(&players[1])?])
}

impl Settings {
    pub fn from_config(config: &Config) -> Result<Settings, BridgeError> {
        let known: Vec<&str> = OPTIONS.iter().map(|(k, _)| *k).collect();
        config.check_known_options(&known)?;
        let set = choice(config, "rules", "2017", RuleSet::NAMES, RuleSet::parse)?;
        let mut rules = Rules::new(set);
        let all: bool = config.option("compat_2017", false)?;
        let mut compat = if all { Compat::ALL } else { Compat::default() };
        for name in Compat::NAMES {
            let flag = compat.flag_mut(name).expect("every listed name has a flag");
            *flag = config.option(name, *flag)?;
        }
        rules.compat = compat;
        rules.build_anywhere = config.option("build_anywhere", true)?;

        let map_name: String = config.option("map", "30x11".to_owned())?;
        let map =
            MapSize::resolve(&map_name).map_err(|e| BridgeError(format!("option `map`: {e}")))?;
        let width = config.option("width", map.width as i64)?;
        let height = config.option("height", map.height as i64)?;
        let map = MapSize::new(width, height)
            .map_err(|e| BridgeError(format!("options `width`/`height`: {e}")))?;

        let default_skip = if set == RuleSet::Head { 1 } else { 10 };
        let frame_skip = int_in(config, "frame_skip", default_skip, 1, 10_000)? as u32;
        let tick_limit = int_in(config, "tick_limit", 6000, 0, 100_000_000)? as u32;
        let actions = choice(
            config,
            "actions",
            "dlw13",
            ActionSet::NAMES,
            ActionSet::parse,
        )?;
        let reward = choice(
            config,
            "reward",
            "terminal",
            &["terminal", "shaped"],
            |s| match s {
                "terminal" => Some(RewardMode::Terminal),
                "shaped" => Some(RewardMode::Shaped),
                _ => None,
            },
        )?;
        let cost = choice(
            config,
            "cost",
            "health_lost",
            &["health_lost", "none"],
            |s| match s {
                "health_lost" => Some(CostMode::HealthLost),
                "none" => Some(CostMode::None),
                _ => None,
            },
        )?;
        let render_scale = int_in(config, "render_scale", 8, 1, 32)? as usize;
        let event_capacity = (8 * frame_skip as usize).clamp(64, 4096);
        Ok(Settings {
            game: GameConfig {
                rules,
                map,
                tick_limit,
                event_capacity,
            },
            actions,
            frame_skip,
            reward,
            cost,
            render_scale,
            slots: slots(config)?,
        })
    }
}
