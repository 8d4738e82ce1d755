//! The conformance suite every bridge passes, run on this one in-process; and what the bots
//! report in `taken`: the host-encoded action that replays their game.

mod common;

use bot_host_conformance::{Settings, check};
use bot_host_sdk::{ACTION_DELEGATE, Direct};
use common::{Random, pool};
use deeprts::DeepRts;

#[test]
fn the_default_scenario_passes_the_conformance_suite() {
    check(&Direct::<DeepRts>::new(), &Settings::default()).assert_passed();
}

/// The other scenarios and the seed13 action set (bots included). `max_steps` is cut so that
/// episodes end within the suite's step budget and "step after done" is exercised.
#[test]
fn the_other_scenarios_and_seed13_pass_the_conformance_suite() {
    for options in [
        serde_json::json!({"scenario": "lava_maze", "max_steps": 60}),
        serde_json::json!({"scenario": "gold_collect", "actions": "seed13", "max_steps": 80}),
        serde_json::json!({"actions": "seed13", "planes": "original", "max_steps": 150}),
    ] {
        let settings = Settings {
            options,
            ..Settings::default()
        };
        check(&Direct::<DeepRts>::new(), &settings).assert_passed();
    }
}

/// Everything a host sees of env 0 after a step, with the actions reported as played.
fn outputs(p: &bot_host_sdk::DirectPool<DeepRts>) -> (Vec<f32>, Vec<u8>, Vec<f32>, Vec<i32>) {
    let mut v = p.planes_f32.clone();
    v.extend(&p.vector);
    v.extend(&p.reward);
    (v, p.mask.clone(), p.cost.clone(), p.taken.clone())
}

/// A bot's reported action, sent by a host for the same slot, plays the same game; a host
/// slot that delegates every step to a stand-in of that bot plays it too.
#[test]
fn bots_report_what_they_played_and_stand_ins_play_as_the_bot_would() {
    for bot in ["rules", "random"] {
        let mut with_bot = pool(&format!(r#"{{"players":["host","{bot}"]}}"#), 1);
        let mut replay = pool(r#"{"players":["host","host"]}"#, 1);
        let mut stand_in = pool(
            &format!(r#"{{"players":["host","host"],"stand_ins":[null,"{bot}"]}}"#),
            1,
        );
        for p in [&mut with_bot, &mut replay, &mut stand_in] {
            p.reset(&[0], &[21]).unwrap();
        }
        let mut host = Random(bot_host_sdk::Rng::seed(3));
        for step in 0..400 {
            let a = host.act(&with_bot);
            with_bot.step(&[0], &a).unwrap();
            let played = with_bot.taken(0, 1)[0];
            assert!(
                (0..16).contains(&played),
                "{bot} step {step}: reported {played}"
            );
            assert_eq!(
                with_bot.taken(0, 0),
                &a[..],
                "host rows are reported as sent"
            );
            replay.step(&[0], &[a[0], played]).unwrap();
            stand_in.step(&[0], &[a[0], ACTION_DELEGATE]).unwrap();
            let want = outputs(&with_bot);
            // The replay has a second host row: compare the first row's view and the taken.
            let (planes, vector) = (with_bot.planes_f32.len(), with_bot.vector.len());
            assert_eq!(
                replay.planes_f32[..planes],
                want.0[..planes],
                "{bot} step {step}: the replayed game differs"
            );
            assert_eq!(replay.vector[..vector], with_bot.vector[..]);
            assert_eq!(replay.taken, with_bot.taken, "{bot} step {step}");
            assert_eq!(stand_in.planes_f32, replay.planes_f32, "{bot} step {step}");
            assert_eq!(
                stand_in.taken, with_bot.taken,
                "{bot} step {step}: stand-in"
            );
            assert_eq!(stand_in.mask, replay.mask);
            if with_bot.is_done(0) {
                break;
            }
        }
    }
}
