//! Writes the binary and generated seeds of the fuzz corpora (the text seeds are copies of
//! the project's own maps, scenarios and protocol fixtures): SC2 `Response` frames, a small
//! checkpoint, and the engine's view of every built-in microRTS map in JSON.
//!
//! `cargo run -p bot-host-fuzz --example write_seeds` (rewrites `tests/fuzz/corpus/*/gen-*`).

use std::path::{Path, PathBuf};

use bot_host_nn::checkpoint::{Checkpoint, CheckpointMeta, SpecFingerprint};
use prost::Message;
use sc2::proto::{
    FeatureLayers, FeatureLayersMinimap, ImageData, Observation, ObservationFeatureLayer,
    ObservationRaw, PlayerCommon, Point, PointI, RectangleI, Response, ResponseGameInfo,
    ResponseObservation, Size2Di, StartRaw, Unit, response,
};

fn corpus(target: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("corpus")
        .join(target);
    std::fs::create_dir_all(&dir).expect("corpus folder");
    dir
}

fn write(target: &str, name: &str, bytes: &[u8]) {
    let path = corpus(target).join(format!("gen-{name}"));
    std::fs::write(&path, bytes).expect("write seed");
    println!("{} ({} bytes)", path.display(), bytes.len());
}

fn layer(r: i32, bpp: i32, f: impl Fn(usize) -> u8) -> Option<ImageData> {
    let bytes = (r * r * bpp.max(8) / 8) as usize;
    Some(ImageData {
        bits_per_pixel: Some(bpp),
        size: Some(Size2Di {
            x: Some(r),
            y: Some(r),
        }),
        data: Some((0..bytes).map(f).collect()),
    })
}

fn observation(r: i32) -> Response {
    let screen = FeatureLayers {
        player_relative: layer(r, 8, |i| (i % 5) as u8),
        selected: layer(r, 1, |i| (i % 3) as u8),
        visibility_map: layer(r, 8, |_| 2),
        unit_type: layer(r, 32, |i| (i % 7) as u8),
        unit_hit_points_ratio: layer(r, 8, |i| i as u8),
        unit_density: layer(r, 8, |i| (i % 2) as u8),
        ..Default::default()
    };
    let minimap = FeatureLayersMinimap {
        player_relative: layer(r, 8, |i| (i % 5) as u8),
        selected: layer(r, 1, |i| (i % 3) as u8),
        visibility_map: layer(r, 8, |_| 2),
        camera: layer(r, 1, |_| 255),
        ..Default::default()
    };
    let unit = |tag: u64, alliance: i32, x: f32, y: f32| Unit {
        tag: Some(tag),
        alliance: Some(alliance),
        unit_type: Some(48),
        pos: Some(Point {
            x: Some(x),
            y: Some(y),
            z: Some(0.0),
        }),
        radius: Some(0.5),
        health: Some(45.0),
        health_max: Some(45.0),
        ..Default::default()
    };
    let obs = Observation {
        game_loop: Some(100),
        player_common: Some(PlayerCommon {
            minerals: Some(50),
            army_count: Some(2),
            ..Default::default()
        }),
        raw_data: Some(ObservationRaw {
            units: vec![unit(1, 1, 10.0, 12.0), unit(2, 4, 30.5, 20.25)],
            ..Default::default()
        }),
        feature_layer_data: Some(ObservationFeatureLayer {
            renders: Some(screen),
            minimap_renders: Some(minimap),
        }),
        ..Default::default()
    };
    Response {
        id: Some(1),
        status: Some(3),
        response: Some(response::Response::Observation(ResponseObservation {
            observation: Some(obs),
            ..Default::default()
        })),
        ..Default::default()
    }
}

fn game_info() -> Response {
    let p = |x, y| {
        Some(PointI {
            x: Some(x),
            y: Some(y),
        })
    };
    Response {
        id: Some(2),
        status: Some(3),
        response: Some(response::Response::GameInfo(ResponseGameInfo {
            map_name: Some("fuzz".into()),
            start_raw: Some(StartRaw {
                map_size: Some(Size2Di {
                    x: Some(64),
                    y: Some(64),
                }),
                playable_area: Some(RectangleI {
                    p0: p(8, 8),
                    p1: p(56, 56),
                }),
                ..Default::default()
            }),
            ..Default::default()
        })),
        ..Default::default()
    }
}

fn main() {
    write(
        "sc2_response",
        "observation-8",
        &observation(8).encode_to_vec(),
    );
    write(
        "sc2_response",
        "observation-16",
        &observation(16).encode_to_vec(),
    );
    write("sc2_response", "game-info", &game_info().encode_to_vec());
    write(
        "sc2_response",
        "error",
        &Response {
            id: Some(3),
            error: vec!["Game has already ended".into()],
            status: Some(5),
            ..Default::default()
        }
        .encode_to_vec(),
    );

    let dir = std::env::temp_dir().join(format!("write-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    let path = dir.join("c.safetensors");
    let meta = CheckpointMeta {
        algorithm: "ppo".into(),
        spec: SpecFingerprint {
            hash: "00112233445566ff".into(),
            summary: "planes 1x2x2 u8, vector 1, actions [2]".into(),
        },
        env_steps: 128,
        updates: 1,
        wall_s: 0.5,
        hyper: serde_json::json!({ "learning_rate": 0.00025 }),
        extra: serde_json::json!({ "episodes": 3 }),
    };
    let weights = tch::Tensor::from_slice(&[0.5f32, -1.0, 2.0, 0.0, 1e-3, 3.5]).view([2, 3]);
    let tensors = vec![
        ("model.w".to_string(), weights),
        (
            "model.steps".to_string(),
            tch::Tensor::from_slice(&[7i64, 9]),
        ),
    ];
    Checkpoint::save(&path, &meta, &tensors).expect("save a checkpoint");
    write(
        "checkpoint",
        "small",
        &std::fs::read(&path).expect("read it back"),
    );
    let _ = std::fs::remove_dir_all(&dir);

    let utt = microrts::units::UnitTypeTable::new(2);
    for (name, _) in microrts::map::BUILTIN {
        let map = microrts::map::Map::load(name, &utt).expect("a built-in map");
        let gs = microrts::state::GameState::new(&map, &utt);
        let mut out = String::new();
        microrts::json::write_state(&gs, &mut out);
        write("microrts_protocol", &format!("{name}.json"), out.as_bytes());
    }
}
