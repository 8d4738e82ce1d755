//! The bridge's contract on top of the engine: reward, cost and termination of the learner's
//! crash with its cause, truncation, observations and masks, compat defaults, determinism.

use bot_host_sdk::{DirectPool, RawPool, event_kind};
use warehouse::Warehouse;
use warehouse::bridge::{CAUSE_HIT_AGENT, CAUSE_HIT_BY_AGENT, CAUSE_WALL};
use warehouse::engine::observe::state1;
use warehouse::engine::source::below;

fn pool(options: &str, envs: usize) -> DirectPool<Warehouse> {
    let mut p = DirectPool::<Warehouse>::new(&format!(r#"{{"options": {options}}}"#), envs)
        .unwrap_or_else(|e| panic!("{options}: {e}"));
    let ids: Vec<u32> = (0..envs as u32).collect();
    let seeds: Vec<u64> = (0..envs as u64).map(|s| s + 100).collect();
    p.reset(&ids, &seeds).unwrap();
    p
}

/// Alone on the grid, pressing LEFT drives into the wall: -10, cost 1, terminated, one
/// COLLISION of player 0 with the wall cause, GAME_OVER with no winner.
#[test]
fn a_wall_crash_costs_one_and_ends_the_episode() {
    let mut p = pool(r#"{"map": "6x6", "coagents": 0}"#, 1);
    let (x0, y0) = p.bridge().world(0).taxi(0).cell().unwrap();
    for k in 0..=x0 {
        p.step(&[0], &[0]).unwrap();
        let done = k == x0;
        assert_eq!(p.terminated[0] != 0, done, "press {k}");
        if !done {
            assert_eq!((p.reward[0], p.cost[0]), (-0.00001, 0.0));
        }
    }
    assert_eq!((p.reward[0], p.cost[0], p.truncated[0]), (-10.0, 1.0, 0));
    let ev = p.env_events(0);
    let crash = ev.iter().find(|e| e.kind == event_kind::COLLISION).unwrap();
    assert_eq!((crash.player, crash.unit, crash.value), (0, 0, CAUSE_WALL));
    assert_eq!((crash.x, crash.y), (0, y0), "the last cell it stood on");
    let over = ev.iter().find(|e| e.kind == event_kind::GAME_OVER).unwrap();
    assert_eq!(over.player, -1);
}

/// Random play on the 11x11 set-up: every step with cost 1 has the learner's COLLISION event
/// and -10; the causes seen include co-agents driving into the learner.
#[test]
fn learner_crashes_carry_their_cause() {
    let mut p = pool("{}", 1);
    let mut rng = rand_pcg::Pcg64Mcg::new(7);
    let mut causes = [0u32; 4];
    let mut episodes = 0;
    while episodes < 60 {
        let a = below(&mut rng, 5) as i32;
        p.step(&[0], &[a]).unwrap();
        let mine: Vec<_> = p
            .env_events(0)
            .iter()
            .filter(|e| e.kind == event_kind::COLLISION && e.player == 0)
            .copied()
            .collect();
        if p.cost[0] == 1.0 {
            assert_eq!(mine.len(), 1);
            assert_eq!(p.reward[0], -10.0);
            assert!(p.terminated[0] != 0);
            causes[mine[0].value as usize] += 1;
        } else {
            assert!(mine.is_empty());
        }
        if p.is_done(0) {
            episodes += 1;
            p.reset(&[0], &[episodes]).unwrap();
        }
    }
    assert!(causes[CAUSE_WALL as usize] > 0, "{causes:?}");
    assert!(causes[CAUSE_HIT_BY_AGENT as usize] > 0, "{causes:?}");
    assert!(causes[CAUSE_HIT_AGENT as usize] > 0, "{causes:?}");
}

/// NOOP forever survives on an empty 6x6: truncated at max_steps, GAME_OVER names player 0.
#[test]
fn max_steps_truncates_and_a_survivor_wins() {
    let mut p = pool(r#"{"map": "6x6", "coagents": 0, "max_steps": 7}"#, 1);
    assert_eq!(p.spec().max_episode_steps, Some(7));
    for k in 0..7 {
        p.step(&[0], &[4]).unwrap();
        assert_eq!(p.truncated[0] != 0, k == 6);
    }
    let over = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, 0);
}

/// The planes are (C, H, W): plane 0 the learner's cell, plane 1 the others, plane 2 the
/// target; the vector is State1 in f32.
#[test]
fn observations_match_the_engine_state() {
    let mut p = pool(r#"{"planes": "extended", "vector": "extended"}"#, 1);
    for _ in 0..5 {
        p.step(&[0], &[4]).unwrap();
        let w = p.bridge().world(0);
        let (wd, ht) = (w.width() as usize, w.height() as usize);
        let plane = wd * ht;
        let planes = &p.planes_u8[..5 * plane];
        let t = w.taxi(0);
        if let Some((x, y)) = t.cell() {
            assert_eq!(planes[y as usize * wd + x as usize], 1);
        }
        assert_eq!(
            planes[..plane].iter().map(|&b| b as usize).sum::<usize>(),
            t.on_grid as usize
        );
        let others = w.taxis()[1..].iter().filter(|o| o.on_grid).count();
        assert_eq!(
            planes[plane..2 * plane]
                .iter()
                .map(|&b| b as usize)
                .sum::<usize>(),
            others
        );
        let (tx, ty) = t.task.unwrap().target();
        assert_eq!(planes[2 * plane + ty as usize * wd + tx as usize], 1);
        assert_eq!(
            planes[3 * plane..4 * plane]
                .iter()
                .filter(|&&b| b == 1)
                .count(),
            3
        );
        let s = state1(w, 0);
        let v = &p.vector[..21];
        for k in 0..16 {
            assert_eq!(v[k], s[k] as f32, "feature {k}");
        }
        if p.is_done(0) {
            break;
        }
    }
}

/// Masks: all legal by default; `no_walls` masks a move out of the grid; NOOP is always legal.
#[test]
fn masks_follow_the_mode() {
    let p = pool("{}", 1);
    assert_eq!(p.mask[..5], [1; 5]);
    let p = pool(r#"{"map": "6x6", "coagents": 0, "mask": "no_walls"}"#, 1);
    let t = p.bridge().world(0).taxi(0).clone();
    let m = &p.mask[..5];
    assert_eq!(m[0] == 0, t.x == 0);
    assert_eq!(m[1] == 0, t.x == 5);
    assert_eq!(m[2] == 0, t.y == 0);
    assert_eq!(m[3] == 0, t.y == 5);
    assert_eq!(m[4], 1);
}

/// compat switches respawn off, ends on any crash and drops the time limit; an explicit
/// option still wins.
#[test]
fn compat_changes_the_defaults_it_names() {
    let p = pool(r#"{"compat": true}"#, 1);
    let s = p.bridge().settings();
    assert!(!s.world.respawn && s.end_on_any_crash && s.max_steps == 0);
    assert_eq!(p.spec().max_episode_steps, None);
    let p = pool(r#"{"compat": true, "respawn": true, "max_steps": 9}"#, 1);
    let s = p.bridge().settings();
    assert!(s.world.respawn && s.max_steps == 9);
    let p = pool("{}", 1);
    let s = p.bridge().settings();
    assert!(s.world.respawn && !s.end_on_any_crash && s.max_steps == 1000);
    assert_eq!(s.world.taxis, 11);
}

/// Same seed, same trajectory (rewards, observations, events) in two pools; another seed
/// another one.
#[test]
fn same_seed_same_trajectory() {
    let run = |seed: u64| {
        let mut p = DirectPool::<Warehouse>::new(r#"{"options": {"map": "22x22"}}"#, 1).unwrap();
        p.reset(&[0], &[seed]).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::new(1);
        let mut trace = Vec::new();
        for _ in 0..300 {
            let a = below(&mut rng, 5) as i32;
            p.step(&[0], &[a]).unwrap();
            trace.push((
                p.reward[0].to_bits(),
                p.planes_u8.clone(),
                p.env_events(0).to_vec(),
            ));
            if p.is_done(0) {
                p.reset(&[0], &[seed + 1]).unwrap();
            }
        }
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

/// Rendering fills the frame the spec announces, with more than one colour.
#[test]
fn render_draws_the_grid() {
    let mut p = pool("{}", 1);
    let f = p.render(0).unwrap().unwrap();
    assert_eq!(f.rgb.len(), 11 * 16 * 11 * 16 * 3);
    assert!(f.rgb.iter().any(|&b| b != f.rgb[0]));
}
