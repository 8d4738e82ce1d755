//! The bridge's options, read once in `create` (README "Options"): one table ([`OPTIONS`])
//! gives both what `describe` lists and the parser.

use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::{BridgeError, Config};

use crate::maps;
use crate::proto::{AiBuild, Difficulty, Race};

const U16: i64 = u16::MAX as i64;

/// Every option of the bridge: name, type with default and allowed values, meaning.
/// Combinations (ladder flags, `connect` versus `ladder_server`) and defaults that depend on
/// another option (`map`, `computer`) are checked in [`Settings::from_config`].
pub const OPTIONS: &[OptionDef] = &[
    OptionDef::new(
        "map",
        Kind::text("MoveToBeacon"),
        "a mini-game name or a map path (absolute or relative to <SC2>/Maps); in ladder mode \
         the default is none (the ladder picked the map)",
    ),
    OptionDef::new(
        "connect",
        Kind::OptText,
        "HOST:PORT: attach to a running SC2 instead of launching one",
    ),
    OptionDef::new(
        "ladder_server",
        Kind::OptText,
        "host (--LadderServer): AI Arena ladder mode; never launches SC2, never sends \
         create_game",
    ),
    OptionDef::new(
        "game_port",
        Kind::OptInt { min: 0, max: U16 },
        "port (--GamePort): the ladder proxy's websocket port",
    ),
    OptionDef::new(
        "start_port",
        Kind::OptInt {
            min: 0,
            max: U16 - 5,
        },
        "port (--StartPort): join_game ports are StartPort+1..+5",
    ),
    OptionDef::new("opponent_id", Kind::text(""), "(--OpponentId): logged only"),
    OptionDef::new(
        "realtime",
        Kind::bool(false),
        "(--RealTime): the game runs at 22.4 loops/s; step paces with observation{game_loop}",
    ),
    OptionDef::new("race", Kind::choice("terran", RACES), "our race"),
    OptionDef::new(
        "enemy_race",
        Kind::choice("random", RACES),
        "the computer's race",
    ),
    OptionDef::new(
        "difficulty",
        Kind::choice(
            "easy",
            &[
                "very_easy",
                "easy",
                "medium",
                "medium_hard",
                "hard",
                "harder",
                "very_hard",
                "cheat_vision",
                "cheat_money",
                "cheat_insane",
            ],
        ),
        "the computer's difficulty",
    ),
    OptionDef::new(
        "ai_build",
        Kind::choice(
            "random",
            &["random", "rush", "timing", "power", "macro", "air"],
        ),
        "the computer's build",
    ),
    OptionDef::new(
        "computer",
        Kind::bool(true),
        "add a built-in AI player (default true, except false on the seven mini-games)",
    ),
    OptionDef::new(
        "step_mul",
        Kind::int(8, 1, u32::MAX as i64),
        "game loops per env step",
    ),
    OptionDef::new(
        "timeout_ms",
        Kind::int(60_000, 1, i64::MAX),
        "the limit on every request",
    ),
    OptionDef::new(
        "launch_timeout_s",
        Kind::int(120, 0, i64::MAX),
        "how long to retry connecting to a launched SC2",
    ),
    OptionDef::new(
        "interface",
        Kind::choice("features", &["features", "raw"]),
        "PySC2 feature layers, or raw units",
    ),
    OptionDef::new(
        "resolution",
        Kind::int(64, 8, 256),
        "screen and minimap size (planes are HxW = this)",
    ),
    OptionDef::new(
        "camera_width",
        Kind::float(24.0, f64::NEG_INFINITY, f64::INFINITY),
        "feature-layer camera width in world units",
    ),
    OptionDef::new("disable_fog", Kind::bool(false), "show the whole map"),
    OptionDef::new(
        "save_replay",
        Kind::OptText,
        "path: save a replay there at each game end",
    ),
    OptionDef::new(
        "base_build",
        Kind::OptInt {
            min: 0,
            max: u32::MAX as i64,
        },
        "which Versions/Base<N> to launch (default the newest)",
    ),
    OptionDef::new(
        "data_version",
        Kind::OptText,
        "hex string: passed as -dataVersion",
    ),
    OptionDef::new(
        "max_steps",
        Kind::OptInt {
            min: 0,
            max: i64::MAX,
        },
        "truncate an episode after this many env steps",
    ),
    OptionDef::new(
        "trace",
        Kind::Json {
            shape: "anything (ignored)",
        },
        "accepted from the host's --trace and ignored",
    ),
];

