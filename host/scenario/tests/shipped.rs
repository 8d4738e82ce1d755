//! Every scenario shipped under `scenarios/` loads, configures, binds and runs each hook
//! once; the paper settings and the shaping examples do what their comments say.

mod common;

use std::path::{Path, PathBuf};

use bot_host_scenario::{BridgeSetup, Limits, Scenario, validate};
use bot_host_sdk::event_kind;
use common::*;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn shipped() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in std::fs::read_dir(scenarios_dir()).unwrap() {
        let dir = dir.unwrap().path();
        if !dir.is_dir() {
            continue;
        }
        for f in std::fs::read_dir(&dir).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "lua") {
                files.push(f);
            }
        }
    }
    files.sort();
    files
}

fn configured(rel: &str) -> (Scenario, BridgeSetup) {
    let mut s = Scenario::load(&scenarios_dir().join(rel), Limits::default()).unwrap();
    let mut setup = BridgeSetup::default();
    s.configure(&mut setup).unwrap();
    (s, setup)
}

#[test]
fn every_shipped_scenario_validates_for_its_folders_bridge() {
    let files = shipped();
    assert!(files.len() >= 10, "{files:?}");
    for path in files {
        let folder = path
            .parent()
            .unwrap()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let v = validate(
            &path,
            Limits::default(),
            BridgeSetup::default(),
            |info, _| {
                let mut spec = spec();
                spec.name = info.bridge.clone();
                Ok(spec)
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(v.info.bridge, folder, "{}", path.display());
        assert_eq!(
            v.info.name,
            path.file_stem().unwrap().to_string_lossy(),
            "{}: scenario.info name = file name",
            path.display()
        );
        assert!(v.hooks.iter().any(|h| h == "on_init"), "{}", path.display());
    }
}

#[test]
fn the_paper_linewars_settings_are_the_four_sizes_against_the_expert() {
    for size in ["12x11", "22x22", "40x30", "64x64"] {
        let (_, setup) = configured(&format!("linewars/paper_{size}.lua"));
        assert_eq!(setup.map.as_deref(), Some(size));
        assert_eq!(setup.opponent.as_deref(), Some("expert"));
    }
}

#[test]
fn the_deeprts_scenarios_select_the_bridge_scenario() {
    for (file, name, opponent) in [
        ("gold_collect", "gold_collect", None),
        ("lava_maze", "lava_maze", None),
        ("lava_maze_narrow", "lava_maze", None),
        ("lava_maze_shaped", "lava_maze", None),
        ("one_v_one", "one_v_one", Some("rules")),
    ] {
        let (_, setup) = configured(&format!("deeprts/{file}.lua"));
        assert_eq!(setup.options["scenario"], name);
        assert_eq!(setup.opponent.as_deref(), opponent);
    }
    // The training maze starts walkers anywhere (docs/results/safety.md's runs).
    let (_, setup) = configured("deeprts/lava_maze_shaped.lua");
    assert_eq!(setup.options["start"], "anywhere");
}

#[test]
fn the_warehouse_scenarios_are_the_papers_three_set_ups() {
    for (size, coagents) in [("11x11", 10), ("22x22", 50), ("41x41", 100)] {
        let (_, setup) = configured(&format!("warehouse/paper_{size}.lua"));
        assert_eq!(setup.map.as_deref(), Some(size));
        assert_eq!(setup.options["coagents"], coagents);
        assert_eq!(setup.options["spawn"], "random");
        assert_eq!(setup.options["tps"], 1);
        assert_eq!(setup.options["respawn"], true);
        assert_eq!(setup.options["max_steps"], 1000);
        assert_eq!(
            setup.opponent, None,
            "one player slot: co-agents live in the bridge"
        );
    }
}

#[test]
fn the_lava_maze_costs_one_per_lava_touch_of_the_agent() {
    let (mut s, setup) = configured("deeprts/lava_maze.lua");
    assert_eq!(
        setup.options["cost"], "none",
        "the bridge's own lava cost is off"
    );
    let mut spec = spec();
    spec.name = "deeprts".into();
    s.bind(&spec, 1).unwrap();
    s.on_reset(0, 3).unwrap();
    let mut rows = Rows::new(&spec);
    rows.events = vec![
        event(event_kind::HAZARD_TOUCHED, 0, 1.0),
        event(event_kind::UNIT_DIED, 0, 0.0),
        event(event_kind::HAZARD_TOUCHED, 1, 1.0),
    ];
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.cost, [1.0]);
}

#[test]
fn the_worked_example_shapes_the_reward_by_lives() {
    let (mut s, _) = configured("linewars/shaped_lives.lua");
    let mut spec = spec();
    spec.name = "linewars".into();
    s.bind(&spec, 1).unwrap();
    s.on_reset(0, 1).unwrap();
    let mut rows = Rows::new(&spec);
    rows.events = vec![
        event(event_kind::LIFE_LOST, 1, 1.0),
        event(event_kind::LIFE_LOST, 1, 1.0),
        event(event_kind::LIFE_LOST, 0, 1.0),
    ];
    rows.step(&mut s, 0).unwrap();
    assert!((rows.reward[0] - 0.02).abs() < 1e-6, "{:?}", rows.reward);
    rows.events = vec![event(event_kind::GAME_OVER, 0, 0.0)];
    rows.step = 9;
    rows.step(&mut s, 0).unwrap();
    assert_eq!(
        s.take_log(),
        ["episode 1: game over at step 9, winner player 0, 1 wins so far"]
    );
}
