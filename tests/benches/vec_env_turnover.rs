//! What the one episode loop's resets and books cost: env steps per second of ELF through
//! `PoolEnv` (pool without auto-reset; it resets finished envs, keeps their last outputs and the
//! final observations of truncated episodes, and books every row's episode) versus the same
//! plugin pool resetting itself inside `step` with no books at all, at batch 16, single
//! thread, with the
//! same seeded random legal actions. `max_tick = 500` cuts a game every 11 steps, so resets
//! are frequent: the worst case for the hand-made path.
//!
//! `cargo bench -p bot-host-tests --bench vec_env_turnover` (build the plugin first:
//! `cargo build --release -p elf`). Both paths run in one process, side by side.

use std::hint::black_box;

use bot_host::plugin::{Plugin, Pool};
use bot_host_policy::{PoolEnv, VecEnv};
use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{RawPool, Rng};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

mod support;
use support::{choose, release_plugin};

const ENVS: usize = 16;
const STEPS: usize = 64;

fn bench(c: &mut Criterion) {
    let plugin = Plugin::load(&release_plugin("elf"))
        .unwrap_or_else(|e| panic!("{e}\nbuild it first: cargo build --release -p elf"));
    let players = ["host", "simple"];
    let options = serde_json::json!({"max_tick": 500});
    let mut group = c.benchmark_group("elf_turnover_env_steps");
    group.throughput(Throughput::Elements((ENVS * STEPS) as u64));

    let config = serde_json::json!({"players": players, "auto_reset": false, "options": options});
    let mut env = PoolEnv::over(Pool::create(&plugin, &config, ENVS).unwrap());
    env.reset(1).unwrap();
    let nvec = env.spec().action.nvec.clone();
    let mut actions = vec![0i32; ENVS * env.spec().action.len()];
    let mut rng = Rng::seed(1);
    group.bench_function("pool_env", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                choose(env.batch().mask, &nvec, ENVS, &mut rng, &mut actions);
                env.step(black_box(&actions)).unwrap();
            }
        })
    });

    let config = serde_json::json!({"players": players, "auto_reset": true, "options": options});
    let mut pool = Pool::create(&plugin, &config, ENVS).unwrap();
    let ids: Vec<u32> = (0..ENVS as u32).collect();
    let seeds: Vec<u64> = (0..ENVS as u64)
        .map(|e| mix_seed(1 ^ mix_seed(e)))
        .collect();
    pool.reset(&ids, &seeds).unwrap();
    let mut rng = Rng::seed(1);
    group.bench_function("auto_reset_pool", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                choose(&pool.buffers.mask, &nvec, ENVS, &mut rng, &mut actions);
                pool.step(&ids, black_box(&actions)).unwrap();
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
