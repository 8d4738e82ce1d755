//! The plugin contract through `DirectPool`: spec, observation bounds, masks, rewards and
//! events, the actions bots report and stand-ins, and refusal of bad input; the conformance
//! suite (determinism, bounds, bots, bad input) runs on the bridge in-process.

use bot_host_sdk::{DirectPool, event_kind};
use elf::ElfBridge;

fn pool(config: &str, n: usize) -> DirectPool<ElfBridge> {
    DirectPool::<ElfBridge>::new(config, n).unwrap_or_else(|e| panic!("{config}: {e}"))
}

fn err(config: &str) -> String {
    match DirectPool::<ElfBridge>::new(config, 1) {
        Ok(_) => panic!("{config} should be refused"),
        Err(e) => e.0,
    }
}

/// Deterministic choice among the legal actions of each row.
fn pick(mask: &[u8], salt: u64) -> Vec<i32> {
    mask.chunks(9)
        .enumerate()
        .map(|(row, m)| {
            let legal: Vec<i32> = (0..9).filter(|&a| m[a as usize] == 1).collect();
            legal[((salt.wrapping_mul(2654435761) >> 7) as usize + row) % legal.len()]
        })
        .collect()
}

fn check_bounds(p: &DirectPool<ElfBridge>) {
    let s = p.spec();
    for &v in &p.planes_f32 {
        assert!(v >= s.planes.low && v <= s.planes.high, "plane value {v}");
    }
    for row in p.vector.chunks(s.vector.len()) {
        for (i, &v) in row.iter().enumerate() {
            assert!(
                v >= s.vector.low[i] && v <= s.vector.high[i],
                "{} = {v}",
                s.vector.names[i]
            );
        }
    }
    for m in p.mask.chunks(9) {
        assert!(m.contains(&1), "a row with no legal action");
        assert_eq!(m[0], 1, "idle is always legal");
    }
}

#[test]
fn default_spec_is_a_learner_against_simple() {
    let p = pool("", 1);
    let s = p.spec();
    assert_eq!(s.players.len(), 2);
    assert_eq!(s.host_slots(), 1);
    assert_eq!(s.action.nvec, vec![9]);
    assert_eq!(
        (s.planes.channels, s.planes.height, s.planes.width),
        (13, 20, 20)
    );
    assert_eq!(s.max_episode_steps, Some(601)); // ticks 0..=30 000, 50 a step
    assert_eq!(s.render.map(|r| (r.width, r.height)), Some((320, 320)));
    let d = <ElfBridge as bot_host_sdk::Bridge>::describe();
    assert_eq!(d.bots, vec!["simple", "hitandrun", "random", "rangerush"]);
    assert_eq!(d.best, "rangerush");
    let names: Vec<&str> = d.options.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names.len(), 15);
    for (name, default) in [
        ("frame_skip", serde_json::json!(50)),
        ("map", serde_json::json!("generated")),
        ("latest_start_decay", serde_json::json!(0.7)),
        ("backup", serde_json::json!("simple")),
    ] {
        let o = d.options.iter().find(|o| o.name == name).unwrap();
        assert_eq!(o.default, default, "{name}");
    }
}

#[test]
fn conformance() {
    bot_host_conformance::check(
        &bot_host_sdk::Direct::<ElfBridge>::new(),
        &bot_host_conformance::Settings::default(),
    )
    .assert_passed();
}

/// Plays one game to its end with `actions` per step; returns, per step, what player 0 took
/// and the env's events, and the final reward of host slot 0.
fn play(config: &str, actions: &[i32], seed: u64) -> (Vec<i32>, Vec<String>, f32) {
    let mut p = pool(config, 1);
    p.reset(&[0], &[seed]).unwrap();
    let (mut taken, mut events) = (Vec::new(), Vec::new());
    for _ in 0..1000 {
        p.step(&[0], actions).unwrap();
        taken.push(p.taken(0, 0)[0]);
        events.extend(p.env_events(0).iter().map(|e| format!("{e:?}")));
        if p.is_done(0) {
            return (taken, events, p.reward[0]);
        }
    }
    panic!("{config}: the game did not end");
}

