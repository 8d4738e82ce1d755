//! The bridge's options, read once in `create` (README "Options").

use bot_host_sdk::{BridgeError, Config};

use crate::maps;
use crate::proto::{AiBuild, Difficulty, Race};

/// Every option name `create` accepts (`trace` comes from the host's `--trace` and is ignored).
pub const KNOWN: &[&str] = &[
    "map",
    "connect",
    "ladder_server",
    "game_port",
    "start_port",
    "opponent_id",
    "realtime",
    "race",
    "enemy_race",
    "difficulty",
    "ai_build",
    "computer",
    "step_mul",
    "timeout_ms",
    "launch_timeout_s",
    "interface",
    "resolution",
    "camera_width",
    "disable_fog",
    "save_replay",
    "base_build",
    "data_version",
    "max_steps",
    "trace",
];

/// How observations are taken and actions given (specs/sc2.md §2 "feature-layer versus raw").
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

fn race(name: &str, key: &str) -> Result<Race, BridgeError> {
    Ok(match name {
        "terran" => Race::Terran,
        "zerg" => Race::Zerg,
        "protoss" => Race::Protoss,
        "random" => Race::Random,
        _ => bot_host_sdk::bridge_bail!(
            "option {key}=`{name}`: unknown race (known: terran, zerg, protoss, random)"
        ),
    })
}

const DIFFICULTIES: &[(&str, Difficulty)] = &[
    ("very_easy", Difficulty::VeryEasy),
    ("easy", Difficulty::Easy),
    ("medium", Difficulty::Medium),
    ("medium_hard", Difficulty::MediumHard),
    ("hard", Difficulty::Hard),
    ("harder", Difficulty::Harder),
    ("very_hard", Difficulty::VeryHard),
    ("cheat_vision", Difficulty::CheatVision),
    ("cheat_money", Difficulty::CheatMoney),
    ("cheat_insane", Difficulty::CheatInsane),
];

const BUILDS: &[(&str, AiBuild)] = &[
    ("random", AiBuild::RandomBuild),
    ("rush", AiBuild::Rush),
    ("timing", AiBuild::Timing),
    ("power", AiBuild::Power),
    ("macro", AiBuild::Macro),
    ("air", AiBuild::Air),
];

fn pick<T: Copy>(table: &[(&str, T)], value: &str, key: &str) -> Result<T, BridgeError> {
    table
        .iter()
        .find(|(n, _)| *n == value)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            BridgeError(format!(
                "option {key}=`{value}`: unknown (known: {})",
                names.join(", ")
            ))
        })
}

impl Settings {
    pub fn from_config(config: &Config) -> Result<Settings, BridgeError> {
        config.check_known_options(KNOWN)?;
        let ladder = config.options.contains_key("ladder_server");
        // In ladder mode the ladder picked the map; a mini-game only when named explicitly.
        let default_map = if ladder { "" } else { "MoveToBeacon" };
        let map: String = config.option("map", default_map.to_owned())?;
        let mini_game = maps::MiniGame::from_name(&map).filter(|_| !map.is_empty());
        let map_path = match mini_game {
            Some(m) => m.map_path().to_owned(),
            None => map.clone(),
        };
        let ladder_server: Option<String> = config.option("ladder_server", None)?;
        let connect: Option<String> = config.option("connect", None)?;
        let source = match (ladder_server, connect) {
            (Some(_), Some(_)) => bot_host_sdk::bridge_bail!(
                "--connect and --LadderServer exclude each other (the ladder names the server)"
            ),
            (Some(server), None) => {
                let start_port: Option<u16> = config.option("start_port", None)?;
                let game_port: Option<u16> = config.option("game_port", None)?;
                let (Some(start_port), Some(game_port)) = (start_port, game_port) else {
                    bot_host_sdk::bridge_bail!(
                        "ladder mode needs --LadderServer, --GamePort and --StartPort \
                         (got --LadderServer {server} without GamePort/StartPort)"
                    );
                };
                if start_port > u16::MAX - 5 {
                    bot_host_sdk::bridge_bail!(
                        "--StartPort {start_port}: needs StartPort+5 <= 65535"
                    );
                }
                Source::Ladder {
                    server,
                    game_port,
                    start_port,
                    opponent_id: config.option("opponent_id", String::new())?,
                }
            }
            (None, Some(addr)) => {
                if !addr.contains(':') {
                    bot_host_sdk::bridge_bail!("--connect `{addr}`: expected HOST:PORT");
                }
                Source::Connect(addr)
            }
            (None, None) => {
                for k in ["game_port", "start_port", "opponent_id"] {
                    if config.options.contains_key(k) {
                        bot_host_sdk::bridge_bail!(
                            "option {k} is a ladder flag: it needs --LadderServer too"
                        );
                    }
                }
                Source::Launch
            }
        };
        let step_mul: u32 = config.option("step_mul", 8)?;
        if step_mul == 0 {
            bot_host_sdk::bridge_bail!("option step_mul=0: must be at least 1 game loop");
        }
        let timeout_ms: u64 = config.option("timeout_ms", 60_000)?;
        if timeout_ms == 0 {
            bot_host_sdk::bridge_bail!("option timeout_ms=0: must be positive");
        }
        let resolution: usize = config.option("resolution", 64)?;
        if !(8..=256).contains(&resolution) {
            bot_host_sdk::bridge_bail!("option resolution={resolution}: must be in 8..=256");
        }
        let interface = match config.option("interface", "features".to_owned())?.as_str() {
            "features" => Interface::Features,
            "raw" => Interface::Raw,
            other => bot_host_sdk::bridge_bail!(
                "option interface=`{other}`: unknown (known: features, raw)"
            ),
        };
        Ok(Settings {
            source,
            map_path,
            computer: config.option("computer", mini_game.is_none())?,
            mini_game,
            realtime: config.option("realtime", false)?,
            race: race(&config.option("race", "terran".to_owned())?, "race")?,
            enemy_race: race(
                &config.option("enemy_race", "random".to_owned())?,
                "enemy_race",
            )?,
            difficulty: pick(
                DIFFICULTIES,
                &config.option("difficulty", "easy".to_owned())?,
                "difficulty",
            )?,
            ai_build: pick(
                BUILDS,
                &config.option("ai_build", "random".to_owned())?,
                "ai_build",
            )?,
            step_mul,
            timeout_ms,
            launch_timeout_s: config.option("launch_timeout_s", 120)?,
            interface,
            resolution,
            camera_width: config.option("camera_width", 24.0)?,
            disable_fog: config.option("disable_fog", false)?,
            save_replay: config.option("save_replay", None)?,
            base_build: config.option("base_build", None)?,
            data_version: config.option("data_version", None)?,
            max_steps: config.option("max_steps", None)?,
        })
    }

