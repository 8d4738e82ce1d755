//! Engine speed on the paper's three set-ups: ticks per second of a random learner among
//! Manhattan co-agents (respawn on, the bridge's default), single thread, no bridge
//! (`cargo bench -p warehouse --bench engine`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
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
}

criterion_group!(benches, engine);
criterion_main!(benches);