const RACES: &[&str] = &["terran", "zerg", "protoss", "random"];

/// How observations are taken and actions given (docs/sc2.md §2.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// PySC2-style feature layers and spatial/UI actions.
    Features,
    /// Raw units rasterised over the playable area, raw unit commands.
    Raw,
}

/// Where the game comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// Launch a local SC2.
    Launch,
    /// Attach to a running game at HOST:PORT and play a local game on it.
    Connect(String),
    /// AI Arena ladder: connect to `server:game_port`, join with ports from `start_port`.
    Ladder {
        server: String,
        game_port: u16,
        start_port: u16,
        opponent_id: String,
    },
}

/// All options, parsed and checked.
#[derive(Debug, Clone)]
pub struct Settings {
    pub source: Source,
    pub map_path: String,
    pub mini_game: Option<maps::MiniGame>,
    pub realtime: bool,
    pub race: Race,
    pub enemy_race: Race,
    pub difficulty: Difficulty,
    pub ai_build: AiBuild,
    pub computer: bool,
    pub step_mul: u32,
    pub timeout_ms: u64,
    pub launch_timeout_s: u64,
    pub interface: Interface,
    pub resolution: usize,
    pub camera_width: f32,
    pub disable_fog: bool,
    pub save_replay: Option<String>,
    pub base_build: Option<u32>,
    pub data_version: Option<String>,
    pub max_steps: Option<u64>,
}

fn race(name: &str) -> Race {
    match name {
        "terran" => Race::Terran,
        "zerg" => Race::Zerg,
        "protoss" => Race::Protoss,
        _ => Race::Random,
    }
}

fn difficulty(name: &str) -> Difficulty {
    match name {
        "very_easy" => Difficulty::VeryEasy,
        "medium" => Difficulty::Medium,
        "medium_hard" => Difficulty::MediumHard,
        "hard" => Difficulty::Hard,
        "harder" => Difficulty::Harder,
        "very_hard" => Difficulty::VeryHard,
        "cheat_vision" => Difficulty::CheatVision,
        "cheat_money" => Difficulty::CheatMoney,
        "cheat_insane" => Difficulty::CheatInsane,
        _ => Difficulty::Easy,
    }
}

fn ai_build(name: &str) -> AiBuild {
    match name {
        "rush" => AiBuild::Rush,
        "timing" => AiBuild::Timing,
        "power" => AiBuild::Power,
        "macro" => AiBuild::Macro,
        "air" => AiBuild::Air,
        _ => AiBuild::RandomBuild,
    }
}

