//! The bridge through DirectPool, stepping side: episode ends, observation and mask bounds,
//! rewards from each side, compat rewards, seed13 selection, frame skip, events, auto-reset,
//! bots in every slot, rendering and info.

mod common;

use bot_host_sdk::{Bridge, event_kind};
use common::{Random, pool};

#[test]
fn stepping_a_finished_episode_is_an_error_and_the_pool_stays_usable() {
    let mut p = pool(r#"{"options":{"scenario":"lava_maze","max_steps":3}}"#, 2);
    p.reset(&[0, 1], &[1, 2]).unwrap();
    let wait = 15; // NoAction
    for _ in 0..3 {
        p.step(&[0, 1], &[wait, wait]).unwrap();
    }
    assert_eq!(
        (p.truncated[0], p.terminated[0]),
        (1, 0),
        "cut by max_steps"
    );
    let over = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, -1, "truncation has no winner");
    let e = p.step(&[1], &[wait, wait]).unwrap_err().0;
    assert!(
        e.starts_with("env 1:") && e.ends_with("reset it first"),
        "{e}"
    );
    p.reset(&[1], &[3]).unwrap();
    p.step(&[1], &[wait, wait]).unwrap();
    assert_eq!(p.truncated[1], 0);
    let e = p.step(&[1], &[wait, 99]).unwrap_err().0;
    assert!(e.contains("outside 0..16"), "{e}");
}

#[test]
fn observations_stay_within_their_bounds_and_masks_always_allow_something() {
    for config in [
        r#"{"auto_reset":true,"players":["host","host"]}"#,
        r#"{"auto_reset":true,"players":["host","random"],"options":{"planes":"original","map":"15x15-2p-lava"}}"#,
        r#"{"auto_reset":true,"options":{"scenario":"gold_collect","actions":"seed13"}}"#,
        r#"{"auto_reset":true,"players":["host","rules"],"options":{"actions":"seed13","instant_building":false}}"#,
    ] {
        let mut p = pool(config, 2);
        p.reset(&[0, 1], &[1, 2]).unwrap();
        let spec = p.spec().clone();
        let mut rng = Random(bot_host_sdk::Rng::seed(4));
        for _ in 0..1500 {
            let a = rng.act(&p);
            p.step(&[0, 1], &a).unwrap();
            for &v in &p.planes_f32 {
                assert!(
                    v >= spec.planes.low && v <= spec.planes.high,
                    "{config}: plane {v}"
                );
            }
            for (i, &v) in p.vector.iter().enumerate() {
                let f = i % spec.vector.len();
                assert!(
                    v >= spec.vector.low[f] && v <= spec.vector.high[f],
                    "{config}: {}",
                    spec.vector.names[f]
                );
            }
        }
    }
}

#[test]
fn one_v_one_rewards_are_from_each_slots_own_side() {
    let mut p = pool(r#"{"players":["host","host"]}"#, 1);
    p.reset(&[0], &[0]).unwrap();
    // Player 1 loses its only mobile unit with too little gold for its hall to count.
    let game = p.bridge_mut().game_mut(0);
    game.player_mut(1).gold = 0;
    let peasant = game.player(1).units[0];
    game.set_hp(peasant, 0);
    p.step(&[0], &[15, 15]).unwrap();
    assert_eq!(p.terminated[0], 1);
    assert_eq!(p.reward[..], [1.0, -1.0]);
    let over = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, 0);
}

#[test]
fn compat_binary_reward_pays_one_when_the_criteria_hold() {
    let run = |compat: &str| {
        let mut p = pool(
            &format!(
                r#"{{"options":{{"scenario":"gold_collect","gold_target":3,"compat":"{compat}"}}}}"#
            ),
            1,
        );
        p.reset(&[0], &[0]).unwrap();
        let mut rewards = Vec::new();
        let plan = [vec![5; 20], vec![11]].concat(); // Down ×20 (two tiles), Harvest
        for t in 0..100 {
            p.step(&[0], &[plan.get(t).copied().unwrap_or(15)]).unwrap();
            rewards.push(p.reward[0]);
            if p.terminated[0] == 1 {
                break;
            }
        }
        rewards
    };
    let fixed = run("none");
    assert_eq!(fixed.iter().sum::<f32>(), 3.0, "one per gold gathered");
    assert_eq!(fixed.iter().filter(|&&r| r > 0.0).count(), 3);
    let original = run("binary_reward");
    assert_eq!(
        original.iter().sum::<f32>(),
        1.0,
        "the original's all-criteria 0/1"
    );
    assert_eq!(*original.last().unwrap(), 1.0);
    assert_eq!(original.len(), fixed.len());
}

