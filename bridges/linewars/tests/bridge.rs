//! The bridge through `DirectPool`: options and line-ups, spec and bounds, rewards, costs,
//! events, episode handling, perspective, render, and determinism across batch sizes.

mod common;

use bot_host_sdk::{Bridge, DirectPool, Rng, event_kind};
use common::{HostPolicy, play};
use linewars::LineWars;
use linewars::random_legal_actions;

fn pool(config: &str, n: usize) -> DirectPool<LineWars> {
    DirectPool::<LineWars>::new(config, n).unwrap_or_else(|e| panic!("{config}: {e}"))
}

fn create_err(config: &str) -> String {
    DirectPool::<LineWars>::new(config, 1)
        .err()
        .unwrap_or_else(|| panic!("{config} was accepted"))
        .0
}

#[test]
fn describe_lists_bots_maps_and_options() {
    let d = LineWars::describe();
    assert_eq!(d.name, "linewars");
    assert_eq!(d.best, "expert");
    assert_eq!(d.bots, ["expert", "idle"]);
    for m in [
        "30x11", "24x24", "11x11", "12x11", "22x22", "40x30", "64x64",
    ] {
        assert!(d.maps.iter().any(|n| n == m), "{m}");
    }
    for o in [
        "rules",
        "actions",
        "map",
        "width",
        "height",
        "tick_limit",
        "frame_skip",
        "reward",
    ] {
        assert!(d.options.iter().any(|d| d.name == o), "{o}");
    }
    for o in [
        "cost",
        "compat_2017",
        "compat_armor_bug",
        "compat_reload_bug",
    ] {
        assert!(d.options.iter().any(|d| d.name == o), "{o}");
    }
}

