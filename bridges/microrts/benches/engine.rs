//! Native speed: game cycles per second on basesWorkers16x16A (the real engine's map when the
//! peer tests have cached it, else our `bases16x16`) with the same bot pair the Java side is
//! timed with (WorkerRush vs LightRush), plus the GridNet observation and mask cost.
//! Java side: see README ("Benchmarks").

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use microrts::actions::PlayerAction;
use microrts::bots::{Bot, BotKind};
use microrts::map::Map;
use microrts::observation;
use microrts::state::GameState;
use microrts::units::UnitTypeTable;

fn map16(utt: &UnitTypeTable) -> Map {
    let home = std::env::var("HOME").unwrap_or_default();
    let real =
        format!("{home}/.cache/bot-host/gym-microrts-0.6.0/maps/16x16/basesWorkers16x16A.xml");
    Map::load(&real, utt).unwrap_or_else(|_| Map::load("bases16x16", utt).unwrap())
}

/// One full game; returns the cycles played.
fn game(gs: &mut GameState, map: &Map, bots: &mut [Bot; 2], pa: &mut [PlayerAction; 2]) -> u64 {
    gs.reset_to(map);
    loop {
        for p in 0..2 {
            bots[p].act(gs, p as i32, &mut pa[p]);
        }
        for p in pa.iter() {
            gs.issue_safe(p);
        }
        if gs.cycle() || gs.time >= 5000 {
            return gs.time as u64;
        }
    }
}

fn bench(c: &mut Criterion) {
    let utt = UnitTypeTable::new(2);
    let map = map16(&utt);
    let cells = (map.width * map.height) as usize;
    let mut gs = GameState::new(&map, &utt);
    eprintln!(
        "map {}: one GameState holds {} bytes",
        map.name,
        gs.footprint()
    );
    let kinds = ["workerrush", "lightrush"].map(|n| BotKind::from_name(n).unwrap());
    let mut bots = kinds.map(|k| Bot::new(k, cells));
    let mut pa = [
        PlayerAction::with_capacity(cells),
        PlayerAction::with_capacity(cells),
    ];
    let cycles = game(&mut gs, &map, &mut bots, &mut pa);
    let mut g = c.benchmark_group("microrts_16x16");
    g.throughput(Throughput::Elements(cycles));
    g.bench_function("workerrush_vs_lightrush_game_cycles", |b| {
        b.iter(|| black_box(game(&mut gs, &map, &mut bots, &mut pa)))
    });
    let mut passive = [BotKind::Passive; 2].map(|k| Bot::new(k, cells));
    g.throughput(Throughput::Elements(5000));
    g.bench_function("passive_game_5000_cycles", |b| {
        b.iter(|| black_box(game(&mut gs, &map, &mut passive, &mut pa)))
    });
    gs.reset_to(&map);
    let mut planes = vec![0u8; observation::CHANNELS * cells];
    let mut mask = vec![0u8; observation::CELL_LOGITS * cells];
    g.throughput(Throughput::Elements(1));
    g.bench_function("gridnet_observation_and_mask", |b| {
        b.iter(|| {
            observation::write_planes(&gs, 0, false, &mut planes);
            observation::write_mask(&gs, 0, &mut mask);
            black_box((&planes, &mask));
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