#[test]
fn score_shaping_rewards_score_differences() {
    let mut p = pool(
        r#"{"players":["host","rules"],"options":{"reward":"score"}}"#,
        1,
    );
    p.reset(&[0], &[0]).unwrap();
    let mut total = 0.0;
    for _ in 0..300 {
        p.step(&[0], &[15]).unwrap();
        total += p.reward[0];
    }
    assert!(
        total < 0.0,
        "an idle host falls behind the rules bot's score: {total}"
    );
}

#[test]
fn seed13_falls_back_to_the_first_unit_when_nothing_is_selected() {
    let mut p = pool(
        r#"{"players":["host","host"],"options":{"actions":"seed13"}}"#,
        1,
    );
    p.reset(&[0], &[0]).unwrap();
    p.bridge_mut().game_mut(0).player_mut(0).selected = deeprts::engine::NONE;
    p.step(&[0], &[0, 0]).unwrap();
    let g = p.bridge().game(0);
    assert_eq!(g.player(0).selected, g.player(0).units[0]);
}

#[test]
fn seed13_selects_each_created_unit_and_the_16_keep_the_originals_selection() {
    use deeprts::engine::{Action, UnitKind};
    // One versus one: instant Town Hall and building, so the hall trains in one tick.
    for (set, follows) in [("seed13", true), ("16", false)] {
        let mut p = pool(
            &format!(r#"{{"players":["host","host"],"options":{{"actions":"{set}"}}}}"#),
            1,
        );
        assert_eq!(p.bridge().settings().config.select_created_units, follows);
        p.reset(&[0], &[0]).unwrap();
        let set_actions = p.bridge().settings().actions.actions();
        let train = set_actions
            .iter()
            .position(|&a| a == Action::Build0)
            .unwrap() as i32;
        let left = set_actions
            .iter()
            .position(|&a| a == Action::MoveLeft)
            .unwrap() as i32;
        // The free hall completes in the first tick.
        p.step(&[0], &[left, left]).unwrap();
        let g = p.bridge_mut().game_mut(0);
        let hall = *g
            .player(0)
            .units
            .iter()
            .find(|&&s| g.unit(s).kind == UnitKind::TownHall)
            .expect("the free Town Hall");
        g.player_mut(0).selected = hall;
        p.step(&[0], &[train, left]).unwrap();
        let g = p.bridge().game(0);
        let newest = *g.player(0).units.last().unwrap();
        assert_eq!(g.unit(newest).kind, UnitKind::Peasant, "{set}: trained");
        let want = if follows { newest } else { hall };
        assert_eq!(g.player(0).selected, want, "{set}");
    }
}

#[test]
fn frame_skip_ticks_and_events_are_reported() {
    let mut p = pool(
        r#"{"options":{"scenario":"gold_collect","frame_skip":5}}"#,
        1,
    );
    p.reset(&[0], &[0]).unwrap();
    let down = 5; // MoveDown
    p.step(&[0], &[down]).unwrap();
    assert_eq!(p.bridge().game(0).ticks(), 5);
    p.step(&[0], &[down]).unwrap();
    assert_eq!(p.bridge().game(0).ticks(), 10);
    let harvest_illegal_far_from_gold = p.mask[11] == 0;
    assert!(harvest_illegal_far_from_gold);
    // A failed action is reported.
    p.step(&[0], &[0]).unwrap(); // PreviousUnit with one unit: nothing to do
    let failed = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::ACTION_FAILED)
        .unwrap();
    assert_eq!((failed.player, failed.value), (0, 0.0));
    // Walk next to the gold, harvest, and see the gathering.
    for _ in 0..2 {
        p.step(&[0], &[down]).unwrap();
    }
    assert_eq!(p.mask[11], 1, "Harvest is legal next to gold");
    p.step(&[0], &[11]).unwrap();
    let mut gathered = 0.0;
    for _ in 0..4 {
        p.step(&[0], &[15]).unwrap();
        gathered += p
            .env_events(0)
            .iter()
            .filter(|e| e.kind == event_kind::RESOURCE_GATHERED)
            .map(|e| e.value)
            .sum::<f32>();
    }
    assert!(gathered >= 3.0, "gathered {gathered}");
}

