//! Protects the replay round trip on a real bridge (Deep Line Wars, in process): episodes a
//! `Recorder` wrote re-simulate to the same end on a fresh pool, and a file whose actions were
//! changed is refused at the step that changed.

use bot_host_replay::{Mismatch, Recorder, RecordingMeta, Replay, resimulate};
use bot_host_sdk::rng::Rng;
use bot_host_sdk::{DirectPool, RawPool};
use linewars::{LineWars, random_legal_actions};

const CONFIG: &str =
    r#"{"players":["host","expert"],"auto_reset":false,"options":{"map":"12x11"}}"#;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("bot-host-replay-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two envs, three episodes each, random legal host actions; the files written.
fn record(out: &std::path::Path) -> Vec<std::path::PathBuf> {
    let pool = DirectPool::<LineWars>::new(CONFIG, 2).unwrap();
    let meta = RecordingMeta {
        dir: out.to_owned(),
        bridge: "linewars".into(),
        bridge_version: "test".into(),
        config: serde_json::from_str(CONFIG).unwrap(),
        scenario: None,
    };
    let mut rec = Recorder::new(pool, Some(meta));
    let spec = rec.spec().clone();
    let mut rng = Rng::seed(3);
    let mut actions = vec![0i32; rec.action_buffer_len()];
    let mut episodes = [1usize, 1];
    rec.reset(&[0, 1], &[11, 12]).unwrap();
    let mut live = vec![0u32, 1];
    while !live.is_empty() {
        let len = spec.action.len();
        for &e in &live {
            let e = e as usize;
            let mask = rec.batch().mask_row(e).to_vec();
            random_legal_actions(
                &mask,
                &spec.action.nvec,
                &mut rng,
                &mut actions[e * len..(e + 1) * len],
            );
        }
        rec.step(&live, &actions).unwrap();
        let done: Vec<u32> = live
            .iter()
            .copied()
            .filter(|&e| rec.buffers().is_done(e as usize))
            .collect();
        for e in done {
            if episodes[e as usize] < 3 {
                episodes[e as usize] += 1;
                let seed = 100 + u64::from(e) * 10 + episodes[e as usize] as u64;
                rec.reset(&[e], &[seed]).unwrap();
            } else {
                live.retain(|&l| l != e);
            }
        }
    }
    rec.finish().unwrap()
}

#[test]
fn recorded_episodes_resimulate_to_the_same_end() {
    let out = dir("round-trip");
    let files = record(&out);
    assert_eq!(files.len(), 6);
    for f in &files {
        let replay = Replay::read(f).unwrap();
        let mut fresh = DirectPool::<LineWars>::new(&replay.head.config.to_string(), 1).unwrap();
        let v = resimulate(&mut fresh, &replay).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(v.steps, replay.steps.len());
        assert!(
            replay.end.terminated || replay.end.truncated,
            "episodes ran to their end"
        );
        assert_eq!(v.final_hash, replay.end.final_hash);
        assert_eq!(v.winner, replay.end.winner);
    }
    let bytes: u64 = files.iter().map(|f| f.metadata().unwrap().len()).sum();
    eprintln!("6 replays, {bytes} bytes");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_replay_whose_bot_actions_were_changed_is_refused_at_that_step() {
    let out = dir("tampered");
    let files = record(&out);
    let mut replay = Replay::read(&files[0]).unwrap();
    // Step 5's expert action (player slot 1), one value changed.
    let at = replay.head.host_slots * replay.head.action_len + replay.head.action_len;
    replay.steps[4][at] += 1;
    let mut fresh = DirectPool::<LineWars>::new(&replay.head.config.to_string(), 1).unwrap();
    match resimulate(&mut fresh, &replay) {
        Err(Mismatch::Action { step, player, .. }) => assert_eq!((step, player), (5, 1)),
        other => panic!("expected a refusal at step 5, got {other:?}"),
    }
    let mut replay = Replay::read(&files[0]).unwrap();
    replay.head.seed ^= 1;
    let mut fresh = DirectPool::<LineWars>::new(&replay.head.config.to_string(), 1).unwrap();
    assert!(
        resimulate(&mut fresh, &replay).is_err(),
        "another seed is another game"
    );
    std::fs::remove_dir_all(&out).unwrap();
}