/// A host seat that delegates every step to its stand-in plays exactly the game the stand-in
/// bot plays in that seat, and `taken` reports the same decisions both ways.
#[test]
fn a_delegating_host_seat_plays_as_its_stand_in_bot() {
    for bot in ["simple", "random"] {
        let own = format!(r#"{{"players":["{bot}","host"]}}"#);
        let stood = format!(r#"{{"players":["host","host"],"stand_ins":["{bot}",null]}}"#);
        let (t_own, ev_own, _) = play(&own, &[0], 4);
        let (t_stood, ev_stood, _) = play(&stood, &[-1, 0], 4);
        assert_eq!(t_own, t_stood, "{bot}");
        assert_eq!(ev_own, ev_stood, "{bot}");
        assert!(t_own.iter().all(|a| (0..9).contains(a)), "{bot}: {t_own:?}");
        assert!(
            t_own.iter().any(|&a| a != 0),
            "{bot} never reported a non-idle action"
        );
    }
}

/// A host seat that sends its action reports it; one without a stand-in may not delegate.
#[test]
fn host_actions_are_reported_and_delegation_needs_a_stand_in() {
    let mut p = pool(r#"{"players":["host","simple"]}"#, 1);
    p.reset(&[0], &[1]).unwrap();
    p.step(&[0], &[1]).unwrap();
    assert_eq!(p.taken(0, 0), [1]);
    assert!((0..9).contains(&p.taken(0, 1)[0]));
    let e = p.step(&[0], &[-1]).unwrap_err().0;
    assert!(e.contains("no stand-in"), "{e}");
}

#[test]
fn feature_sets_have_elf_plane_counts() {
    for (name, c) in [("basic", 13), ("history", 22), ("prev_seen", 35)] {
        let mut p = pool(&format!(r#"{{"options":{{"features":"{name}"}}}}"#), 1);
        assert_eq!(p.spec().planes.channels, c);
        assert_eq!(p.spec().planes.names.len(), c);
        p.reset(&[0], &[5]).unwrap();
        check_bounds(&p);
    }
}

/// Play whole games; every value stays within the spec; one GAME_OVER per episode.
#[test]
fn observations_stay_in_bounds_and_games_end() {
    let cfg =
        r#"{"players":["host","hitandrun"],"options":{"features":"prev_seen","frame_skip":25}}"#;
    let mut p = pool(cfg, 2);
    p.reset(&[0, 1], &[11, 12]).unwrap();
    check_bounds(&p);
    let mut done = [false; 2];
    let mut step = 0u64;
    while !(done[0] && done[1]) && step < 2000 {
        let ids: Vec<u32> = (0..2).filter(|&e| !done[e as usize]).collect();
        let acts = pick(&p.mask, step);
        p.step(&ids, &acts).unwrap();
        check_bounds(&p);
        for &e in &ids {
            let ev = p.env_events(e as usize);
            let over = p.terminated[e as usize] == 1 || p.truncated[e as usize] == 1;
            let n_over = ev
                .iter()
                .filter(|x| x.kind == event_kind::GAME_OVER)
                .count();
            assert_eq!(n_over, usize::from(over));
            if over {
                done[e as usize] = true;
                let r = p.reward[e as usize];
                if p.terminated[e as usize] == 1 {
                    assert!(r == 1.0 || r == -1.0);
                }
            }
        }
        step += 1;
    }
    assert!(
        done[0] && done[1],
        "games should end well within 2000 steps of 25 ticks"
    );
}

/// Same seeds, same trajectory, whether the envs are stepped one at a time or together, with a
/// `random` bot drawing from its stream (the conformance suite compares all-host line-ups only).
#[test]
fn same_seed_same_trajectory_at_any_batch_size() {
    let cfg = r#"{"players":["host","random"],"options":{"frame_skip":20,"features":"history"}}"#;
    let seeds = [3u64, 4, 5];
    let mut batch = pool(cfg, 3);
    let mut single: Vec<_> = (0..3).map(|_| pool(cfg, 1)).collect();
    batch.reset(&[0, 1, 2], &seeds).unwrap();
    for (i, s) in single.iter_mut().enumerate() {
        s.reset(&[0], &[seeds[i]]).unwrap();
    }
    let per = batch.spec().planes.len();
    for step in 0..150u64 {
        let acts = pick(&batch.mask, step);
        let live: Vec<u32> = (0..3)
            .filter(|&e| batch.terminated[e] == 0 && batch.truncated[e] == 0)
            .map(|e| e as u32)
            .collect();
        if live.is_empty() {
            break;
        }
        batch.step(&live, &acts).unwrap();
        for &e in &live {
            let e = e as usize;
            let s = &mut single[e];
            s.step(&[0], &acts[e..e + 1]).unwrap();
            assert_eq!(
                s.planes_f32[..],
                batch.planes_f32[e * per..(e + 1) * per],
                "env {e} step {step}"
            );
            assert_eq!(s.vector[..], batch.vector[e * 9..(e + 1) * 9]);
            assert_eq!(s.mask[..], batch.mask[e * 9..(e + 1) * 9]);
            assert_eq!(s.reward[0], batch.reward[e]);
            assert_eq!(s.cost[0], batch.cost[e]);
            assert_eq!(s.env_events(0), batch.env_events(e));
        }
    }
}

#[test]
fn two_host_slots_get_mirrored_rewards() {
    let mut p = pool(
        r#"{"players":["host","host"],"options":{"max_tick":40000}}"#,
        1,
    );
    assert_eq!(p.spec().host_slots(), 2);
    p.reset(&[0], &[9]).unwrap();
    for step in 0..2000 {
        // Player 0 attacks whenever it can, player 1 idles.
        let a0 = if p.mask[5] == 1 {
            5
        } else if p.mask[3] == 1 {
            3
        } else {
            0
        };
        p.step(&[0], &[a0, 0]).unwrap();
        if p.terminated[0] == 1 || p.truncated[0] == 1 {
            assert_eq!(p.reward[0], -p.reward[1]);
            return;
        }
        assert_eq!((p.reward[0], p.reward[1]), (0.0, 0.0), "step {step}");
    }
    panic!("the game did not end");
}

#[test]
fn events_report_creation_damage_and_gathering() {
    let mut p = pool(
        r#"{"players":["host","simple"],"options":{"frame_skip":100}}"#,
        1,
    );
    p.reset(&[0], &[1]).unwrap();
    let mut kinds = std::collections::BTreeSet::new();
    for _ in 0..60 {
        // Build workers, barracks and troops when possible.
        let a = [4, 3, 2, 1, 5, 0]
            .into_iter()
            .find(|&a| p.mask[a] == 1)
            .unwrap_or(0) as i32;
        p.step(&[0], &[a]).unwrap();
        kinds.extend(p.env_events(0).iter().map(|e| e.kind));
        if p.terminated[0] == 1 || p.truncated[0] == 1 {
            break;
        }
    }
    for k in [
        event_kind::UNIT_CREATED,
        event_kind::RESOURCE_GATHERED,
        event_kind::BUILDING_DONE,
    ] {
        assert!(kinds.contains(&k), "no event of kind {k}: {kinds:?}");
    }
}

#[test]
fn stepping_a_finished_episode_is_an_error_and_the_pool_survives() {
    let mut p = pool(r#"{"options":{"max_tick":60,"frame_skip":50}}"#, 2);
    assert!(
        p.step(&[0], &[0, 0])
            .unwrap_err()
            .0
            .contains("reset it first")
    );
    p.reset(&[0, 1], &[1, 2]).unwrap();
    p.step(&[0, 1], &[0, 0]).unwrap();
    p.step(&[0, 1], &[0, 0]).unwrap();
    assert_eq!(p.truncated[0], 1, "60 ticks cut the game");
    let e = p.step(&[1], &[0, 0]).unwrap_err();
    assert!(
        e.0.starts_with("env 1:") && e.0.ends_with("reset it first"),
        "{e}"
    );
    p.reset(&[1], &[3]).unwrap();
    p.step(&[1], &[0, 0]).unwrap();
    // Out-of-range actions are refused by the SDK before they reach the game.
    assert!(p.step(&[1], &[0, 9]).is_err());
}

#[test]
fn auto_reset_starts_the_next_episode() {
    let mut p = pool(
        r#"{"auto_reset":true,"options":{"max_tick":100,"frame_skip":50}}"#,
        1,
    );
    p.reset(&[0], &[1]).unwrap();
    p.step(&[0], &[0]).unwrap();
    p.step(&[0], &[0]).unwrap();
    assert_eq!(p.truncated[0], 0, "tick 100 is still to play");
    p.step(&[0], &[0]).unwrap();
    assert_eq!(p.truncated[0], 1);
    p.step(&[0], &[0]).unwrap();
    assert_eq!(p.truncated[0], 0);
}

#[test]
fn bad_options_players_and_maps_are_refused_with_names() {
    assert!(err(r#"{"options":{"colour":1}}"#).contains("unknown option `colour`"));
    assert!(err(r#"{"options":{"frame_skip":0}}"#).contains("frame_skip"));
    assert!(err(r#"{"options":{"features":"all"}}"#).contains("basic | history | prev_seen"));
    assert!(err(r#"{"options":{"mask":"some"}}"#).contains("effective | all"));
    assert!(err(r#"{"options":{"cost":"lava"}}"#).contains("units_lost"));
    assert!(err(r#"{"options":{"stall_limit":-1}}"#).contains("stall_limit"));
    assert!(err(r#"{"options":{"fow":"yes"}}"#).contains("fow"));
    let e = err(r#"{"players":["host","rusher"]}"#);
    assert!(
        e.contains("rusher") && e.contains("simple, hitandrun, random, rangerush"),
        "{e}"
    );
    assert!(err(r#"{"players":["host"]}"#).contains("2 player slots"));
    assert!(err(r#"{"players":["host","external"]}"#).contains("external"));
    assert!(err(r#"{"options":{"map":"/nonexistent/x.map"}}"#).contains("/nonexistent/x.map"));
}

#[test]
fn map_files_load_and_bad_ones_name_the_line() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/elf/open_field.map"
    );
    let mut p = pool(&format!(r#"{{"options":{{"map":"{path}"}}}}"#), 1);
    p.reset(&[0], &[1]).unwrap();
    check_bounds(&p);
    p.step(&[0], &[1]).unwrap();
    let cases = [
        ("unit 0 base 3 3\n", "line 1: the first entry must be `size"),
        (
            "size 20 20\nunit 0 tank 3 3\n",
            "line 2: unknown unit type `tank`",
        ),
        (
            "size 20 20\nunit 2 base 3 3\n",
            "line 2: player 2 is not 0 or 1",
        ),
        (
            "size 20 20\nunit 0 base 30 3\n",
            "line 2: cell (30, 3) is outside",
        ),
        (
            "size 20 20\nunit 0 base x 3\n",
            "line 2: x `x` is not a valid number",
        ),
        (
            "size 20 20\nunit 0 worker 3 3 99\n",
            "line 2: hp 99 is outside 1..=50",
        ),
        ("size 2 20\n", "line 1: size 2x20 is outside"),
        ("size 20 20\nlava 1 1\n", "line 2: unknown entry `lava`"),
        (
            "size 20 20\nunit 0 base 3 3\nunit 1 worker 3.2 3\n",
            "overlaps",
        ),
        (
            "size 20 20\nwall 3 3\nunit 0 base 3 3\n",
            "stands on a wall",
        ),
        ("# nothing\n", "empty"),
    ];
    for (text, want) in cases {
        let e = elf::mapfile::parse("t.map", text).unwrap_err();
        assert!(e.contains("t.map") && e.contains(want), "{text:?}: {e}");
    }
}

#[test]
fn render_draws_a_frame_of_the_spec_size() {
    let mut p = pool("", 1);
    p.reset(&[0], &[2]).unwrap();
    let r = p.spec().render.unwrap();
    let mut rgb = vec![0u8; r.width * r.height * 3];
    bot_host_sdk::Bridge::render(p.bridge(), 0, &mut rgb).unwrap();
    assert!(
        rgb.chunks(3).any(|c| c == [60, 120, 255]),
        "player 0 is drawn"
    );
    assert!(
        rgb.chunks(3).any(|c| c == [235, 70, 60]),
        "player 1 is drawn"
    );
    assert!(bot_host_sdk::Bridge::render(p.bridge(), 0, &mut rgb[..10]).is_err());
}

#[test]
fn costs_count_lost_units() {
    let mut p = pool(
        r#"{"players":["host","hitandrun"],"options":{"frame_skip":50}}"#,
        1,
    );
    p.reset(&[0], &[21]).unwrap();
    let mut total = 0.0;
    for _ in 0..600 {
        p.step(&[0], &[0]).unwrap();
        total += p.cost[0];
        if p.terminated[0] == 1 || p.truncated[0] == 1 {
            break;
        }
    }
    assert_eq!(p.reward[0], -1.0, "an idle learner loses to hitandrun");
    assert!(total >= 1.0, "losing the base costs at least one unit");
}

/// The tick an env's current episode is at, from the `tick / max_tick` vector entry.
fn start_tick(p: &DirectPool<ElfBridge>, env: usize, max_tick: f32) -> i32 {
    (p.vector[env * 9 + 1] * max_tick).round() as i32
}

/// ELF's curriculum (`MixedAI`): the first game starts with the learner; from the second on,
/// `backup` has played the host seat up to a tick drawn from 0..=latest_start, decaying
/// `latest_start` after every game. The draws depend only on the seeds and the reset count.
#[test]
fn latest_start_lets_the_backup_open_the_game() {
    let config = r#"{"options":{"latest_start":1000,"latest_start_decay":1.0}}"#;
    let starts = |seeds: &[u64]| {
        let mut p = pool(config, 1);
        seeds
            .iter()
            .map(|&s| {
                p.reset(&[0], &[s]).unwrap();
                check_bounds(&p);
                start_tick(&p, 0, 30_000.0)
            })
            .collect::<Vec<_>>()
    };
    let seeds: Vec<u64> = (1..=12).collect();
    let a = starts(&seeds);
    assert_eq!(a[0], 0, "the first game has no backup");
    assert!(a.iter().all(|&t| (0..=1000).contains(&t)), "{a:?}");
    assert!(a[1..].iter().filter(|&&t| t > 0).count() >= 10, "{a:?}");
    assert_eq!(a, starts(&seeds), "same seeds, same starts");
    // Decay 0: from the second game on, latest_start is 0 again.
    let mut p = pool(
        r#"{"options":{"latest_start":1000,"latest_start_decay":0}}"#,
        1,
    );
    for s in 1..5 {
        p.reset(&[0], &[s]).unwrap();
        assert_eq!(start_tick(&p, 0, 30_000.0), 0);
    }
    // Off by default.
    let mut p = pool("", 1);
    for s in 1..5 {
        p.reset(&[0], &[s]).unwrap();
        assert_eq!(start_tick(&p, 0, 30_000.0), 0);
    }
}

#[test]
fn bad_curriculum_options_are_refused_with_names() {
    assert!(err(r#"{"options":{"latest_start":-1}}"#).contains("latest_start"));
    assert!(err(r#"{"options":{"latest_start":40000}}"#).contains("max_tick"));
    assert!(err(r#"{"options":{"latest_start_decay":1.5}}"#).contains("latest_start_decay"));
    let e = err(r#"{"options":{"backup":"rusher"}}"#);
    assert!(
        e.contains("rusher") && e.contains("simple | hitandrun | random | rangerush"),
        "{e}"
    );
}
