//! Engine speed: ticks per second, one thread, both players active.
//!
//! `simple` against `hitandrun`, both deciding every tick (the heaviest setting), over
//! consecutive generated games; a finished game is reset with the next seed.
//! Run: `CARGO_TARGET_DIR=/tmp/target-elf cargo bench -p elf --bench ticks`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use elf::bots::BotKind;
use elf::matchup::{Match, MatchConfig, Seat};

const TICKS: u64 = 20_000;

fn runner(bot_frame_skip: i32) -> impl FnMut() -> u64 {
    let mut m = Match::new(MatchConfig {
        seats: [Seat::Bot(BotKind::Simple), Seat::Bot(BotKind::HitAndRun)],
        bot_frame_skip,
        ..MatchConfig::default()
    });
    let mut seed = 0;
    m.reset(seed);
    move || {
        let mut n = 0;
        while n < TICKS {
            if m.game.is_over() {
                seed += 1;
                m.reset(seed);
            }
            m.tick();
            n += 1;
        }
        m.game.tick as u64
    }
}

fn ticks(c: &mut Criterion) {
    let mut g = c.benchmark_group("elf");
    g.throughput(Throughput::Elements(TICKS));
    g.sample_size(20);
    let mut every_tick = runner(1);
    g.bench_function("simple_vs_hitandrun_every_tick", |b| {
        b.iter(&mut every_tick)
    });
    let mut fs20 = runner(20);
    g.bench_function("simple_vs_hitandrun_fs20", |b| b.iter(&mut fs20));
    g.finish();
}

criterion_group!(benches, ticks);
criterion_main!(benches);
