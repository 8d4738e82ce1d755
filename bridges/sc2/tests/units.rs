//! Bridge pieces that need no server: options and line-up validation, the protocol encoding,
//! the layer decoding and the screen/world mapping.

use bot_host_sdk::{Bridge, Config, DirectPool};
use prost::Message;
use sc2::Sc2;
use sc2::observation::{Area, pixel};
use sc2::proto::{ImageData, Request, RequestPing, Size2Di, request};

fn create_err(config: serde_json::Value) -> String {
    DirectPool::<Sc2>::new(&config.to_string(), 1)
        .expect_err("must be refused")
        .0
}

/// Protects the wire encoding: our Request(ping, id=7) is byte-identical to the one
/// Blizzard's Python classes produce (docs/sc2.md §4: `9a 01 00 88 06 07`).
#[test]
fn ping_encodes_like_blizzards_classes() {
    let r = Request {
        id: Some(7),
        request: Some(request::Request::Ping(RequestPing {})),
    };
    assert_eq!(r.encode_to_vec(), [0x9a, 0x01, 0x00, 0x88, 0x06, 0x07]);
}

/// Protects option validation: bad values name the option and list the valid ones.
#[test]
fn bad_options_are_named() {
    let e = create_err(serde_json::json!({ "options": { "race": "elf" } }));
    assert_eq!(
        e,
        "option `race` = \"elf\": expected choice terran | zerg | protoss | random"
    );
    let e = create_err(serde_json::json!({ "options": { "difficulty": "nightmare" } }));
    assert!(e.contains("difficulty") && e.contains("very_hard"), "{e}");
    let e = create_err(serde_json::json!({ "options": { "bogus": 1 } }));
    assert!(e.contains("unknown option `bogus`"), "{e}");
    let e = create_err(serde_json::json!({ "options": { "step_mul": 0 } }));
    assert_eq!(e, "option `step_mul` = 0: expected integer 1..=4294967295");
    let e = create_err(serde_json::json!({ "options": { "resolution": 300 } }));
    assert_eq!(e, "option `resolution` = 300: expected integer 8..=256");
    let e = create_err(serde_json::json!({ "options": { "start_port": 65531 } }));
    assert_eq!(e, "option `start_port` = 65531: expected integer 0..=65530");
    let e = create_err(serde_json::json!({ "options": { "connect": "nowhere" } }));
    assert!(e.contains("HOST:PORT"), "{e}");
    let e = create_err(serde_json::json!({ "options": { "ladder_server": "127.0.0.1" } }));
    assert!(e.contains("--GamePort") && e.contains("--StartPort"), "{e}");
    let e = create_err(serde_json::json!({ "options": { "start_port": 5000 } }));
    assert!(
        e.contains("option `start_port` = 5000") && e.contains("needs --LadderServer"),
        "{e}"
    );
    let e = create_err(serde_json::json!({
        "players": ["host", "external"], "stand_ins": ["external", null]
    }));
    assert!(
        e.contains("stand_ins[0]: `external`") && e.contains("scripted"),
        "{e}"
    );
}

/// Protects the line-up contract: slot 0 is ours, slot 1 is the game's side.
#[test]
fn line_up_is_checked() {
    let e = create_err(serde_json::json!({ "players": ["host", "host"] }));
    assert!(e.contains("player slot 1") && e.contains("external"), "{e}");
    let e = create_err(serde_json::json!({ "players": ["wizard", "external"] }));
    assert!(
        e.contains("unknown bot `wizard`") && e.contains("scripted"),
        "{e}"
    );
    let e = create_err(serde_json::json!({ "players": ["host"] }));
    assert!(e.contains("2 player slots"), "{e}");
    // create is lazy: nothing is contacted before the first reset.
    let lazy = serde_json::json!({ "options": { "connect": "127.0.0.1:1" } });
    assert!(DirectPool::<Sc2>::new(&lazy.to_string(), 1).is_ok());
    let p = DirectPool::<Sc2>::new("{}", 1).expect("default line-up [host, external]");
    assert_eq!(p.spec().host_slots(), 1);
    assert_eq!(p.spec().players.len(), 2);
}

/// Protects the one-client rule: --connect takes exactly one env.
#[test]
fn connect_refuses_several_envs() {
    let c = Config::parse(br#"{"options": {"connect": "127.0.0.1:5000"}}"#).expect("config");
    let e = Sc2::create(&c, 2).expect_err("2 envs on one server");
    assert!(e.0.contains("exactly 1 env"), "{e}");
}

/// Protects describe: every option the bridge accepts is documented, best is a bot.
#[test]
fn describe_lists_options_bots_and_maps() {
    let d = Sc2::describe();
    let names: Vec<&str> = d.options.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names.len(), 24, "{names:?}");
    for (name, default) in [
        ("map", serde_json::json!("MoveToBeacon")),
        ("step_mul", serde_json::json!(8)),
        ("camera_width", serde_json::json!(24.0)),
        ("connect", serde_json::Value::Null),
    ] {
        let o = d.options.iter().find(|o| o.name == name).unwrap();
        assert_eq!(o.default, default, "{name}");
    }
    assert!(d.bots.contains(&d.best));
    assert!(d.bots.iter().any(|b| b == "external"));
    assert_eq!(d.maps.len(), 7);
}

