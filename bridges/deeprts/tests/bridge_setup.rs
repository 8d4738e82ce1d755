//! The bridge through DirectPool (the plugin path's checks without the ABI), set-up side:
//! description, specs, option and line-up errors, bots' determinism at any batch size (the
//! conformance test covers the rest).

mod common;

use bot_host_sdk::{Bridge, DirectPool, Driver};
use common::{create_err, pool};
use deeprts::DeepRts;

#[test]
fn describe_lists_bots_maps_and_every_option() {
    let d = DeepRts::describe();
    assert_eq!(d.name, "deeprts");
    assert_eq!(d.bots, vec!["random", "rules"]);
    assert_eq!(d.best, "rules");
    assert_eq!(
        d.maps,
        vec![
            "10x10-2p",
            "15x15-2p",
            "15x15-2p-lava",
            "21x21-lava-maze",
            "21x21-lava-maze-narrow"
        ]
    );
    for key in [
        "scenario",
        "map",
        "frame_skip",
        "max_steps",
        "actions",
        "planes",
        "cost",
        "reward",
        "gold_target",
        "compat",
        "tick_modifier",
        "instant_town_hall",
        "instant_building",
        "harvest_forever",
        "auto_attack",
        "food_limit",
        "farm",
        "barracks",
        "footman",
        "archer",
        "start_gold",
        "start_lumber",
        "start_stone",
        "start_food",
        "yield_modifier",
        "tile_damage_modifier",
        "terminal_signal",
    ] {
        assert!(
            d.options.iter().any(|o| o.name == key),
            "option {key} is described"
        );
    }
}

#[test]
fn specs_follow_the_scenario_and_the_options() {
    let p = pool("", 1);
    let s = p.spec();
    assert_eq!(
        s.name, "deeprts",
        "the scenario runtime binds scenarios by bridge name"
    );
    assert_eq!(s.players.len(), 2);
    assert_eq!(s.players[0].driver, Driver::Host);
    assert_eq!(s.players[1].driver, Driver::Bridge("rules".into()));
    assert_eq!(
        (s.planes.channels, s.planes.height, s.planes.width),
        (32, 10, 10)
    );
    assert_eq!(s.action.nvec, vec![16]);
    assert_eq!(s.max_episode_steps, Some(20_000));
    let p = pool(
        r#"{"options":{"scenario":"lava_maze","actions":"seed13","planes":"original"}}"#,
        1,
    );
    let s = p.spec();
    assert_eq!(s.players.len(), 1);
    assert_eq!(s.action.nvec, vec![13]);
    assert!(!s.action.names[0].contains(&"NoAction".to_string()));
    assert_eq!((s.planes.channels, s.planes.height), (10, 21));
    assert_eq!((s.planes.low, s.planes.high), (-1.0, 20.0));
    assert_eq!(
        p.bridge().settings().frame_skip,
        11,
        "lava maze: one step per grass tile (tick_modifier ticks of wait, one of the step)"
    );
    let p = pool(
        r#"{"options":{"scenario":"gold_collect","frame_skip":4,"max_steps":50}}"#,
        1,
    );
    assert_eq!(p.spec().max_episode_steps, Some(50));
    assert_eq!(p.bridge().settings().frame_skip, 4);
}

#[test]
fn bad_options_and_line_ups_are_refused_with_the_valid_values() {
    let cases = [
        (
            r#"{"options":{"colour":"red"}}"#,
            vec!["colour", "scenario"],
        ),
        (
            r#"{"options":{"scenario":"maze"}}"#,
            vec!["maze", "gold_collect", "lava_maze", "one_v_one"],
        ),
        (
            r#"{"options":{"frame_skip":0}}"#,
            vec!["frame_skip", "1..="],
        ),
        (
            r#"{"options":{"frame_skip":"fast"}}"#,
            vec!["frame_skip", "\"fast\"", "integer 1..=10000"],
        ),
        (
            r#"{"options":{"frame_skip":"4"}}"#,
            vec!["frame_skip", "\"4\"", "integer 1..=10000"],
        ),
        (
            r#"{"options":{"instant_building":"maybe"}}"#,
            vec!["instant_building", "bool"],
        ),
        (r#"{"options":{"actions":"14"}}"#, vec!["actions", "seed13"]),
        (r#"{"options":{"cost":"pain"}}"#, vec!["cost", "unit_lost"]),
        (
            r#"{"options":{"compat":"swapped_diagonals,old_ai"}}"#,
            vec!["old_ai", "binary_reward"],
        ),
        (
            r#"{"options":{"scenario":"lava_maze","reward":"score"}}"#,
            vec!["reward", "one_v_one"],
        ),
        (
            r#"{"options":{"gold_target":5}}"#,
            vec!["gold_target", "gold_collect"],
        ),
        (r#"{"options":{"tick_modifier":0}}"#, vec!["tick_modifier"]),
        (
            r#"{"options":{"yield_modifier":11}}"#,
            vec!["yield_modifier"],
        ),
        (r#"{"options":{"map":"99x99"}}"#, vec!["99x99", "10x10-2p"]),
        (
            r#"{"players":["host"]}"#,
            vec!["one_v_one", "2 player slot", "names 1"],
        ),
        (
            r#"{"players":["host","expert"]}"#,
            vec!["expert", "random", "rules"],
        ),
        (r#"{"players":["host","external"]}"#, vec!["external"]),
        (
            r#"{"players":["host","host","host"],"options":{"scenario":"gold_collect"}}"#,
            vec!["gold_collect", "1 player slot"],
        ),
    ];
    for (config, needles) in cases {
        let e = create_err(config);
        for n in needles {
            assert!(e.contains(n), "{config}: {e:?} should mention {n:?}");
        }
    }
}

/// The conformance suite compares trajectories of all-host line-ups; this one holds bots (whose
/// state and random streams are per env) to the same at batch 1 and batch 3.
#[test]
fn batch_one_and_batch_n_agree_env_by_env_with_bots() {
    for config in [
        r#"{"auto_reset":true,"players":["host","rules"]}"#,
        r#"{"auto_reset":true,"players":["random","host"]}"#,
    ] {
        batch_one_and_batch_n_agree(config);
    }
}

fn batch_one_and_batch_n_agree(config: &str) {
    let seeds = [11u64, 12, 13];
    let mut batch = pool(config, seeds.len());
    batch.reset(&[0, 1, 2], &seeds).unwrap();
    let mut singles: Vec<DirectPool<DeepRts>> = seeds
        .iter()
        .map(|&s| {
            let mut p = pool(config, 1);
            p.reset(&[0], &[s]).unwrap();
            p
        })
        .collect();
    let mut rng = bot_host_sdk::Rng::seed(1);
    let (c, h, w) = (32, 10, 10);
    for _ in 0..800 {
        let acts: Vec<i32> = (0..3).map(|_| rng.below(16) as i32).collect();
        batch.step(&[0, 1, 2], &acts).unwrap();
        for (e, single) in singles.iter_mut().enumerate() {
            single.step(&[0], &acts[e..e + 1]).unwrap();
            let n = c * h * w;
            assert_eq!(
                &batch.planes_f32[e * n..(e + 1) * n],
                &single.planes_f32[..]
            );
            assert_eq!(batch.reward[e], single.reward[0]);
            assert_eq!(batch.terminated[e], single.terminated[0]);
            assert_eq!(batch.env_events(e), single.env_events(0));
        }
    }
}
