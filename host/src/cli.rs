//! The command line. Its shapes are a contract users and tests rely on (docs/design.md §5).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// A plugin-based game-AI bot host: load a game bridge, play agents in it, check it.
#[derive(Debug, Parser)]
#[command(
    name = "bot-host",
    version,
    after_help = "With no subcommand, `bot-host --plugin P [play flags]` plays."
)]
pub struct Cli {
    /// Extra folder to search for plugins (repeatable; searched first).
    #[arg(long = "plugin-dir", value_name = "DIR", global = true)]
    pub plugin_dirs: Vec<PathBuf>,

    #[command(subcommand)]
    pub command: Option<Command>,
}

impl Cli {
    /// Parse the process arguments; flags without a subcommand mean `play`.
    pub fn from_env() -> Cli {
        let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
        match Cli::try_parse_from(&args) {
            Ok(cli) => cli,
            Err(e) if e.kind() == clap::error::ErrorKind::UnknownArgument => {
                let mut with_play = args.clone();
                with_play.insert(1.min(args.len()), "play".into());
                Cli::try_parse_from(&with_play).unwrap_or_else(|_| e.exit())
            }
            Err(e) => e.exit(),
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plugins found (name, version, ABI, path), agents, the torch backend; with --plugin, that
    /// bridge's agents and options table.
    List(ListArgs),
    /// Conformance and determinism of a bridge (every plugin found when --plugin is left out).
    Check(CheckArgs),
    /// Play episodes of agent against opponent and print a results table.
    Play(PlayArgs),
    /// Train a learner (ppo, a2c, dqn, rainbow, impala) and write checkpoints and metrics.
    Train(TrainArgs),
    /// Serve an agent to an outside game engine (microRTS: the TCP server its SocketAI joins).
    Serve(ServeArgs),
    /// Re-simulate replay files (from `play --record`) and verify that every slot plays what
    /// it played and the game ends where it ended.
    Replay(ReplayArgs),
    /// Draw a replay's game as an animated GIF or PNG frames, re-simulating (and verifying)
    /// it on its bridge.
    Render(RenderArgs),
    /// A local web viewer of the replays in a folder: play, pause, step, scrub, and each
    /// replay's features over time.
    View(ViewArgs),
}

#[derive(Debug, Clone, Args)]
pub struct TrainArgs {
    #[command(flatten)]
    pub game: GameArgs,

    /// The algorithm: ppo, a2c, dqn, rainbow, impala or oracle (S-ORACLE).
    #[arg(long, value_name = "ALGO")]
    pub agent: String,

    /// S-ORACLE's training scheme: 1 = world model and ensemble learn together from scratch;
    /// 2 = the world model first learns from `--expert`'s play, the ensemble then trains
    /// offline inside it, then live.
    #[arg(long, default_value_t = 1, value_name = "1|2", value_parser = clap::value_parser!(u8).range(1..=2))]
    pub scheme: u8,

    /// Scheme 2's expert: a host agent (random, uniform) or a checkpoint file or folder.
    #[arg(long, value_name = "A")]
    pub expert: Option<String>,

    /// Who plays the other slots: a bot of the bridge (e.g. expert), or random/uniform.
    #[arg(long, value_name = "B")]
    pub opponent: Option<String>,

    /// Environment steps to train for (in total, over resumes).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: u64,

    /// The run's folder: checkpoints, final.safetensors, metrics.csv, curves.svg, summary.json.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// cpu, cuda (cuda:0) or auto (a GPU when there is one).
    #[arg(long, default_value = "auto", value_name = "DEVICE")]
    pub device: String,

    #[arg(long, default_value_t = 0, value_name = "N")]
    pub seed: u64,

    /// Continue from the newest checkpoint in DIR.
    #[arg(long)]
    pub resume: bool,

    /// Environments per worker thread.
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub envs: u64,

    /// Worker threads, each with its own pool (default 1).
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=64))]
    pub threads: u64,

    /// A hyperparameter as KEY=VALUE (repeatable); unknown keys are refused by name.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_option)]
    pub hyper: Vec<(String, serde_json::Value)>,

    /// Write a checkpoint every N env steps (0: only at the end).
    #[arg(long, default_value_t = 100_000, value_name = "N")]
    pub checkpoint_every: u64,

    /// Add a metrics.csv row every N env steps.
    #[arg(long, default_value_t = 10_000, value_name = "N")]
    pub eval_every: u64,

    /// Print one JSON summary line at the end instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct ServeArgs {
    #[command(flatten)]
    pub game: GameArgs,

    /// The agent that plays the served games.
    #[arg(long, value_name = "A")]
    pub agent: String,

    /// Address to listen on.
    #[arg(long, default_value = "127.0.0.1", value_name = "H")]
    pub host: String,

    #[arg(long, default_value_t = 9898, value_name = "PORT")]
    pub port: u16,

    /// Checkpoint agents act greedily: the most likely legal action (policy-gradient
    /// learners) or epsilon 0 (DQN, Rainbow), instead of sampling.
    #[arg(long)]
    pub greedy: bool,

    /// Stop after N games (default: serve until killed).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub games: Option<u64>,

    /// Print one JSON summary line at the end instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Which game, and how it is configured.
