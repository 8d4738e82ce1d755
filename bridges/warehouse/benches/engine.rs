//! Speed on the paper's three set-ups, single thread (`cargo bench -p warehouse --bench
//! engine`): engine ticks per second of a random learner among Manhattan co-agents (respawn on,
//! the bridge's default; and off on 41x41), and bridge steps per second through `DirectPool`
//! (the SDK's checks, observation planes, vector, mask, events; resets included).

use bot_host_sdk::DirectPool;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use warehouse::Warehouse;
use warehouse::engine::source::below;
use warehouse::engine::{Action, Config, Map, World};

const TICKS: u64 = 10_000;

fn run(world: &mut World, rng: &mut Pcg64Mcg, seed: &mut u64) {
    for _ in 0..TICKS {
        world.act(0, Action::ALL[below(rng, 5)]);
        world.tick();
        if world.taxi(0).state.is_down() {
            *seed += 1;
            world.reset(*seed).unwrap();
        }
    }
}

fn engine(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine_ticks");
    g.throughput(Throughput::Elements(TICKS));
    for (name, respawn) in [
        ("11x11", true),
        ("22x22", true),
        ("41x41", true),
        ("41x41", false),
    ] {
        let map = Map::load(name).unwrap();
        let mut cfg = Config::new(&map, map.coagents + 1);
        cfg.respawn = respawn;
        let mut world = World::new(cfg).unwrap();
        world.reset(0).unwrap();
        let mut rng = Pcg64Mcg::seed_from_u64(1);
        let mut seed = 0;
        let label = format!("{name}/{}", if respawn { "respawn" } else { "no_respawn" });
        g.bench_function(label, |b| b.iter(|| run(&mut world, &mut rng, &mut seed)));
    }
    g.finish();
    let mut g = c.benchmark_group("bridge_steps");
    g.throughput(Throughput::Elements(TICKS));
    for name in ["11x11", "22x22", "41x41"] {
        let config = format!(r#"{{"options": {{"map": "{name}"}}}}"#);
        let mut pool = DirectPool::<Warehouse>::new(&config, 1).unwrap();
        pool.reset(&[0], &[0]).unwrap();
        let mut rng = Pcg64Mcg::seed_from_u64(2);
        let mut seed = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                for _ in 0..TICKS {
                    let a = below(&mut rng, 5) as i32;
                    pool.step(&[0], &[a]).unwrap();
                    if pool.is_done(0) {
                        seed += 1;
                        pool.reset(&[0], &[seed]).unwrap();
                    }
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, engine);
criterion_main!(benches);
