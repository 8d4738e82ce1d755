//! The conformance suite every bridge passes, on each paper set-up and on the option sets that
//! change the spec or the rules; and what the bots report in `taken`.

use bot_host_conformance::{Settings, check};
use bot_host_sdk::{ACTION_DELEGATE, Direct, DirectPool};
use warehouse::Warehouse;

#[test]
fn every_paper_set_up_passes_the_conformance_suite() {
    for options in [
        serde_json::json!({}),
        serde_json::json!({"map": "22x22"}),
        serde_json::json!({"map": "41x41"}),
    ] {
        let settings = Settings {
            options,
            ..Settings::default()
        };
        check(&Direct::<Warehouse>::new(), &settings).assert_passed();
    }
}

#[test]
fn other_option_sets_pass_the_conformance_suite() {
    for options in [
        serde_json::json!({"compat": true, "max_steps": 150}),
        serde_json::json!({"planes": "extended", "vector": "extended", "mask": "no_walls",
                           "coagent_wait_if_blocked": true, "max_steps": 50}),
        serde_json::json!({"map": "5x5", "spawn": "location", "coagents": 3, "tps": 10,
                           "control": "constant_acceleration", "mask": "effective"}),
    ] {
        let settings = Settings {
            options,
            ..Settings::default()
        };
        check(&Direct::<Warehouse>::new(), &settings).assert_passed();
    }
}

/// A host slot delegating every step to the `manhattan` stand-in plays exactly as the bot's
/// own slot does, and `taken` reports the heuristic's action.
#[test]
fn the_manhattan_stand_in_plays_as_the_bot_slot_and_reports_its_actions() {
    let mut own = DirectPool::<Warehouse>::new(r#"{"players": ["manhattan"]}"#, 1).unwrap();
    let mut stand_in =
        DirectPool::<Warehouse>::new(r#"{"players": ["host"], "stand_ins": ["manhattan"]}"#, 1)
            .unwrap();
    own.reset(&[0], &[4]).unwrap();
    stand_in.reset(&[0], &[4]).unwrap();
    let mut moved = 0;
    for step in 0..300 {
        let want = stand_in.bridge().world(0).manhattan_action(0).index() as i32;
        own.step(&[0], &[]).unwrap();
        stand_in.step(&[0], &[ACTION_DELEGATE]).unwrap();
        assert_eq!(stand_in.taken(0, 0), [want], "step {step}");
        assert_eq!(own.taken(0, 0), stand_in.taken(0, 0), "step {step}");
        moved += (want != 4) as u32;
        let (a, b) = (own.bridge().world(0), stand_in.bridge().world(0));
        assert_eq!(a.taxis(), b.taxis(), "step {step}");
        if own.is_done(0) {
            break;
        }
    }
    assert!(moved > 0);
}