#[derive(Debug, Clone, Args)]
pub struct GameArgs {
    /// Plugin name (searched) or path to a plugin library.
    #[arg(long, value_name = "P")]
    pub plugin: String,

    /// A map the bridge knows by name, or a map file.
    #[arg(long, value_name = "M")]
    pub map: Option<String>,

    /// A bridge option as KEY=VALUE; VALUE is read as JSON when it parses, else as a string.
    #[arg(long = "option", value_name = "KEY=VALUE", value_parser = parse_option)]
    pub options: Vec<(String, serde_json::Value)>,

    /// A Lua scenario: a file, or NAME for scenarios/BRIDGE/NAME.lua.
    #[arg(long, value_name = "S")]
    pub scenario: Option<PathBuf>,

    /// Lua instructions one scenario hook call may run (0: no limit).
    #[arg(long, default_value_t = 1_000_000, value_name = "N")]
    pub scenario_instructions: u64,

    /// Memory one scenario state may allocate, in MiB (0: no limit).
    #[arg(long, default_value_t = 64, value_name = "MIB")]
    pub scenario_memory: usize,

    /// A failing scenario hook is switched off and the run goes on (default: the run stops).
    #[arg(long)]
    pub scenario_disable_failing_hooks: bool,

    /// Write one line per game cycle (the bridge's trace format) to FILE.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,

    /// Attach to a running game server (SC2) at HOST:PORT instead of launching one.
    #[arg(long, value_name = "HOST:PORT")]
    pub connect: Option<String>,

    /// AI Arena ladder flags, accepted exactly as the ladder passes them.
    #[command(flatten)]
    pub ladder: LadderArgs,
}

/// The flags an AI Arena / sc2ai ladder manager starts a bot with.
#[derive(Debug, Clone, Default, Args)]
pub struct LadderArgs {
    #[arg(long = "LadderServer", value_name = "HOST")]
    pub ladder_server: Option<String>,
    #[arg(long = "GamePort", value_name = "PORT")]
    pub game_port: Option<u16>,
    #[arg(long = "StartPort", value_name = "PORT")]
    pub start_port: Option<u16>,
    #[arg(long = "OpponentId", value_name = "ID")]
    pub opponent_id: Option<String>,
    #[arg(long = "RealTime")]
    pub realtime: bool,
}

impl GameArgs {
    pub fn scenario_limits(&self) -> crate::scenario::ScenarioLimits {
        crate::scenario::ScenarioLimits::new(
            self.scenario_instructions,
            self.scenario_memory,
            self.scenario_disable_failing_hooks,
        )
    }

    /// The bridge's `options` object.
    pub fn options_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (k, v) in &self.options {
            m.insert(k.clone(), v.clone());
        }
        let mut put = |k: &str, v: serde_json::Value| {
            m.insert(k.to_owned(), v);
        };
        if let Some(map) = &self.map {
            put("map", map.as_str().into());
        }
        if let Some(t) = &self.trace {
            put("trace", t.display().to_string().into());
        }
        if let Some(c) = &self.connect {
            put("connect", c.as_str().into());
        }
        let l = &self.ladder;
        if let Some(v) = &l.ladder_server {
            put("ladder_server", v.as_str().into());
        }
        if let Some(v) = l.game_port {
            put("game_port", v.into());
        }
        if let Some(v) = l.start_port {
            put("start_port", v.into());
        }
        if let Some(v) = &l.opponent_id {
            put("opponent_id", v.as_str().into());
        }
        if l.realtime {
            put("realtime", true.into());
        }
        serde_json::Value::Object(m)
    }
}

fn parse_option(s: &str) -> Result<(String, serde_json::Value), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not KEY=VALUE"))?;
    if k.is_empty() {
        return Err(format!("`{s}` has an empty KEY"));
    }
    let value = serde_json::from_str(v).unwrap_or_else(|_| serde_json::Value::String(v.into()));
    Ok((k.to_owned(), value))
}

#[derive(Debug, Clone, Args)]
pub struct PlayArgs {
    #[command(flatten)]
    pub game: GameArgs,

    /// The agent results are counted for: a bridge bot, a host agent (`random`), or `best`.
    #[arg(long, value_name = "A")]
    pub agent: String,

