//! The bridge's options ([`OPTIONS`], checked by the SDK's table parser) and line-up, read
//! from the host's [`Config`] (slow path only).

use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::{BridgeError, Config, Driver};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::map::{MAX_HEIGHT, MAX_WIDTH, MIN_HEIGHT, MIN_WIDTH};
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

const fn flag(name: &'static str, doc: &'static str) -> OptionDef {
    OptionDef::new(name, Kind::bool(false), doc)
}

/// Every option: name, type with default and allowed values, meaning. One table gives both
/// `describe()` and the parser; the `compat_*` flags default to `compat_2017`'s choice, so an
/// unset one follows it.
pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "map",
        Kind::text("30x11"),
        "a named size (30x11, 24x24, 11x11, 12x11, 22x22, 40x30, 64x64), any \"<W>x<H>\" \
         (W 4..=128, H 2..=128), or a .json map file {\"width\", \"height\"}",
    ),
    OptionDef::new(
        "width",
        Kind::OptInt {
            min: MIN_WIDTH as i64,
            max: MAX_WIDTH as i64,
        },
        "overrides the map's width",
    ),
    OptionDef::new(
        "height",
        Kind::OptInt {
            min: MIN_HEIGHT as i64,
            max: MAX_HEIGHT as i64,
        },
        "overrides the map's height",
    ),
    OptionDef::new(
        "rules",
        Kind::choice("2017", RuleSet::NAMES),
        "\"2017\" (the paper-era original) or \"head\" (hp 40/80/140/190, gold 50, towers fire \
         every tick, decay, raise income)",
    ),
    OptionDef::new(
        "actions",
        Kind::choice("dlw13", ActionSet::NAMES),
        "\"dlw13\" (the 2017 original's 13), \"seed12\" (4 cursor, 4 build, 4 spawn; the 4th \
         build is the dead tower 3), or \"head12\" (HEAD's dir() order)",
    ),
    OptionDef::new(
        "tick_limit",
        Kind::int(6000, 0, 100_000_000),
        "ticks (6000 = 600 game-seconds) after which the game is decided on health, a tie \
         going to player 1; 0 = no limit",
    ),
    OptionDef::new(
        "frame_skip",
        Kind::OptInt {
            min: 1,
            max: 10_000,
        },
        "ticks per environment step; default 10 for 2017 (agents acted every 10 ticks) and 1 \
         for head",
    ),
    OptionDef::new(
        "reward",
        Kind::choice("terminal", &["terminal", "shaped"]),
        "\"terminal\" (+-1 at the end) or \"shaped\" (the original's +0.1 success / -1 \
         failure per action, +-1 at the end)",
    ),
    OptionDef::new(
        "cost",
        Kind::choice("health_lost", &["health_lost", "none"]),
        "\"health_lost\" (health this slot lost this step) or \"none\"",
    ),
    OptionDef::new(
        "build_anywhere",
        Kind::bool(true),
        "towers anywhere but the goal columns; false = own side of the mid columns only",
    ),
    OptionDef::new(
        "render_scale",
        Kind::int(8, 1, 32),
        "pixels per cell of render()",
    ),
    OptionDef::new(
        "compat_2017",
        Kind::bool(false),
        "every 2017 quirk below at once (for fidelity measurements); an explicit compat_* \
         option overrides it",
    ),
    flag(
        "compat_armor_bug",
        "damage = randint - min(0, armor - pen), armor never reduces damage",
    ),
    flag(
        "compat_reload_bug",
        "reload counted per target, so a ready tower checks only the first enemy unit",
    ),
    flag(
        "compat_queue_bug",
        "a queued purchase is charged again (and raises income again) on every retry, newest \
         first, dropped if unaffordable",
    ),
    flag(
        "compat_overkill",
        "dead and scored units stay targetable until removed; each killing hit pays the \
         bounty again",
    ),
    flag(
        "compat_skip_after_removal",
        "removing a unit skips the next unit's move that tick",
    ),
    flag(
        "compat_cursor_clamp",
        "the cursor x is clamped to 1..=W-1 in absolute coordinates for both players",
    ),
    flag(
        "compat_spawn_grid",
        "spawn rows from the original's one-unit-per-cell grid",
    ),
    flag(
        "compat_tick_limit",
        "the original plays one tick past the limit",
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
        let o = Options::parse(OPTIONS, config)?;
        // The table admits only the names `parse` knows; the fallbacks are never taken.
        let set = RuleSet::parse(o.str("rules")).unwrap_or(RuleSet::Paper2017);
        let mut rules = Rules::new(set);
        let mut compat = if o.bool("compat_2017") {
            Compat::ALL
        } else {
            Compat::default()
        };
        for name in Compat::NAMES {
            let flag = compat.flag_mut(name).expect("every listed name has a flag");
            if o.is_set(name) {
                *flag = o.bool(name);
            }
        }
        rules.compat = compat;
        rules.build_anywhere = o.bool("build_anywhere");

        let map_name = o.str("map");
        let map =
            MapSize::resolve(map_name).map_err(|e| BridgeError(format!("option `map`: {e}")))?;
        let width = o.opt_int("width").unwrap_or(map.width as i64);
        let height = o.opt_int("height").unwrap_or(map.height as i64);
        let map = MapSize::new(width, height)
            .map_err(|e| BridgeError(format!("options `width`/`height`: {e}")))?;

        let default_skip = if set == RuleSet::Head { 1 } else { 10 };
        let frame_skip = o.opt_int("frame_skip").unwrap_or(default_skip) as u32;
        let tick_limit = o.int("tick_limit") as u32;
        let actions = ActionSet::parse(o.str("actions")).unwrap_or(ActionSet::Dlw13);
        let reward = match o.str("reward") {
            "shaped" => RewardMode::Shaped,
            _ => RewardMode::Terminal,
        };
        let cost = match o.str("cost") {
            "none" => CostMode::None,
            _ => CostMode::HealthLost,
        };
        let render_scale = o.int("render_scale") as usize;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(options: &str) -> Result<Settings, BridgeError> {
        let c = Config::parse(format!(r#"{{"options": {options}}}"#).as_bytes()).unwrap();
        Settings::from_config(&c)
    }

    /// Protects the defaults: 2017 rules on 30x11, 13 actions, 10 ticks per step, 6000 ticks.
    #[test]
    fn defaults_are_the_2017_original() {
        let s = parse("{}").unwrap();
        assert_eq!(s.game.rules.set, RuleSet::Paper2017);
        assert_eq!((s.game.map.width, s.game.map.height), (30, 11));
        assert_eq!((s.actions, s.frame_skip), (ActionSet::Dlw13, 10));
        assert_eq!((s.game.tick_limit, s.render_scale), (6000, 8));
        assert_eq!(
            (s.reward, s.cost),
            (RewardMode::Terminal, CostMode::HealthLost)
        );
        assert_eq!(s.game.rules.compat, Compat::default());
        assert!(s.game.rules.build_anywhere);
        assert_eq!(parse(r#"{"rules": "head"}"#).unwrap().frame_skip, 1);
    }

    /// Protects `compat_2017`: it switches every quirk on; an explicit flag overrides it.
    #[test]
    fn an_explicit_compat_flag_overrides_compat_2017() {
        let s = parse(r#"{"compat_2017": true, "compat_queue_bug": false}"#).unwrap();
        let mut want = Compat::ALL;
        want.queue_bug = false;
        assert_eq!(s.game.rules.compat, want);
    }

    /// Protects the error contract: a bad value names the option, the value and what is
    /// allowed.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (options, want) in [
            (
                r#"{"render_scale": 33}"#,
                "option `render_scale` = 33: expected integer 1..=32",
            ),
            (
                r#"{"tick_limit": -1}"#,
                "option `tick_limit` = -1: expected integer 0..=100000000",
            ),
            (
                r#"{"width": 200}"#,
                "option `width` = 200: expected integer 4..=128",
            ),
            (
                r#"{"actions": "dlw12"}"#,
                "option `actions` = \"dlw12\": expected choice dlw13 | seed12 | head12",
            ),
            (
                r#"{"build_anywhere": "no"}"#,
                "option `build_anywhere` = \"no\": expected bool true | false",
            ),
            (
                r#"{"map": "3x11"}"#,
                "option `map`: map `3x11`: map width 3 is outside 4..=128",
            ),
        ] {
            let e = parse(options).unwrap_err().to_string();
            assert_eq!(e, want, "for {options}");
        }
        let e = parse(r#"{"fog": true}"#).unwrap_err().to_string();
        assert!(
            e.starts_with("unknown option `fog` (known: map, width,"),
            "{e}"
        );
    }
}