fn img(bpp: i32, w: i32, data: Vec<u8>) -> ImageData {
    ImageData {
        bits_per_pixel: Some(bpp),
        size: Some(Size2Di {
            x: Some(w),
            y: Some(w),
        }),
        data: Some(data),
    }
}

/// Protects layer decoding: 1-bit layers are MSB first, 32-bit layers little-endian, and a
/// layer of another size is sampled nearest-neighbour.
#[test]
fn layers_decode_by_bit_depth() {
    let bits = img(1, 4, vec![0b1000_0001, 0b0100_0000]);
    assert_eq!(pixel(&bits, 4, 0, 0), 1);
    assert_eq!(pixel(&bits, 4, 1, 0), 0);
    assert_eq!(pixel(&bits, 4, 3, 1), 1);
    assert_eq!(pixel(&bits, 4, 1, 2), 1);
    let mut words = vec![0u8; 16];
    words[4..8].copy_from_slice(&317i32.to_le_bytes());
    let wide = img(32, 2, words);
    assert_eq!(pixel(&wide, 2, 1, 0), 317);
    assert_eq!(pixel(&wide, 4, 2, 0), 317, "upsampled 2 -> 4");
    let bytes = img(8, 2, vec![1, 2, 3, 4]);
    assert_eq!(pixel(&bytes, 2, 1, 1), 4);
    assert_eq!(
        pixel(&img(8, 2, vec![1]), 2, 1, 1),
        0,
        "short data reads as 0"
    );
}

/// Protects the raw interface's grid: row 0 is the top (largest y), and a cell's centre maps
/// back to the same cell.
#[test]
fn grid_and_world_agree() {
    let a = Area {
        x0: 0.0,
        y0: 0.0,
        x1: 64.0,
        y1: 64.0,
    };
    assert_eq!(a.cell(32, 0.5, 63.5), (0, 0));
    assert_eq!(a.cell(32, 63.5, 0.5), (31, 31));
    for (gx, gy) in [(0, 0), (5, 17), (31, 31)] {
        let (x, y) = a.world(32, gx, gy);
        assert_eq!(a.cell(32, x, y), (gx, gy));
    }
}

/// Protects mini-game naming: names and paths resolve, other maps are not mini-games.
#[test]
fn mini_games_resolve() {
    use sc2::maps::MiniGame;
    for m in MiniGame::ALL {
        assert_eq!(MiniGame::from_name(m.name()), Some(m));
        assert_eq!(MiniGame::from_name(m.map_path()), Some(m));
    }
    assert_eq!(MiniGame::from_name("Ladder/AbyssalReefLE.SC2Map"), None);
}

/// A raw unit's disc is clipped to the grid: a radius of any size (1e30 from a fuzzed frame
/// once overflowed `dx * dx` and would have looped for ever) paints the whole grid, once,
/// and a small one only its own cells.
#[test]
fn a_huge_unit_radius_paints_the_grid_and_ends() {
    use sc2::observation::{CH_ENEMY, PLANES, raw};
    use sc2::proto::{Observation, ObservationRaw, Point, Unit};
    let unit = |radius: f32| Unit {
        tag: Some(1),
        alliance: Some(4),
        pos: Some(Point {
            x: Some(32.0),
            y: Some(32.0),
            z: None,
        }),
        radius: Some(radius),
        ..Default::default()
    };
    let area = Area {
        x0: 0.0,
        y0: 0.0,
        x1: 64.0,
        y1: 64.0,
    };
    let r = 16;
    let enemy = |radius: f32| {
        let obs = Observation {
            raw_data: Some(ObservationRaw {
                units: vec![unit(radius)],
                ..Default::default()
            }),
            ..Default::default()
        };
        let mut planes = vec![0u8; PLANES.len() * r * r];
        raw(&mut planes, r, &area, &obs, &[]);
        planes[CH_ENEMY * r * r..(CH_ENEMY + 1) * r * r]
            .iter()
            .filter(|&&v| v > 0)
            .count()
    };
    assert_eq!(enemy(1e30), r * r);
    assert_eq!(enemy(f32::INFINITY), r * r);
    assert_eq!(enemy(f32::NAN), 1, "a NaN radius is a point");
    assert!((2..r * r / 4).contains(&enemy(4.0)), "{}", enemy(4.0));
}
