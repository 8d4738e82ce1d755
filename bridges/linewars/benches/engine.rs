//! Engine speed: ticks per second of the expert against a masked random player, single thread,
//! no bridge (`cargo bench -p linewars --bench engine`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use linewars::engine::{Compat, Game, GameConfig, RuleSet, Rules};
use linewars::workloads::expert_vs_random;

const TICKS: u64 = 60_000;

fn game(compat: bool) -> Game {
    let mut rules = Rules::new(RuleSet::Paper2017);
    if compat {
        rules.compat = Compat::ALL;
    }
    Game::new(GameConfig::new(rules))
}

fn engine(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine_ticks");
    g.throughput(Throughput::Elements(TICKS));
    for (name, compat) in [("2017_fixed", false), ("2017_compat", true)] {
        let mut gm = game(compat);
        let mut seed = 0;
        g.bench_function(format!("expert_vs_random/{name}"), |b| {
            b.iter(|| {
                seed += 1;
                expert_vs_random(&mut gm, 0, seed, TICKS)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, engine);
criterion_main!(benches);
