//! Lockstep against the Python original: every episode of every trace under `tests/traces/`
//! (`probe-original.jsonl`, recorded from `cair/deep-warehouse` by `record_probe.py`, and one
//! written by hand from the spec's rules) replays with no difference; and the replay does
//! notice a difference when there is one.

use std::path::PathBuf;

use warehouse::lockstep::{replay_files, replay_text};

fn traces() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/traces");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "jsonl"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_recorded_episode_replays_tick_for_tick() {
    let files = traces();
    assert!(!files.is_empty());
    let r = replay_files(&files).unwrap();
    eprintln!("{} over {} file(s)", r.summary(), files.len());
    assert_eq!(r.differences, 0, "{}\n{}", r.summary(), r.first.join("\n"));
    assert!(r.episodes >= 17 && r.ticks >= 698, "{}", r.summary());
}

fn handwritten() -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/traces/handwritten-5x5.jsonl");
    std::fs::read_to_string(p).unwrap()
}

/// A changed field, a missing order and an unparsable line are each reported, naming the
/// line, tick and field.
#[test]
fn the_replay_reports_differences() {
    let text = handwritten();
    let first = text.lines().next().unwrap();
    let mut ep: serde_json::Value = serde_json::from_str(first).unwrap();
    ep["ticks"][2]["agents"][1][3] = serde_json::json!(1);
    let r = replay_text(&ep.to_string(), "mutated").unwrap();
    assert_eq!(r.differences, 1, "{:?}", r.first);
    assert!(
        r.first[0].starts_with("mutated:1 tick 3: agent 1 heading"),
        "{:?}",
        r.first
    );
    assert_eq!(r.ticks, 3, "the episode stops at its first difference");

    let second = text.lines().nth(1).unwrap();
    let mut ep: serde_json::Value = serde_json::from_str(second).unwrap();
    ep["ticks"][3]["orders"] = serde_json::json!([]);
    let r = replay_text(&ep.to_string(), "dry").unwrap();
    assert!(
        r.first[0].contains("tick 4: orders went to taxis [0], the trace has []"),
        "{:?}",
        r.first
    );

    let mut ep: serde_json::Value = serde_json::from_str(second).unwrap();
    ep["ticks"][0]["state1"][0] = serde_json::json!(0.8 + 1e-9);
    let r = replay_text(&ep.to_string(), "s1").unwrap();
    assert!(r.first[0].contains("state1[0]"), "{:?}", r.first);

    let e = replay_text("{\"setup\": 1}\n", "bad").unwrap_err();
    assert!(e.starts_with("bad:1: not a trace episode"), "{e}");
}