#[test]
fn bad_options_and_players_are_refused_with_clear_messages() {
    let cases = [
        (
            r#"{"options": {"rules": "2018"}}"#,
            "option `rules` = \"2018\": expected choice 2017 | head",
        ),
        (
            r#"{"options": {"actions": "x"}}"#,
            "dlw13 | seed12 | head12",
        ),
        (
            r#"{"options": {"map": "nowhere"}}"#,
            "unknown map `nowhere`",
        ),
        (
            r#"{"options": {"map": "2x11"}}"#,
            "width 2 is outside 4..=128",
        ),
        (
            r#"{"options": {"height": 1}}"#,
            "option `height` = 1: expected integer 2..=128",
        ),
        (
            r#"{"options": {"width": "wide"}}"#,
            "option `width` = \"wide\": expected integer 4..=128",
        ),
        (
            r#"{"options": {"frame_skip": 0}}"#,
            "option `frame_skip` = 0: expected integer 1..=10000",
        ),
        (r#"{"options": {"reward": "dense"}}"#, "terminal | shaped"),
        (r#"{"options": {"cost": "gold"}}"#, "health_lost | none"),
        (
            r#"{"options": {"compat_armor_bug": 1}}"#,
            "option `compat_armor_bug` = 1: expected bool true | false",
        ),
        (r#"{"options": {"colour": 1}}"#, "unknown option `colour`"),
        (r#"{"players": ["host"]}"#, "exactly 2 player slots"),
        (
            r#"{"players": ["host", "expert", "idle"]}"#,
            "exactly 2 player slots",
        ),
        (
            r#"{"players": ["host", "rusher"]}"#,
            "unknown player `rusher` (valid: host, expert, idle)",
        ),
        (
            r#"{"players": ["external", "expert"]}"#,
            "`external` is not supported",
        ),
        (
            r#"{"options": {"map": "/no/such/map.json"}}"#,
            "map file `/no/such/map.json`",
        ),
    ];
    for (config, want) in cases {
        let e = create_err(config);
        assert!(e.contains(want), "{config}: got `{e}`, want `{want}`");
    }
}

#[test]
fn map_files_are_read_and_checked() {
    let dir = std::env::temp_dir().join(format!("linewars-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, r#"{"name": "seed", "width": 12, "height": 11}"#).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"width": 12, "height": 0}"#).unwrap();
    let p = pool(
        &format!(r#"{{"options": {{"map": "{}"}}}}"#, good.display()),
        1,
    );
    assert_eq!((p.spec().planes.width, p.spec().planes.height), (12, 11));
    let e = create_err(&format!(r#"{{"options": {{"map": "{}"}}}}"#, bad.display()));
    assert!(e.contains("bad.json") && e.contains("height 0"), "{e}");
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/linewars/seed-40x30.json"
    );
    let p = pool(&format!(r#"{{"options": {{"map": "{shipped}"}}}}"#), 1);
    assert_eq!((p.spec().planes.width, p.spec().planes.height), (40, 30));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn spec_matches_options() {
    let p = pool(r#"{"options": {"map": "12x11", "actions": "seed12"}}"#, 2);
    let s = p.spec();
    assert_eq!(
        (s.planes.channels, s.planes.height, s.planes.width),
        (18, 11, 12)
    );
    assert_eq!(s.action.nvec, [12]);
    assert_eq!(s.players.len(), 2);
    assert_eq!(s.host_slots(), 1);
    assert_eq!(s.max_episode_steps, Some(599));
    assert_eq!(s.render.map(|r| (r.width, r.height)), Some((96, 88)));
    let p = pool(r#"{"options": {"compat_2017": true}}"#, 1);
    assert_eq!(p.spec().max_episode_steps, Some(600));
    assert_eq!(p.spec().action.nvec, [13]);
    let p = pool(r#"{"options": {"tick_limit": 0}}"#, 1);
    assert_eq!(p.spec().max_episode_steps, None);
}

/// Play random legal games in every configuration and check bounds, masks and flags.
#[test]
fn observations_stay_in_bounds_and_legal_actions_never_fail() {
    let configs = [
        r#"{"players": ["host", "host"], "options": {"map": "11x11", "tick_limit": 800}}"#,
        r#"{"players": ["host", "expert"], "options": {"rules": "head", "map": "12x11", "tick_limit": 400}}"#,
        r#"{"players": ["expert", "host"], "options": {"actions": "seed12", "compat_2017": true, "tick_limit": 1500}}"#,
        r#"{"players": ["host", "idle"], "options": {"actions": "head12", "map": "4x2", "frame_skip": 3, "tick_limit": 600}}"#,
    ];
    for config in configs {
        let mut p = pool(config, 3);
        let spec = p.spec().clone();
        let rows = spec.host_slots();
        let nvec = spec.action.nvec.clone();
        let m = spec.action.mask_len();
        p.reset(&[0, 1, 2], &[5, 6, 7]).unwrap();
        let mut rng = Rng::seed(11);
        let mut actions = vec![0; p.action_buffer_len()];
        let mut done = [false; 3];
        for _ in 0..2000 {
            let live: Vec<u32> = (0..3u32).filter(|&e| !done[e as usize]).collect();
            if live.is_empty() {
                break;
            }
            assert!(p.planes_u8.iter().all(|&v| v <= 1), "{config}");
            for (i, v) in p.vector.iter().enumerate() {
                let f = i % spec.vector.len();
                assert!(
                    (spec.vector.low[f]..=spec.vector.high[f]).contains(v),
                    "{config}: feature {} = {v}",
                    spec.vector.names[f]
                );
            }
            for row in 0..3 * rows {
                let mask = &p.mask[row * m..(row + 1) * m];
                assert!(mask.contains(&1), "{config}: no legal action");
                random_legal_actions(mask, &nvec, &mut rng, &mut actions[row..row + 1]);
            }
            p.step(&live, &actions).unwrap();
            for &e in &live {
                let e = e as usize;
                assert_eq!(p.truncated[e], 0);
                for ev in p
                    .env_events(e)
                    .iter()
                    .filter(|ev| ev.kind == event_kind::ACTION_FAILED)
                {
                    // Only a simultaneous build on the cell player 1 just took may fail.
                    let name = &spec.action.names[0][ev.value as usize];
                    let explained = ev.player == 1 && name.starts_with("build_") && rows == 2;
                    let compat_queue = config.contains("compat_2017") && name.starts_with("buy_");
                    if !explained && !compat_queue {
                        panic!("{config}: player {} failed a legal {name}", ev.player);
                    }
                }
                if p.terminated[e] != 0 {
                    done[e] = true;
                }
            }
        }
        assert!(
            done.iter().all(|&d| d),
            "{config}: games ended at the tick limit"
        );
    }
}

#[test]
fn stepping_a_finished_episode_is_an_error_and_the_pool_survives() {
    let mut p = pool(r#"{"options": {"tick_limit": 30}}"#, 2);
    let err = p.step(&[0], &[12, 12]).unwrap_err().0;
    assert!(err.contains("env 0") && err.contains("reset"), "{err}");
    p.reset(&[0, 1], &[1, 2]).unwrap();
    p.step(&[0, 1], &[12, 12]).unwrap();
    assert_eq!(p.terminated, [0, 0]);
    p.step(&[0, 1], &[12, 12]).unwrap();
    assert_eq!(
        p.terminated,
        [1, 1],
        "ticks 10..30: 2 steps of 10 ticks, then over"
    );
    let err = p.step(&[1], &[12, 12]).unwrap_err().0;
    assert!(
        err.starts_with("env 1: ") && err.ends_with("reset it first"),
        "{err}"
    );
    p.reset(&[1], &[3]).unwrap();
    p.step(&[1], &[12, 12]).unwrap();
    assert_eq!(p.terminated[1], 0);
    // Auto-reset: the finished step keeps its flags and reward, the env starts again.
    let mut p = pool(
        r#"{"auto_reset": true, "players": ["host", "idle"], "options": {"tick_limit": 20}}"#,
        1,
    );
    p.reset(&[0], &[1]).unwrap();
    p.step(&[0], &[12]).unwrap();
    assert_eq!((p.terminated[0], p.reward[0]), (1, 1.0));
    p.step(&[0], &[12]).unwrap();
}

#[test]
fn terminal_reward_cost_and_events() {
    // Idle opponent; the host sends militia into an empty lane on a 6-wide map.
    let config = r#"{"players": ["idle", "host"], "options": {"map": "6x3", "tick_limit": 0}}"#;
    let mut p = pool(config, 1);
    p.reset(&[0], &[9]).unwrap();
    let mut created = 0;
    let mut lives = 0;
    let mut cost = 0.0;
    let mut last = None;
    for _ in 0..1000 {
        p.step(&[0], &[4]).unwrap(); // buy militia
        for ev in p.env_events(0) {
            match ev.kind {
                event_kind::UNIT_CREATED => {
                    assert_eq!((ev.player, ev.unit, ev.x), (1, 0, 5));
                    created += 1;
                }
                event_kind::LIFE_LOST => {
                    assert_eq!((ev.player, ev.x, ev.value), (0, 0, 1.0));
                    lives += 1;
                }
                event_kind::GAME_OVER => last = Some(ev.player),
                _ => {}
            }
        }
        cost += p.cost[0];
        if p.terminated[0] != 0 {
            break;
        }
        assert_eq!(p.reward[0], 0.0);
    }
    assert_eq!(last, Some(1));
    assert_eq!(p.reward[0], 1.0);
    assert_eq!(lives, 50);
    assert!(created >= 50);
    assert_eq!(cost, 0.0, "the host lost no health");

    // The other side: the host idles and is overrun; its cost is the health it lost.
    let config = r#"{"players": ["host", "host"], "options": {"map": "6x3", "reward": "shaped", "tick_limit": 0}}"#;
    let mut p = pool(config, 1);
    p.reset(&[0], &[9]).unwrap();
    let (mut cost0, mut steps) = (0.0, 0);
    loop {
        p.step(&[0], &[12, 4]).unwrap();
        steps += 1;
        cost0 += p.cost[0];
        if p.terminated[0] != 0 {
            break;
        }
        assert_eq!(p.reward[0], 0.0, "no-op shaping is 0");
        assert!(p.reward[1] == 0.1 || p.reward[1] == -1.0, "{}", p.reward[1]);
    }
    assert_eq!((p.reward[0], p.reward[1], cost0), (-1.0, 1.0, 50.0));
    assert!(steps > 50);
}

#[test]
fn player_2_sees_the_map_mirrored() {
    let config = r#"{"players": ["host", "host"], "options": {"map": "10x4"}}"#;
    let mut p = pool(config, 1);
    p.reset(&[0], &[1]).unwrap();
    let (c, h, w) = (18, 4, 10);
    let plane = |p: &DirectPool<LineWars>, row: usize, ch: usize, y: usize, x: usize| {
        p.planes_u8[row * c * h * w + ch * h * w + y * w + x]
    };
    // Both see their own spawn column at x = 0 and their cursor there.
    for row in 0..2 {
        assert_eq!(plane(&p, row, 0, 2, 0), 1);
        assert_eq!(plane(&p, row, 1, 2, 9), 1);
        assert_eq!(plane(&p, row, 17, 0, 0), 1);
    }
    // Each moves its cursor right (toward the enemy) and builds a basic tower.
    p.step(&[0], &[2, 2]).unwrap();
    p.step(&[0], &[8, 8]).unwrap();
    let g = p.bridge().game(0);
    assert_eq!(g.tower_at(1, 0), Some((0, 0)));
    assert_eq!(g.tower_at(8, 0), Some((1, 0)));
    for row in 0..2 {
        assert_eq!(
            plane(&p, row, 11, 0, 1),
            1,
            "own basic tower at own-frame x = 1"
        );
        assert_eq!(
            plane(&p, row, 14, 0, 8),
            1,
            "enemy basic tower at own-frame x = 8"
        );
    }
    let v = p.spec().vector.len();
    assert_eq!(p.vector[7], 1.0 / 9.0);
    assert_eq!(p.vector[v + 7], 1.0 / 9.0);
}

#[test]
fn render_draws_the_map() {
    let mut p = pool(r#"{"options": {"map": "10x4", "render_scale": 4}}"#, 1);
    p.reset(&[0], &[1]).unwrap();
    let r = p.spec().render.unwrap();
    let mut rgb = vec![0u8; r.width * r.height * 3];
    p.bridge().render(0, &mut rgb).unwrap();
    assert!(rgb.iter().any(|&b| b != 0));
    assert!(p.bridge().render(0, &mut rgb[1..]).is_err());
}

/// The conformance suite compares trajectories of all-host line-ups; this one holds a line-up
/// with the expert (whose state is per env) to the same at batch 1 and batch 8.
#[test]
fn same_seed_same_trajectory_at_batch_1_and_batch_8() {
    let config =
        r#"{"players": ["host", "expert"], "options": {"map": "12x11", "reward": "shaped"}}"#;
    let seeds: Vec<u64> = (40..48).collect();
    let trace = |p: &DirectPool<LineWars>, e: usize, out: &mut Vec<u64>| {
        let n = 18 * 11 * 12;
        out.extend(p.planes_u8[e * n..(e + 1) * n].iter().map(|&b| b as u64));
        out.extend(
            p.vector[e * 15..(e + 1) * 15]
                .iter()
                .map(|v| v.to_bits() as u64),
        );
        out.push(p.reward[e].to_bits() as u64);
        out.push(p.cost[e].to_bits() as u64);
        out.push(p.terminated[e] as u64);
        for ev in p.env_events(e) {
            out.extend([
                ev.kind as u64,
                ev.player as u64,
                ev.x as u64,
                ev.y as u64,
                ev.value.to_bits() as u64,
            ]);
        }
    };
    let run = |batch: usize, envs: &[usize]| -> Vec<Vec<u64>> {
        let mut p = pool(config, batch);
        let ids: Vec<u32> = (0..batch as u32).collect();
        let s: Vec<u64> = envs.iter().map(|&e| seeds[e]).collect();
        p.reset(&ids, &s).unwrap();
        let mut traces = vec![Vec::new(); batch];
        let mut rngs: Vec<Rng> = envs.iter().map(|&e| Rng::seed(e as u64)).collect();
        let mut actions = vec![0; batch];
        let nvec = [13];
        for _ in 0..200 {
            for b in 0..batch {
                random_legal_actions(
                    &p.mask[b * 13..(b + 1) * 13],
                    &nvec,
                    &mut rngs[b],
                    &mut actions[b..b + 1],
                );
            }
            let live: Vec<u32> = ids
                .iter()
                .copied()
                .filter(|&i| p.terminated[i as usize] == 0)
                .collect();
            if live.is_empty() {
                break;
            }
            p.step(&live, &actions).unwrap();
            for &i in &live {
                trace(&p, i as usize, &mut traces[i as usize]);
            }
        }
        traces
    };
    let all = run(8, &(0..8).collect::<Vec<_>>());
    assert_eq!(
        all,
        run(8, &(0..8).collect::<Vec<_>>()),
        "same seeds, same pool size"
    );
    for e in [0usize, 3, 7] {
        assert_eq!(all[e], run(1, &[e])[0], "env {e} at batch 1 vs 8");
    }
    assert_ne!(all[0], all[1], "different seeds differ");
}

#[test]
fn the_expert_beats_idle_from_either_side() {
    let seeds: Vec<u64> = (0..4).collect();
    for (config, expert) in [
        (r#"{"players": ["expert", "host"]}"#, 0usize),
        (
            r#"{"players": ["host", "expert"], "options": {"compat_2017": true}}"#,
            1,
        ),
    ] {
        let results = play(config, &seeds, HostPolicy::Fixed(12));
        assert!(
            results.iter().all(|&(w, _)| w == expert),
            "{config}: {results:?}"
        );
    }
}
