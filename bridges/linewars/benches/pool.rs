//! Environment steps per second through `DirectPool` (the plugin path minus the C ABI), host
//! slot driven by random legal actions, default options (`--bench pool`).

use bot_host_sdk::{DirectPool, Rng};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use linewars::{LineWars, random_legal_actions};

const STEPS: u64 = 200;

fn pool(c: &mut Criterion) {
    let mut g = c.benchmark_group("pool_steps");
    for batch in [1usize, 64] {
        let config = r#"{"auto_reset": true}"#;
        let mut pool = DirectPool::<LineWars>::new(config, batch).expect("pool");
        let ids: Vec<u32> = (0..batch as u32).collect();
        let seeds: Vec<u64> = (0..batch as u64).collect();
        pool.reset(&ids, &seeds).expect("reset");
        let nvec = pool.spec().action.nvec.clone();
        let m = pool.spec().action.mask_len();
        let mut actions = vec![0i32; pool.action_buffer_len()];
        let mut rng = Rng::seed(7);
        g.throughput(Throughput::Elements(STEPS * batch as u64));
        g.bench_function(format!("random_legal/batch{batch}"), |b| {
            b.iter(|| {
                for _ in 0..STEPS {
                    for (row, a) in actions.chunks_mut(1).enumerate() {
                        random_legal_actions(
                            &pool.mask[row * m..(row + 1) * m],
                            &nvec,
                            &mut rng,
                            a,
                        );
                    }
                    pool.step(&ids, &actions).expect("step");
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, pool);
criterion_main!(benches);
