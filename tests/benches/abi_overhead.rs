//! The plugin ABI's overhead: env steps per second of Deep Line Wars through the plugin
//! (`bot_host::plugin::Pool`, dlopen + vtable + catch_unwind) versus the same engine called
//! as a Rust library (`bot_host_sdk::DirectPool`, the same SDK checks without the ABI), at
//! batch 1 and 64, single thread, with the same seeded random legal actions.
//!
//! `cargo bench -p bot-host-tests --bench abi_overhead` (build plugins first:
//! `cargo build --release -p linewars`). Both paths run in one process, side by side.

use std::hint::black_box;

use bot_host::plugin::{Plugin, Pool};
use bot_host_sdk::{DirectPool, RawPool, Rng, rng::mix_seed};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use linewars::LineWars;

mod support;
use support::{choose, linewars_plugin};

const CONFIG: &str = r#"{"players":["host","host"]}"#;
const STEPS: usize = 64;

fn done_ids(terminated: &[u8], truncated: &[u8], out: &mut Vec<u32>) {
    out.clear();
    out.extend(
        (0..terminated.len() as u32)
            .filter(|&i| terminated[i as usize] | truncated[i as usize] != 0),
    );
}

fn bench(c: &mut Criterion) {
    let path = linewars_plugin();
    let plugin = Plugin::load(&path)
        .unwrap_or_else(|e| panic!("{e}\nbuild it first: cargo build --release -p linewars"));
    let config: serde_json::Value = serde_json::from_str(CONFIG).unwrap();
    let mut group = c.benchmark_group("linewars_env_steps");
    for batch in [1usize, 64] {
        group.throughput(Throughput::Elements((batch * STEPS) as u64));
        let ids: Vec<u32> = (0..batch as u32).collect();
        let seeds: Vec<u64> = ids.iter().map(|&i| mix_seed(u64::from(i))).collect();

        let mut direct = DirectPool::<LineWars>::new(CONFIG, batch).unwrap();
        direct.reset(&ids, &seeds).unwrap();
        let nvec = direct.spec().action.nvec.clone();
        let mut actions = vec![0i32; direct.action_buffer_len()];
        let mut rng = Rng::seed(1);
        let mut finished = Vec::new();
        group.bench_with_input(BenchmarkId::new("direct", batch), &batch, |b, &batch| {
            b.iter(|| {
                for _ in 0..STEPS {
                    choose(&direct.mask, &nvec, batch * 2, &mut rng, &mut actions);
                    direct.step(&ids, black_box(&actions)).unwrap();
                    done_ids(&direct.terminated, &direct.truncated, &mut finished);
                    if !finished.is_empty() {
                        let s: Vec<u64> = finished.iter().map(|&i| u64::from(i)).collect();
                        direct.reset(&finished, &s).unwrap();
                    }
                }
            })
        });

        let mut pool = Pool::create(&plugin, &config, batch).unwrap();
        pool.reset(&ids, &seeds).unwrap();
        let mut rng = Rng::seed(1);
        group.bench_with_input(BenchmarkId::new("plugin", batch), &batch, |b, &batch| {
            b.iter(|| {
                for _ in 0..STEPS {
                    choose(&pool.buffers.mask, &nvec, batch * 2, &mut rng, &mut actions);
                    pool.step(&ids, black_box(&actions)).unwrap();
                    done_ids(
                        &pool.buffers.terminated,
                        &pool.buffers.truncated,
                        &mut finished,
                    );
                    if !finished.is_empty() {
                        let s: Vec<u64> = finished.iter().map(|&i| u64::from(i)).collect();
                        pool.reset(&finished, &s).unwrap();
                    }
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
