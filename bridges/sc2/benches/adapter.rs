//! The bridge's per-step work without the game: decoding one observation `Response` from its
//! bytes and turning it into planes, vector and mask (64x64 feature layers).

use criterion::{Criterion, criterion_group, criterion_main};
use prost::Message;
use sc2::observation::{self, PLANES};
use sc2::proto::{
    FeatureLayers, FeatureLayersMinimap, ImageData, Observation, ObservationFeatureLayer, Response,
    ResponseObservation, Size2Di, response,
};

fn layer(r: usize, bpp: i32, f: impl Fn(usize) -> u8) -> Option<ImageData> {
    let bytes = r * r * (bpp as usize).max(8) / 8;
    Some(ImageData {
        bits_per_pixel: Some(bpp),
        size: Some(Size2Di {
            x: Some(r as i32),
            y: Some(r as i32),
        }),
        data: Some((0..bytes).map(f).collect()),
    })
}

fn sample(r: usize) -> Vec<u8> {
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
    let obs = Observation {
        game_loop: Some(100),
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
    .encode_to_vec()
}

fn bench(c: &mut Criterion) {
    let r = 64;
    let bytes = sample(r);
    let mut planes = vec![0u8; PLANES.len() * r * r];
    let mut vector = vec![0f32; observation::VECTOR.len()];
    let mut mask = [0u8; 6];
    c.bench_function("decode+adapt 64x64 observation", |b| {
        b.iter(|| {
            let resp = Response::decode(bytes.as_slice()).expect("decodes");
            let Some(response::Response::Observation(o)) = resp.response else {
                unreachable!()
            };
            let obs = o.observation.unwrap_or_default();
            observation::features(&mut planes, r, &obs);
            observation::vector(&mut vector, &obs, &planes, r);
            sc2::actions::features_mask(&mut mask, &obs);
            std::hint::black_box(&planes);
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