impl Settings {
    pub fn from_config(config: &Config) -> Result<Settings, BridgeError> {
        let o = Options::parse(OPTIONS, config)?;
        let ladder = o.is_set("ladder_server");
        // In ladder mode the ladder picked the map; a mini-game only when named explicitly.
        let map = if ladder && !o.is_set("map") {
            ""
        } else {
            o.str("map")
        };
        let mini_game = maps::MiniGame::from_name(map).filter(|_| !map.is_empty());
        let map_path = match mini_game {
            Some(m) => m.map_path().to_owned(),
            None => map.to_owned(),
        };
        // The table bounds the ports to u16 and `start_port` to at most 65530.
        let port = |k: &str| o.opt_int(k).map(|p| p as u16);
        let source = match (o.opt_str("ladder_server"), o.opt_str("connect")) {
            (Some(_), Some(_)) => bot_host_sdk::bridge_bail!(
                "--connect and --LadderServer exclude each other (the ladder names the server)"
            ),
            (Some(server), None) => {
                let (Some(start_port), Some(game_port)) = (port("start_port"), port("game_port"))
                else {
                    bot_host_sdk::bridge_bail!(
                        "ladder mode needs --LadderServer, --GamePort and --StartPort \
                         (got --LadderServer {server} without GamePort/StartPort)"
                    );
                };
                Source::Ladder {
                    server: server.to_owned(),
                    game_port,
                    start_port,
                    opponent_id: o.str("opponent_id").to_owned(),
                }
            }
            (None, Some(addr)) => {
                if !addr.contains(':') {
                    bot_host_sdk::bridge_bail!("option `connect` = \"{addr}\": expected HOST:PORT");
                }
                Source::Connect(addr.to_owned())
            }
            (None, None) => {
                for k in ["game_port", "start_port", "opponent_id"] {
                    if o.is_set(k) {
                        bot_host_sdk::bridge_bail!(
                            "option `{k}` = {}: a ladder flag, it needs --LadderServer \
                             (option `ladder_server`) too",
                            o.value(k)
                        );
                    }
                }
                Source::Launch
            }
        };
        let interface = match o.str("interface") {
            "raw" => Interface::Raw,
            _ => Interface::Features,
        };
        Ok(Settings {
            source,
            map_path,
            computer: if o.is_set("computer") {
                o.bool("computer")
            } else {
                mini_game.is_none()
            },
            mini_game,
            realtime: o.bool("realtime"),
            race: race(o.str("race")),
            enemy_race: race(o.str("enemy_race")),
            difficulty: difficulty(o.str("difficulty")),
            ai_build: ai_build(o.str("ai_build")),
            // The table bounds these to their types (u32, positive u64, u64, 8..=256).
            step_mul: o.int("step_mul") as u32,
            timeout_ms: o.int("timeout_ms") as u64,
            launch_timeout_s: o.int("launch_timeout_s") as u64,
            interface,
            resolution: o.int("resolution") as usize,
            camera_width: o.float("camera_width") as f32,
            disable_fog: o.bool("disable_fog"),
            save_replay: o.opt_str("save_replay").map(str::to_owned),
            base_build: o.opt_int("base_build").map(|b| b as u32),
            data_version: o.opt_str("data_version").map(str::to_owned),
            max_steps: o.opt_int("max_steps").map(|m| m as u64),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(options: serde_json::Value) -> Result<Settings, String> {
        let c = Config::parse(
            serde_json::json!({ "options": options })
                .to_string()
                .as_bytes(),
        )
        .unwrap();
        Settings::from_config(&c).map_err(|e| e.0)
    }

    /// Protects the documented defaults, including those that depend on another option.
    #[test]
    fn defaults_follow_the_mode_and_the_map() {
        let s = parse(serde_json::json!({})).unwrap();
        assert_eq!(s.source, Source::Launch);
        assert_eq!(s.mini_game, Some(maps::MiniGame::MoveToBeacon));
        assert!(!s.computer, "mini-games have no computer");
        assert_eq!(
            (s.step_mul, s.timeout_ms, s.launch_timeout_s),
            (8, 60_000, 120)
        );
        assert_eq!((s.resolution, s.camera_width), (64, 24.0));
        assert_eq!((s.race, s.enemy_race), (Race::Terran, Race::Random));
        assert_eq!(
            (s.difficulty, s.ai_build),
            (Difficulty::Easy, AiBuild::RandomBuild)
        );
        assert_eq!(s.interface, Interface::Features);
        let s = parse(serde_json::json!({ "map": "Melee/Test.SC2Map" })).unwrap();
        assert!(s.computer, "other maps get a computer");
        let s = parse(serde_json::json!({
            "ladder_server": "127.0.0.1", "game_port": 5001, "start_port": 5000
        }))
        .unwrap();
        assert_eq!(
            (s.map_path.as_str(), s.mini_game),
            ("", None),
            "the ladder picks the map"
        );
    }

    /// Protects the error contract: a bad value names the option, the value and what is
    /// allowed, whether the table or the bridge refuses it.
    #[test]
    fn bad_values_name_the_option_the_value_and_what_is_allowed() {
        for (options, want) in [
            (
                serde_json::json!({ "interface": "pixels" }),
                "option `interface` = \"pixels\": expected choice features | raw",
            ),
            (
                serde_json::json!({ "timeout_ms": 0 }),
                "option `timeout_ms` = 0: expected integer 1..=9223372036854775807",
            ),
            (
                serde_json::json!({ "connect": "nowhere" }),
                "option `connect` = \"nowhere\": expected HOST:PORT",
            ),
            (
                serde_json::json!({ "opponent_id": "x" }),
                "option `opponent_id` = \"x\": a ladder flag, it needs --LadderServer (option \
                 `ladder_server`) too",
            ),
        ] {
            assert_eq!(parse(options.clone()).unwrap_err(), want, "for {options}");
        }
    }
}