    /// Who plays every other slot (default `random`).
    #[arg(long, value_name = "B")]
    pub opponent: Option<String>,

    /// The agent's player slot (0 = first player; default 0, or the scenario's seat).
    #[arg(long, value_name = "N")]
    pub seat: Option<usize>,

    /// Checkpoint agents act greedily: the most likely legal action (policy-gradient
    /// learners) or epsilon 0 (DQN, Rainbow), instead of sampling.
    #[arg(long)]
    pub greedy: bool,

    #[arg(long, default_value_t = 10, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub episodes: u64,

    /// Base seed; episode i runs from a seed derived from it and i.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub seed: u64,

    /// Environments stepped together by each worker thread.
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub envs: u64,

    /// Worker threads (default: the machine's cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: Option<u64>,

    /// Print one machine-readable summary line instead of the table.
    #[arg(long)]
    pub json: bool,

    /// Also write one CSV row per episode to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,

    /// Write every episode as a replay file into DIR (`BRIDGE-SEED.replay`; created if
    /// missing): config, seed and every slot's actions, for `bot-host replay`.
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
}

#[derive(Debug, Clone, Args)]
pub struct ViewArgs {
    /// The folder of replays (`play --record DIR`).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,

    /// Address to listen on (127.0.0.1: this machine only).
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    pub host: String,

    /// Port to listen on (0: any free one; the URL is printed).
    #[arg(long, default_value_t = 8777, value_name = "PORT")]
    pub port: u16,

    /// Pixels per bridge pixel in the frames.
    #[arg(long, default_value_t = 2, value_name = "K", value_parser = clap::value_parser!(u64).range(1..=16))]
    pub scale: u64,
}

#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// The replay file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,

    /// `game.gif` (an animation) or `frame.png` (one PNG per frame, `frame-TTTTTT.png`, or
    /// exactly that file when one frame is drawn).
    #[arg(long, value_name = "OUT")]
    pub out: PathBuf,

    /// The states to draw: `A..B` (steps A up to B, B left out), `A..` or `T`; state 0 is the
    /// first observation, state T the one after step T. Default: all.
    #[arg(long, value_name = "RANGE", value_parser = parse_frames)]
    pub frames: Option<(usize, Option<usize>)>,

    /// Draw every Nth state of the range (the last one always).
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,

    /// Pixels per bridge pixel.
    #[arg(long, default_value_t = 2, value_name = "K", value_parser = clap::value_parser!(u64).range(1..=16))]
    pub scale: u64,

    /// GIF frames per second.
    #[arg(long, default_value_t = 10, value_name = "F", value_parser = clap::value_parser!(u32).range(1..=100))]
    pub fps: u32,

    /// The plugin to re-simulate on (default: the bridge the file names).
    #[arg(long, value_name = "P")]
    pub plugin: Option<String>,
}

/// `A..B`, `A..` or `T` (one state) as (first, end): `end` is exclusive.
fn parse_frames(s: &str) -> Result<(usize, Option<usize>), String> {
    let num = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{t}` is not a step number (use A..B, A.. or T)"))
    };
    match s.split_once("..") {
        None => {
            let t = num(s)?;
            Ok((t, Some(t + 1)))
        }
        Some((a, "")) => Ok((num(a)?, None)),
        Some((a, b)) => {
            let (a, b) = (num(a)?, num(b)?);
            if b <= a {
                return Err(format!("`{s}` is empty: B must be greater than A"));
            }
            Ok((a, Some(b)))
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct ReplayArgs {
    /// Replay files, or folders of them (every `*.replay` inside).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,

    /// The plugin to re-simulate on (default: the bridge the file names).
    #[arg(long, value_name = "P")]
    pub plugin: Option<String>,

    /// Print one JSON line per file instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Args)]
pub struct ListArgs {
    /// Show one plugin in full: its agents (bridge or host) and its options with defaults.
    #[arg(long, value_name = "P")]
    pub plugin: Option<String>,
}

#[derive(Debug, Clone, Args)]
pub struct CheckArgs {
    /// Plugin name or path; every plugin found when left out.
    #[arg(long, value_name = "P")]
    pub plugin: Option<String>,

    #[arg(long, value_name = "M")]
    pub map: Option<String>,

    #[arg(long = "option", value_name = "KEY=VALUE", value_parser = parse_option)]
    pub options: Vec<(String, serde_json::Value)>,

    /// Validate a Lua scenario against the bridge it names (or --plugin), without a full game.
    #[arg(long, value_name = "S")]
    pub scenario: Option<PathBuf>,

    /// Most environment steps per checked trajectory.
    #[arg(long, default_value_t = 10000, value_name = "N")]
    pub steps: u64,
}
