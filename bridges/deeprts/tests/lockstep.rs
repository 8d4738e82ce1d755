//! Peer test: bot-host's engine, with the original's behaviour switched on
//! (`GameConfig::with_original_bugs`), replays games recorded from the original Deep RTS C++
//! core (`bridges/deeprts/peer/record.sh`) and must print the same state, line for line, every
//! 50 ticks (10 for the scripted game) and at the end.
//!
//! Each trace's first line holds the peer's arguments; the map is named by its file in
//! `scenarios/deeprts/maps/`, a scripted game's actions are `NAME.script` beside the trace.

use deeprts::lockstep::{Setup, first_difference, run};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn replay(name: &str) {
    let dir = root().join("bridges/deeprts/tests/deeprts_traces");
    let trace_path = dir.join(format!("{name}.trace"));
    let theirs = std::fs::read_to_string(&trace_path)
        .unwrap_or_else(|e| panic!("{}: {e}", trace_path.display()));
    let (header, peer_output) = theirs
        .split_once('\n')
        .unwrap_or_else(|| panic!("{name}.trace: no header line"));
    let args: Vec<String> = header
        .strip_prefix("# args ")
        .unwrap_or_else(|| panic!("{name}.trace: the first line is not `# args ...`"))
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    let map_path = root().join(format!("scenarios/deeprts/maps/{}.json", args[0]));
    let map_text = std::fs::read_to_string(&map_path)
        .unwrap_or_else(|e| panic!("{}: {e}", map_path.display()));
    let mut args = args;
    let script = if args[4] == "script" {
        let p = dir.join(format!("{name}.script"));
        args[4] = format!("script:{}", p.display());
        Some(std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
    } else {
        None
    };
    let setup = Setup::with_script(&args[0], &map_text, &args, script.as_deref())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let ours = run(&setup).unwrap_or_else(|e| panic!("{name}: {e}"));
    if let Some((n, a, b)) = first_difference(&ours, peer_output) {
        panic!("{name}: line {n} differs\n  ours:   {a}\n  theirs: {b}");
    }
}

#[test]
fn random_play_10x10_seed_2() {
    replay("random_10x10_s2");
}

/// Multi-tile walks (harvest and combat) whose path Jump Point Search plans differently from a
/// breadth-first search (the first differences before `compat_jps_paths`, e.g. tick 689 here).
#[test]
fn random_play_10x10_seed_3() {
    replay("random_10x10_s3");
}

#[test]
fn random_play_15x15_seed_2() {
    replay("random_15x15_s2");
}

#[test]
fn random_play_10x10_seed_4() {
    replay("random_10x10_s4");
}

#[test]
fn random_play_15x15_seed_5() {
    replay("random_15x15_s5");
}

#[test]
fn random_play_15x15_lava_seed_6() {
    replay("random_lava_s6");
}

#[test]
fn random_play_lava_maze_seed_1() {
    replay("random_maze_s1");
}

#[test]
fn random_play_every_10_ticks_lava_maze_seed_2() {
    replay("random_maze_s2");
}

#[test]
fn random_play_every_10_ticks_15x15_seed_3() {
    replay("every10_15x15_s3");
}

/// one_v_one's flags: the free Town Hall (paid in the original), its selection, training.
#[test]
fn one_v_one_flags_10x10_seed_1() {
    replay("one_v_one_flags_10x10_s1");
}

#[test]
fn one_v_one_flags_every_10_ticks_15x15_seed_3() {
    replay("one_v_one_flags_15x15_s3");
}

/// A worker whose harvest walks are cut short by moves piles up more than eight queued
/// Harvesting states, which the original keeps (the last difference of the sweeps, tick 1732).
#[test]
fn one_v_one_flags_every_10_ticks_10x10_seed_74() {
    replay("one_v_one_flags_10x10_s74");
}

/// Barracks, Footmen and Archers (5000 gold and lumber).
#[test]
fn rich_10x10_seed_3() {
    replay("rich_10x10_s3");
}

#[test]
fn scripted_15x15() {
    replay("scripted_15x15");
}

#[test]
fn a_bad_trace_header_is_an_error_that_names_it() {
    let err = Setup::with_script("m", "{}", &["m".into()], None).unwrap_err();
    assert!(err.contains("usage"), "{err}");
    let args: Vec<String> = ["m", "10", "0", "1", "random:1"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let map = std::fs::read_to_string(root().join("scenarios/deeprts/maps/10x10-2p.json"))
        .expect("10x10-2p.json");
    let err = Setup::with_script("m", &map, &args, None).unwrap_err();
    assert!(err.contains("K must be positive"), "{err}");
}
