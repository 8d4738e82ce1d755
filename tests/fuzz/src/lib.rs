//! What the fuzzers feed: one function per parser of outside input, taking arbitrary bytes.
//!
//! Each function must return normally for every input: a parser either accepts the bytes or
//! refuses them with an error, and what it accepts must be usable (a map that parses plays,
//! a Tiled map survives a round trip, a decoded SC2 observation converts into planes). A
//! panic, an overflow, an out-of-bounds index, a hang or a runaway allocation is a finding.
//! The libFuzzer harness (`libfuzzer/`, run by `tests/fuzz/run.sh`) calls these; so does
//! `tests/corpus.rs`, which replays every seed and every past finding on stable Rust in the
//! ordinary test suite.
//!
//! It owns no product code and must never be a dependency of a product crate.

use std::path::{Path, PathBuf};

use bot_host_sdk::{Bridge, DirectPool};

/// A fuzz target's body: arbitrary bytes in, a normal return out.
pub type Target = fn(&[u8]);

/// The fuzz targets, by name: the name is the corpus folder and the libFuzzer binary.
pub const TARGETS: &[(&str, Target)] = &[
    ("microrts_map", microrts_map),
    ("microrts_protocol", microrts_protocol),
    ("deeprts_map", deeprts_map),
    ("elf_map", elf_map),
    ("sc2_response", sc2_response),
    ("checkpoint", checkpoint),
    ("lua_scenario", lua_scenario),
    ("warehouse_map", warehouse_map),
    ("warehouse_trace", warehouse_trace),
];

/// Inputs larger than this are skipped: every loader here reads whole files, and a bigger
/// input only slows the fuzzer down without reaching new code.
const MAX_INPUT: usize = 64 << 10;

/// Env steps a parsed map is played for (both seats bridge bots).
const PLAY_STEPS: usize = 40;

/// A microRTS map XML file: parsed with the finetuned unit table and, if it parses, played
/// by two scripted bots in the native engine.
pub fn microrts_map(data: &[u8]) {
    let Some(xml) = text(data) else { return };
    let utt = microrts::units::UnitTypeTable::new(2);
    if microrts::map::Map::parse(xml, "fuzz.xml", &utt).is_ok() {
        let path = scratch_file("map.xml", data);
        play::<microrts::MicroRts>(&["workerrush", "randombiased"], &path);
    }
}

/// A message of the microRTS socket protocol, as the engine sends it: a `getAction` state or
/// a `utt` table, in JSON or in XML, detected the way `serve` detects it. An accepted state
/// is played by two of our bots and their replies written, as `serve` would.
pub fn microrts_protocol(data: &[u8]) {
    use microrts::protocol::Language;
    let Some(body) = text(data) else { return };
    let Some(lang) = Language::of(body) else {
        return;
    };
    let _ = lang.utt_version(body);
    let utt = microrts::units::UnitTypeTable::new(2);
    let mut gs = microrts::state::GameState::empty(8, 8, &utt);
    if lang.read_state(body, &utt, &mut gs).is_ok() {
        use microrts::bots::{Bot, BotKind};
        let cells = (gs.width.max(0) * gs.height.max(0)) as usize;
        let mut pa = microrts::actions::PlayerAction::with_capacity(8);
        for kind in ["workerrush", "lightrush"].map(BotKind::from_name) {
            let mut bot = Bot::new(kind.expect("a built-in bot"), cells);
            bot.reset(1);
            pa.orders.clear();
            bot.act(&gs, 0, &mut pa);
            let mut out = String::new();
            lang.write_reply(&utt, &pa, &mut out);
        }
    }
}

/// A Deep RTS map (Tiled JSON): what parses must survive `to_tiled_json` and parse back to
/// the same map, and play.
pub fn deeprts_map(data: &[u8]) {
    let Some(json) = text(data) else { return };
    let Ok(map) = deeprts::Map::parse_tiled("fuzz.json", json) else {
        return;
    };
    let again = deeprts::Map::parse_tiled("round trip", &map.to_tiled_json())
        .unwrap_or_else(|e| panic!("a parsed map no longer parses after to_tiled_json: {e}"));
    assert_eq!(
        again.to_ascii(),
        map.to_ascii(),
        "to_tiled_json changed the map"
    );
    let path = scratch_file("map.json", data);
    play::<deeprts::DeepRts>(&["rules", "random"], &path);
}

/// An ELF Mini-RTS map file: parsed and, if it parses, played by ELF's two rule bots.
pub fn elf_map(data: &[u8]) {
    let Some(t) = text(data) else { return };
    if elf::mapfile::parse("fuzz.map", t).is_ok() {
        let path = scratch_file("fuzz.map", data);
        play::<elf::ElfBridge>(&["simple", "hitandrun"], &path);
    }
}

/// A websocket frame from an SC2 server: decoded as a `Response` as the client does; an
/// observation goes through the bridge's whole conversion (feature-layer and raw planes,
/// masks, selection pruning, the vector), a game info through the playable-area reading.
pub fn sc2_response(data: &[u8]) {
    use prost::Message;
    use sc2::proto::{Response, response};
    use sc2::{actions, observation};
    let Ok(resp) = Response::decode(data) else {
        return;
    };
    let r = 16;
    let mut planes = vec![0u8; observation::PLANES.len() * r * r];
    let mut vector = vec![0f32; observation::VECTOR.len()];
    let mut mask = vec![0u8; actions::FUNCTIONS.len()];
    let mut area = observation::Area {
        x0: 0.0,
        y0: 0.0,
        x1: 64.0,
        y1: 64.0,
    };
    match resp.response {
        Some(response::Response::GameInfo(g)) => {
            area = observation::Area::of_game(&g);
            assert!(area.x1 > area.x0 && area.y1 > area.y0, "{area:?}");
            let _ = area.cell(r, f32::MAX, f32::MIN);
        }
        Some(response::Response::Observation(o)) => {
            let obs = sc2::game::observation_of(&o);
            observation::features(&mut planes, r, obs);
            actions::features_mask(&mut mask, obs);
            observation::vector(&mut vector, obs, &planes, r);
            let mut selection: Vec<u64> = obs
                .raw_data
                .iter()
                .flat_map(|raw| raw.units.iter())
                .filter_map(|u| u.tag)
                .take(8)
                .collect();
            actions::prune_selection(&mut selection, obs);
            planes.fill(0);
            observation::raw(&mut planes, r, &area, obs, &selection);
            observation::vector(&mut vector, obs, &planes, r);
            actions::raw_mask(&mut mask, true, !selection.is_empty());
        }
        _ => {}
    }
}

