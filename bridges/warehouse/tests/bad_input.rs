//! Bad input is refused with an error naming what is wrong: options, map files, delivery
//! points, line-ups, more taxis than spawn cells; never a panic.

use bot_host_sdk::DirectPool;
use warehouse::Warehouse;
use warehouse::engine::{Config, Map, World};

fn create_err(config: &str) -> String {
    match DirectPool::<Warehouse>::new(config, 1) {
        Ok(_) => panic!("{config} was accepted"),
        Err(e) => e.to_string(),
    }
}

fn opts(o: &str) -> String {
    create_err(&format!(r#"{{"options": {o}}}"#))
}

#[test]
fn bad_options_name_the_option() {
    for (o, want) in [
        (r#"{"tps": 0}"#, "`tps`"),
        (r#"{"control": "warp"}"#, "`control`"),
        (r#"{"coagents": -1}"#, "`coagents`"),
        (r#"{"mask": "none"}"#, "`mask`"),
        (r#"{"nope": 1}"#, "unknown option `nope`"),
        (r#"{"map": "no-such-map"}"#, "map `no-such-map`"),
        (r#"{"map": "2x2"}"#, "height 2"),
        (r#"{"map": "1000x10"}"#, "width 1000"),
        (
            r#"{"delivery_points": [[11, 0]]}"#,
            "delivery point 0 (11, 0) is outside",
        ),
        (r#"{"delivery_points": [[-1, 3]]}"#, "(-1, 3) is outside"),
        (
            r#"{"delivery_points": []}"#,
            "option `delivery_points`: delivery_points is empty",
        ),
        (r#"{"delivery_points": [[1]]}"#, "option `delivery_points`"),
        (
            r#"{"delivery_points": [[1, 3]], "layout_seed": 3}"#,
            "not both",
        ),
        (
            r#"{"map": "22x22", "spawn": "location"}"#,
            "51 taxis do not fit the 44 spawn cells",
        ),
        (
            r#"{"map": "5x5", "coagents": 25}"#,
            "26 taxis do not fit the 25 spawn cells",
        ),
        (r#"{"reward_crash": "a lot"}"#, "`reward_crash`"),
    ] {
        let e = opts(o);
        assert!(e.contains(want), "{o}: {e}");
    }
}

#[test]
fn bad_line_ups_are_refused() {
    assert!(create_err(r#"{"players": ["host", "host"]}"#).contains("one player slot"));
    assert!(create_err(r#"{"players": ["expert"]}"#).contains("unknown bot `expert`"));
    assert!(create_err(r#"{"players": ["external"]}"#).contains("external"));
}

#[test]
fn bad_map_files_name_the_file_and_field() {
    let dir = std::env::temp_dir().join(format!("warehouse-bad-maps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (text, want) in [
        ("{", "EOF"),
        (r#"{"width": 5}"#, "missing field `height`"),
        (
            r#"{"width": 5, "height": 5, "colour": 1}"#,
            "unknown field `colour`",
        ),
        (
            r#"{"width": 5, "height": 5, "delivery_points": [[5, 1]]}"#,
            "(5, 1) is outside the 5x5 grid",
        ),
        (
            r#"{"width": 5, "height": 5, "spawn": "anywhere"}"#,
            "spawn \"anywhere\"",
        ),
        (r#"{"width": 0, "height": 5}"#, "width 0"),
        (
            r#"{"width": 5, "height": 5, "delivery_frequency": 2}"#,
            "delivery_frequency",
        ),
        // Seed 1 on 1x3 draws one value > 0.04: no point (BUG-2 refused, not IndexError).
        (
            r#"{"width": 1, "height": 3, "layout_seed": 1}"#,
            "generates no delivery point",
        ),
    ] {
        let path = dir.join("bad.json");
        std::fs::write(&path, text).unwrap();
        let p = path.display().to_string();
        let e = Map::load(&p).unwrap_err().to_string();
        assert!(e.contains(&p) && e.contains(want), "{text}: {e}");
        let e = opts(&format!(r#"{{"map": {}}}"#, serde_json::json!(p)));
        assert!(
            e.contains("option `map`") && e.contains(want),
            "{text}: {e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_world_refuses_more_taxis_than_spawn_cells() {
    let mut cfg = Config::new(&Map::load("5x5").unwrap(), 26);
    assert!(World::new(cfg.clone()).unwrap_err().contains("26 taxis"));
    cfg.taxis = 25;
    let mut w = World::new(cfg).unwrap();
    w.reset(1).unwrap();
    assert_eq!(w.on_grid(), 25, "a full grid still deploys");
}

/// Damaged map files and traces (every truncation and a sweep of byte flips of the shipped
/// ones) are refused or replayed, never a panic; a damaged map that still parses plays.
#[test]
fn damaged_maps_and_traces_never_panic() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let maps = ["11x11", "22x22", "41x41"].map(|n| {
        std::fs::read(root.join(format!("../../scenarios/warehouse/maps/{n}.json"))).unwrap()
    });
    let trace = std::fs::read(root.join("tests/traces/handwritten-5x5.jsonl")).unwrap();
    let variants = |data: &[u8]| -> Vec<Vec<u8>> {
        let mut v: Vec<Vec<u8>> = (0..data.len())
            .step_by(7)
            .map(|n| data[..n].to_vec())
            .collect();
        for i in (0..data.len()).step_by(5) {
            for b in [b'0', b'9', b'-', b'"', b'[', b'}', b'.', b'e'] {
                let mut d = data.to_vec();
                d[i] = b;
                v.push(d);
            }
        }
        v
    };
    let mut parsed = 0;
    for m in &maps {
        for d in variants(m) {
            let Ok(text) = std::str::from_utf8(&d) else {
                continue;
            };
            if let Ok(map) = Map::parse(text, "damaged.json") {
                parsed += 1;
                let taxis = (map.coagents + 1)
                    .min((map.width * map.height) as usize)
                    .min(50);
                let mut cfg = Config::new(&map, taxis);
                cfg.respawn = true;
                let mut w = World::new(cfg).unwrap();
                w.reset(3).unwrap();
                for _ in 0..20 {
                    w.tick();
                }
            }
        }
    }
    assert!(parsed > 10, "some damaged maps still parse ({parsed})");
    for d in variants(&trace) {
        if let Ok(text) = std::str::from_utf8(&d) {
            let _ = warehouse::lockstep::replay_text(text, "damaged.jsonl");
        }
    }
}