    /// describe().options: name -> type and default.
    pub fn describe() -> serde_json::Map<String, serde_json::Value> {
        let rows: &[(&str, &str)] = &[
            (
                "map",
                "string, default MoveToBeacon: a mini-game name or a map path (absolute or relative to <SC2>/Maps)",
            ),
            (
                "connect",
                "HOST:PORT: attach to a running SC2 instead of launching one",
            ),
            (
                "ladder_server",
                "host (--LadderServer): AI Arena ladder mode; never launches SC2, never sends create_game",
            ),
            (
                "game_port",
                "port (--GamePort): the ladder proxy's websocket port",
            ),
            (
                "start_port",
                "port (--StartPort): join_game ports are StartPort+1..+5",
            ),
            ("opponent_id", "string (--OpponentId): logged only"),
            (
                "realtime",
                "bool, default false (--RealTime): the game runs at 22.4 loops/s; step paces with observation{game_loop}",
            ),
            (
                "race",
                "terran|zerg|protoss|random, default terran: our race",
            ),
            (
                "enemy_race",
                "terran|zerg|protoss|random, default random: the computer's race",
            ),
            (
                "difficulty",
                "very_easy..very_hard|cheat_vision|cheat_money|cheat_insane, default easy",
            ),
            (
                "ai_build",
                "random|rush|timing|power|macro|air, default random",
            ),
            (
                "computer",
                "bool, default true except on the seven mini-games: add a built-in AI player",
            ),
            ("step_mul", "int >= 1, default 8: game loops per env step"),
            (
                "timeout_ms",
                "int > 0, default 60000: the limit on every request",
            ),
            (
                "launch_timeout_s",
                "int, default 120: how long to retry connecting to a launched SC2",
            ),
            (
                "interface",
                "features|raw, default features: PySC2 feature layers, or raw units",
            ),
            (
                "resolution",
                "int 8..=256, default 64: screen and minimap size (planes are HxW = this)",
            ),
            (
                "camera_width",
                "float, default 24: feature-layer camera width in world units",
            ),
            ("disable_fog", "bool, default false"),
            ("save_replay", "path: save a replay there at each game end"),
            (
                "base_build",
                "int: which Versions/Base<N> to launch (default the newest)",
            ),
            ("data_version", "hex string: passed as -dataVersion"),
            (
                "max_steps",
                "int: truncate an episode after this many env steps",
            ),
            ("trace", "accepted from the host's --trace and ignored"),
        ];
        rows.iter()
            .map(|(k, v)| ((*k).to_owned(), serde_json::Value::String((*v).to_owned())))
            .collect()
    }
}
