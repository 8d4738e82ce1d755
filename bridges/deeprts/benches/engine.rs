//! Game updates per second of the engine itself, single thread, on the 10x10 two-player map
//! with the original's `Config::defaults()`, in the three modes the original was measured in:
//! both players idle, a random action (uniform over the 16 ids) for each player every tick,
//! and every ten ticks. A game is reset when it ends and every 20 000 ticks. Also: env steps
//! per second through the bridge (DirectPool, one_v_one against `rules`).

#[path = "support/cpu_time.rs"]
mod cpu_time;

use std::hint::black_box;

use bot_host_sdk::{DirectPool, Rng};
use cpu_time::ThreadCpuTime;
use criterion::measurement::Measurement;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deeprts::{Action, DeepRts, Game, GameConfig, Map};

const TICKS: u64 = 100_000;
const EPISODE: u64 = 20_000;

fn run(game: &mut Game, rng: &mut Rng, every: u64, ticks: u64) {
    let mut countdown = 0;
    for _ in 0..ticks {
        if every > 0 {
            if countdown == 0 {
                countdown = every;
                for p in 0..2 {
                    // Uniform over the 16 ids (16 divides 2^64, so the top bits are exact).
                    let a = Action::ALL[(rng.next_u64() >> 60) as usize];
                    game.do_action(p, a);
                }
            }
            countdown -= 1;
        }
        game.update();
        if game.is_terminal() || game.ticks() >= EPISODE {
            game.reset(rng.next_u64());
        }
    }
}

fn updates<M: Measurement>(c: &mut Criterion<M>, group_name: &str) {
    let map = Map::builtin("10x10-2p").unwrap().unwrap();
    let mut group = c.benchmark_group(group_name);
    group.throughput(Throughput::Elements(TICKS));
    for (name, every) in [
        ("idle", 0),
        ("random_every_tick", 1),
        ("random_every_10_ticks", 10),
    ] {
        let mut game = Game::new(&map, GameConfig::original_defaults(), 2, 1).unwrap();
        let mut rng = Rng::seed(2);
        group.bench_function(name, |b| {
            b.iter(|| {
                run(&mut game, &mut rng, every, TICKS);
                black_box(game.ticks())
            })
        });
    }
    group.finish();
}

fn updates_wall(c: &mut Criterion) {
    updates(c, "updates_10x10_2p");
}

fn updates_cpu(c: &mut Criterion<ThreadCpuTime>) {
    updates(c, "updates_10x10_2p_cpu");
}

fn bridge_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("bridge_steps");
    let steps = 10_000u64;
    group.throughput(Throughput::Elements(steps));
    for (name, cfg) in [
        ("one_v_one_vs_rules", r#"{"auto_reset":true}"#),
        (
            "lava_maze",
            r#"{"auto_reset":true,"options":{"scenario":"lava_maze"}}"#,
        ),
    ] {
        let mut pool = DirectPool::<DeepRts>::new(cfg, 1).unwrap();
        pool.reset(&[0], &[0]).unwrap();
        let n = pool.spec().action.nvec[0] as usize;
        let mut rng = Rng::seed(3);
        group.bench_function(name, |b| {
            b.iter(|| {
                for _ in 0..steps {
                    let legal = (0..n).filter(|&i| pool.mask[i] == 1).count();
                    let mut k = rng.below(legal.max(1));
                    let a = (0..n).find(|&i| {
                        pool.mask[i] == 1 && {
                            let hit = k == 0;
                            k = k.saturating_sub(1);
                            hit
                        }
                    });
                    pool.step(&[0], &[a.unwrap_or(0) as i32]).unwrap();
                }
                black_box(pool.reward[0])
            })
        });
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .measurement_time(std::time::Duration::from_secs(4))
}

criterion_group! {
    name = wall;
    config = config();
    targets = updates_wall, bridge_steps
}
criterion_group! {
    name = cpu;
    config = config().with_measurement(ThreadCpuTime);
    targets = updates_cpu
}
criterion_main!(wall, cpu);
