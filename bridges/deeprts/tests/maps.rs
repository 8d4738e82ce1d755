//! Maps: our built-in maps have what the docs promise, and bad map files give an error that
//! names the file and the cell, through the engine and through the bridge, never a panic.

use bot_host_sdk::DirectPool;
use deeprts::DeepRts;
use deeprts::engine::{Map, TileKind};

fn builtin(name: &str) -> Map {
    Map::builtin(name).expect("listed").expect("valid")
}

#[test]
fn built_in_maps_have_their_sizes_spawns_and_features() {
    let m = builtin("10x10-2p");
    assert_eq!((m.width, m.height), (10, 10));
    assert_eq!(m.spawns, vec![(2, 2), (7, 7)]);
    let m = builtin("15x15-2p");
    assert_eq!((m.width, m.height), (15, 15));
    assert_eq!(m.spawns, vec![(7, 3), (7, 11)]);
    let m = builtin("15x15-2p-lava");
    assert_eq!(m.spawns.len(), 2);
    assert!(m.tiles.contains(&TileKind::Lava));
    let m = builtin("21x21-lava-maze-narrow");
    assert_eq!((m.width, m.height), (21, 21));
    assert_eq!(m.spawns.len(), 1);
    assert_eq!(m.kind(10, 10), TileKind::Gold, "gold in the middle");
    assert!(m.tiles.iter().filter(|k| **k == TileKind::Lava).count() > 100);
    let m = builtin("21x21-lava-maze");
    assert_eq!((m.width, m.height), (21, 21));
    assert_eq!(m.spawns, vec![(2, 3)]);
    assert_eq!(m.kind(15, 16), TileKind::Gold, "gold in the last lane");
    assert_eq!(m.tiles.iter().filter(|k| **k == TileKind::Lava).count(), 21);
    // Two-player maps are point-symmetric, so neither side is favoured.
    for name in ["10x10-2p", "15x15-2p", "15x15-2p-lava"] {
        let m = builtin(name);
        for y in 0..m.height {
            for x in 0..m.width {
                assert_eq!(
                    m.kind(x, y),
                    m.kind(m.width - 1 - x, m.height - 1 - y),
                    "{name} at ({x}, {y})"
                );
            }
        }
    }
    assert_eq!(Map::builtin_names().len(), 5);
}

#[test]
fn every_shipped_map_has_the_tile_size_in_its_first_tileset_and_loads() {
    // The original's `Map` reads `tilesets[0].tilewidth` / `tileheight` (and throws without
    // them), so the shipped files carry them there as well as at the top level; our loader
    // accepts both, and what we write has both.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/deeprts/maps");
    let mut files = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let j: serde_json::Value = serde_json::from_str(&text).unwrap();
        let ts = &j["tilesets"][0];
        assert_eq!(
            (ts["tilewidth"].as_i64(), ts["tileheight"].as_i64()),
            (Some(32), Some(32)),
            "{}",
            path.display()
        );
        Map::parse_tiled(&path.display().to_string(), &text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        files += 1;
    }
    assert_eq!(
        files,
        Map::builtin_names().len(),
        "every built-in map is a file here"
    );
    let written: serde_json::Value =
        serde_json::from_str(&builtin("10x10-2p").to_tiled_json()).unwrap();
    assert_eq!(written["tilesets"][0]["tilewidth"], 32);
    assert_eq!(written["tilesets"][0]["tileheight"], 32);
}

#[test]
fn tiled_json_round_trips() {
    for name in Map::builtin_names() {
        let m = builtin(&name);
        let again = Map::parse_tiled("again", &m.to_tiled_json()).unwrap();
        assert_eq!(
            (again.width, again.tiles, again.spawns),
            (m.width, m.tiles, m.spawns)
        );
    }
}

#[test]
fn every_tile_id_range_is_classified() {
    for (id, kind) in [
        (16, TileKind::Spawn),
        (17, TileKind::Wall),
        (87, TileKind::Wall),
        (88, TileKind::Gold),
        (101, TileKind::Gold),
        (102, TileKind::Lumber),
        (141, TileKind::Lumber),
        (142, TileKind::Stone),
        (179, TileKind::Stone),
        (180, TileKind::Desert),
        (205, TileKind::Desert),
        (334, TileKind::Desert),
        (355, TileKind::Desert),
        (238, TileKind::Grass),
        (269, TileKind::Grass),
        (356, TileKind::Grass),
        (371, TileKind::Grass),
        (300, TileKind::Water),
        (333, TileKind::Water),
        (372, TileKind::Lava),
    ] {
        assert_eq!(TileKind::from_tile_id(id), Some(kind), "tile id {id}");
    }
    for id in [-1, 0, 15, 206, 237, 270, 299, 373, 10_000] {
        assert_eq!(TileKind::from_tile_id(id), None, "tile id {id}");
    }
}

