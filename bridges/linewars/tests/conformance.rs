//! The conformance suite every bridge passes, run on this one in-process; and what the bots
//! report in `taken`.

use bot_host_conformance::{Settings, check};
use bot_host_sdk::{ACTION_DELEGATE, Direct, DirectPool, Rng, event_kind};
use linewars::LineWars;
use linewars::engine::{ActionSet, Command};
use linewars::random_legal_actions;

/// Every rule and action set. `tick_limit` is cut so that games end within the suite's 200
/// steps (the default 6000 ticks are 600 steps of 10) and "step after done" is exercised.
#[test]
fn every_rule_and_action_set_passes_the_conformance_suite() {
    for options in [
        serde_json::json!({"tick_limit": 1000}),
        serde_json::json!({"rules": "head", "actions": "head12", "tick_limit": 150}),
        serde_json::json!({"actions": "seed12", "compat_2017": true, "tick_limit": 1000}),
    ] {
        let settings = Settings {
            options,
            ..Settings::default()
        };
        check(&Direct::<LineWars>::new(), &settings).assert_passed();
    }
}

fn pool(config: &str) -> DirectPool<LineWars> {
    let mut p = DirectPool::<LineWars>::new(config, 1).unwrap_or_else(|e| panic!("{config}: {e}"));
    p.reset(&[0], &[5]).unwrap();
    p
}

/// The expert reports the order it gave in the host's encoding: the build action of the tower
/// type it built, the buy action of the unit it bought, else the no-op (in `seed12`, which has
/// none, the dead tower-3 build). A host slot that delegates every step to an `expert`
/// stand-in plays exactly as the expert's own slot does.
#[test]
fn the_expert_reports_its_orders_and_plays_the_same_as_a_stand_in() {
    for (actions, set) in [("dlw13", ActionSet::Dlw13), ("seed12", ActionSet::Seed12)] {
        let mut with_bot = pool(&format!(
            r#"{{"players": ["host", "expert"], "options": {{"actions": "{actions}"}}}}"#
        ));
        let mut stand_in = pool(&format!(
            r#"{{"players": ["host", "host"], "stand_ins": [null, "expert"],
                "options": {{"actions": "{actions}"}}}}"#
        ));
        let noop = set
            .index_of(Command::NoOp)
            .unwrap_or_else(|| set.index_of(Command::BuildTower(3)).unwrap())
            as i32;
        let n = set.len();
        let mut rng = Rng::seed(8);
        let (mut builds, mut buys) = (0, 0);
        let mut a = [0i32];
        for step in 0..400 {
            random_legal_actions(&with_bot.mask[..n], &[n as u32], &mut rng, &mut a);
            with_bot.step(&[0], &a).unwrap();
            stand_in.step(&[0], &[a[0], ACTION_DELEGATE]).unwrap();
            let played = with_bot.taken(0, 1)[0];
            assert_eq!(
                with_bot.taken(0, 0),
                &a[..],
                "the host row is reported as sent"
            );
            assert_eq!(stand_in.taken, with_bot.taken, "{actions} step {step}");
            assert_eq!(
                stand_in.planes_u8[..with_bot.planes_u8.len()],
                with_bot.planes_u8[..]
            );
            assert_eq!(stand_in.reward[0], with_bot.reward[0]);
            // One expert call per step of 10 ticks: at most one order.
            let built = with_bot
                .env_events(0)
                .iter()
                .find(|e| e.kind == event_kind::BUILDING_DONE && e.player == 1);
            match built {
                Some(e) => {
                    builds += 1;
                    let k = e.unit as u8;
                    assert_eq!(played, set.index_of(Command::BuildTower(k)).unwrap() as i32);
                }
                None => assert!(
                    played == noop
                        || (0..4)
                            .any(|k| set.index_of(Command::BuyUnit(k)) == Some(played as usize)),
                    "{actions} step {step}: {played} is neither the no-op nor a buy"
                ),
            }
            buys += (played != noop && built.is_none()) as u32;
            if with_bot.is_done(0) {
                break;
            }
        }
        assert!(
            builds > 0 && buys > 0,
            "{actions}: {builds} builds, {buys} buys"
        );
    }
}

#[test]
fn idle_reports_the_no_op() {
    let mut p = pool(r#"{"players": ["idle", "host"], "options": {"actions": "head12"}}"#);
    for _ in 0..20 {
        p.step(&[0], &[7]).unwrap();
        assert_eq!(p.taken(0, 0), [7], "head12's no-op");
        assert_eq!(p.taken(0, 1), [7]);
    }
}