#[test]
fn auto_reset_starts_a_new_episode_in_place() {
    let mut p = pool(
        r#"{"auto_reset":true,"options":{"scenario":"lava_maze","max_steps":2}}"#,
        1,
    );
    p.reset(&[0], &[9]).unwrap();
    p.step(&[0], &[15]).unwrap();
    p.step(&[0], &[15]).unwrap();
    assert_eq!(p.truncated[0], 1);
    assert_eq!(p.bridge().game(0).ticks(), 0, "already reset");
    p.step(&[0], &[15]).unwrap();
    assert_eq!(p.truncated[0], 0);
}

#[test]
fn bots_can_fill_every_slot() {
    let mut p = pool(r#"{"players":["rules","random"]}"#, 1);
    assert_eq!(p.spec().host_slots(), 0);
    p.reset(&[0], &[0]).unwrap();
    let mut steps = 0;
    while p.terminated[0] == 0 && p.truncated[0] == 0 {
        p.step(&[0], &[]).unwrap();
        steps += 1;
    }
    assert_eq!(p.bridge().game(0).ticks(), steps);
    let over = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, 0, "rules beats random on this seed");
}

#[test]
fn render_draws_the_frame_the_spec_announces() {
    let mut p = pool("", 1);
    p.reset(&[0], &[0]).unwrap();
    let r = p.spec().render.unwrap();
    assert_eq!((r.width, r.height), (80, 80));
    let mut rgb = vec![0u8; r.width * r.height * 3];
    p.bridge().render(0, &mut rgb).unwrap();
    assert!(rgb.iter().any(|&b| b != 0));
    assert!(p.bridge().render(0, &mut rgb[1..]).is_err());
    // Every unit's hit-point bar: full at the start, nearly all red once it has lost all but one.
    let px = deeprts::observation::TILE_PIXELS;
    let bar_end = |game: &deeprts::engine::Game, slot: u16, rgb: &[u8]| {
        let u = game.unit(slot);
        let n = u.size() as usize;
        let (x, y) = ((u.x as usize + n) * px - 2, (u.y as usize + n) * px - 1);
        let o = (y * r.width + x) * 3;
        [rgb[o], rgb[o + 1], rgb[o + 2]]
    };
    let game = p.bridge().game(0);
    let placed = |g: &deeprts::engine::Game| -> Vec<u16> {
        let units = g.live_units().iter().copied();
        units.filter(|&s| g.unit(s).placed).collect()
    };
    let first = placed(game)[0];
    for slot in placed(game) {
        let u = game.unit(slot);
        assert_eq!(u.hp, u.hp_max(), "a unit starts whole");
        assert_eq!(bar_end(game, slot, &rgb), deeprts::observation::HP_LEFT);
    }
    p.bridge_mut().game_mut(0).set_hp(first, 1);
    p.bridge().render(0, &mut rgb).unwrap();
    let game = p.bridge().game(0);
    assert_eq!(bar_end(game, first, &rgb), deeprts::observation::HP_LOST);
}

#[test]
fn info_reports_the_scenario_and_each_env() {
    let mut p = pool(r#"{"options":{"scenario":"lava_maze"}}"#, 2);
    p.reset(&[0, 1], &[0, 1]).unwrap();
    let info = p.bridge().info();
    assert_eq!(info["scenario"], "lava_maze");
    assert_eq!(info["optimal_route"], 35);
    assert_eq!(info["envs"].as_array().unwrap().len(), 2);
}