fn tiled(width: i64, height: i64, data: &str) -> String {
    format!(r#"{{"width":{width},"height":{height},"layers":[{{"data":[{data}]}}]}}"#)
}

fn parse_err(text: &str) -> String {
    Map::parse_tiled("map file `bad.json`", text).unwrap_err().0
}

#[test]
fn bad_maps_name_the_file_and_what_is_wrong_where() {
    let e = parse_err("{ not json");
    assert!(
        e.contains("bad.json") && e.contains("not valid JSON"),
        "{e}"
    );
    // gid 999 is tile id 998, in no range: the error names the cell.
    let e = parse_err(&tiled(2, 2, "17, 270, 999, 270"));
    assert!(
        e.contains("bad.json") && e.contains("cell (x 0, y 1)") && e.contains("999"),
        "{e}"
    );
    // Tiled's empty cell (gid 0) is no tile either.
    let e = parse_err(&tiled(2, 1, "17, 0"));
    assert!(e.contains("cell (x 1, y 0)"), "{e}");
    let e = parse_err(&tiled(2, 2, "270, 270, 270, 270"));
    assert!(e.contains("bad.json") && e.contains("no spawn tile"), "{e}");
    let e = parse_err(&tiled(3, 2, "17, 270, 270, 270"));
    assert!(
        e.contains("4 cells") && e.contains("width 3") && e.contains("= 6"),
        "{e}"
    );
    let e = parse_err(r#"{"width":2,"height":1,"layers":[{"width":3,"data":[17,270]}]}"#);
    assert!(e.contains("layers[0].width = 3"), "{e}");
    let e = parse_err(r#"{"width":2,"height":1}"#);
    assert!(e.contains("layers[0]"), "{e}");
    let e = parse_err(r#"{"height":1,"layers":[{"data":[17]}]}"#);
    assert!(e.contains("`width`"), "{e}");
    let e = parse_err(&tiled(0, 1, ""));
    assert!(e.contains("`width` = 0"), "{e}");
    let e = parse_err(&tiled(2, 1, r#"17, "grass""#));
    assert!(
        e.contains("cell (x 1, y 0)") && e.contains("not an integer"),
        "{e}"
    );
}

fn temp_file(name: &str, text: &str) -> String {
    let path = std::env::temp_dir().join(format!("deeprts-test-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn option_map_loads_a_file_and_refuses_bad_ones_with_their_path() {
    let good = temp_file("good.json", &builtin("10x10-2p").to_tiled_json());
    let pool = DirectPool::<DeepRts>::new(&format!(r#"{{"options":{{"map":"{good}"}}}}"#), 1);
    assert!(pool.is_ok(), "{:?}", pool.err());

    let bad = temp_file("bad.json", &tiled(2, 2, "17, 270, 500, 270"));
    let e = DirectPool::<DeepRts>::new(&format!(r#"{{"options":{{"map":"{bad}"}}}}"#), 1)
        .unwrap_err()
        .0;
    assert!(e.contains(&bad) && e.contains("cell (x 0, y 1)"), "{e}");

    let e = DirectPool::<DeepRts>::new(r#"{"options":{"map":"/no/such/map.json"}}"#, 1)
        .unwrap_err()
        .0;
    assert!(
        e.contains("/no/such/map.json") && e.contains("10x10-2p"),
        "{e}"
    );

    // A one-spawn map cannot host one versus one.
    let one = temp_file("one.json", &tiled(3, 1, "17, 270, 270"));
    let e = DirectPool::<DeepRts>::new(&format!(r#"{{"options":{{"map":"{one}"}}}}"#), 1)
        .unwrap_err()
        .0;
    assert!(e.contains("needs 2 spawn tiles"), "{e}");

    // A lava maze without a lava-free route to gold is refused.
    let no_route = temp_file("noroute.json", &tiled(4, 1, "17, 373, 270, 102"));
    let e = DirectPool::<DeepRts>::new(
        &format!(r#"{{"options":{{"scenario":"lava_maze","map":"{no_route}"}}}}"#),
        1,
    )
    .unwrap_err()
    .0;
    assert!(e.contains("no lava-free route"), "{e}");
    for f in [good, bad, one, no_route] {
        let _ = std::fs::remove_file(f);
    }
}