/// A checkpoint file: the safetensors container, its checksum and the JSON metadata, as
/// `train --resume` and `--agent DIR` read them.
pub fn checkpoint(data: &[u8]) {
    if data.len() > MAX_INPUT {
        return;
    }
    let _ = bot_host_nn::checkpoint::Checkpoint::from_bytes(Path::new("fuzz.safetensors"), data);
}

/// A Lua scenario file: loaded in the sandbox and validated against its bridge's real spec,
/// as `bot-host check --scenario` does (every hook run once on a zeroed step), with the
/// default instruction and memory limits.
pub fn lua_scenario(data: &[u8]) {
    if data.len() > MAX_INPUT {
        return;
    }
    let path = scratch_file("scenario.lua", data);
    let limits = bot_host_scenario::Limits::default();
    let setup = bot_host_scenario::BridgeSetup {
        map: None,
        options: Default::default(),
        opponent: None,
        agent_seat: None,
    };
    let _ = bot_host_scenario::validate(&path, limits, setup, |info, setup| {
        let mut opts = serde_json::Value::Object(setup.options.clone());
        if let Some(m) = &setup.map {
            opts["map"] = m.as_str().into();
        }
        let config = serde_json::json!({ "options": opts }).to_string();
        let spec = match info.bridge.as_str() {
            "deeprts" => DirectPool::<deeprts::DeepRts>::new(&config, 1).map(|p| p.spec().clone()),
            "elf" => DirectPool::<elf::ElfBridge>::new(&config, 1).map(|p| p.spec().clone()),
            "linewars" => {
                DirectPool::<linewars::LineWars>::new(&config, 1).map(|p| p.spec().clone())
            }
            "microrts" => {
                DirectPool::<microrts::MicroRts>::new(&config, 1).map(|p| p.spec().clone())
            }
            "warehouse" => {
                DirectPool::<warehouse::Warehouse>::new(&config, 1).map(|p| p.spec().clone())
            }
            other => return Err(format!("no bridge `{other}` in the fuzzer")),
        };
        spec.map_err(|e| e.to_string())
    });
}

/// A Deep Warehouse map (JSON): what parses plays, the learner's taxi driven by the
/// `manhattan` bot among the map's co-agents (capped so the grid holds them all).
pub fn warehouse_map(data: &[u8]) {
    let Some(json) = text(data) else { return };
    let Ok(map) = warehouse::engine::Map::parse(json, "fuzz.json") else {
        return;
    };
    let cells = match map.spawn {
        warehouse::engine::SpawnStrategy::Random => (map.width * map.height) as usize,
        warehouse::engine::SpawnStrategy::Location => 2 * map.width as usize,
    };
    let coagents = map.coagents.min(cells.saturating_sub(1)).min(200);
    let path = scratch_file("map.json", data);
    let config = serde_json::json!({
        "players": ["manhattan"],
        "auto_reset": true,
        "options": { "map": path.display().to_string(), "coagents": coagents },
    })
    .to_string();
    let pool = DirectPool::<warehouse::Warehouse>::new(&config, 1);
    let mut pool = pool.unwrap_or_else(|e| panic!("a map that parses is refused: {e}"));
    if pool.reset(&[0], &[7]).is_err() {
        return;
    }
    for _ in 0..PLAY_STEPS {
        pool.step(&[0], &[]).expect("a step of a parsed map");
    }
}

/// A lockstep trace (JSON lines): replayed against the engine; any line may be refused, and
/// differences are reported, never a panic.
pub fn warehouse_trace(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let _ = warehouse::lockstep::replay_text(text, "fuzz.jsonl");
}

/// `data` as UTF-8 text within [`MAX_INPUT`] (every file loader here reads text).
fn text(data: &[u8]) -> Option<&str> {
    (data.len() <= MAX_INPUT)
        .then(|| std::str::from_utf8(data).ok())
        .flatten()
}

/// Write `data` to `name` in this process's scratch folder (the loaders take paths).
fn scratch_file(name: &str, data: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bot-host-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = dir.join(name);
    std::fs::write(&path, data).expect("scratch file");
    path
}

/// Play the map at `path` with bridge bots in both seats for [`PLAY_STEPS`] steps. The map
/// parsed, so the bridge must accept it or refuse it with an error, never panic.
fn play<B: Bridge>(bots: &[&str; 2], path: &Path) {
    let config = serde_json::json!({
        "players": bots,
        "auto_reset": true,
        "options": { "map": path.display().to_string() },
    })
    .to_string();
    let Ok(mut pool) = DirectPool::<B>::new(&config, 1) else {
        return;
    };
    if pool.reset(&[0], &[7]).is_err() {
        return;
    }
    let actions = vec![0; pool.action_buffer_len()];
    for _ in 0..PLAY_STEPS {
        if pool.step(&[0], &actions).is_err() {
            return;
        }
    }
}
