//! What a scenario adds to one environment step: `after_step` over a Deep Line Wars-sized
//! view (18x11x30 u8 planes, 20 features, 4 events), without hooks and with typical hooks.
//! The figure the issue asks for is `reward hook` minus `no hooks` (median); after the
//! criterion runs, a paired measurement (the two alternate, so machine load hits both alike)
//! prints it directly as "added per env step".
//!
//! `CARGO_TARGET_DIR=/tmp/target-scenario cargo bench -p bot-host-scenario --bench after_step`

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use bot_host_scenario::{Limits, PlanesRef, Scenario, StepOutcome, StepView};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{
    ActionLayout, ActionSpec, Dtype, EnvSpec, Event, PlanesSpec, PlayerSlot, VectorSpec, event_kind,
};
use criterion::{Criterion, criterion_group};

fn spec() -> EnvSpec {
    let mut names: Vec<String> = (1..=20).map(|i| format!("f{i}")).collect();
    names[2] = "gold".into();
    EnvSpec {
        name: "linewars".into(),
        players: vec![
            PlayerSlot {
                name: "player1".into(),
                driver: SlotDriver::Host,
            },
            PlayerSlot {
                name: "player2".into(),
                driver: SlotDriver::Bridge("expert".into()),
            },
        ],
        planes: PlanesSpec {
            channels: 18,
            height: 11,
            width: 30,
            dtype: Dtype::U8,
            low: 0.0,
            high: 1.0,
            names: (0..18).map(|c| format!("p{c}")).collect(),
        },
        vector: VectorSpec {
            low: vec![0.0; 20],
            high: vec![1.0; 20],
            names,
        },
        action: ActionSpec {
            layout: ActionLayout::Global,
            nvec: vec![13],
            cells: 1,
            names: vec![],
        },
        max_events_per_step: 64,
        max_episode_steps: Some(600),
        render: None,
    }
}

fn scenario(tag: &str, header: &str, body: &str) -> Scenario {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("bot-host-scenario-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{tag}.lua"));
    std::fs::write(
        &path,
        format!("scenario.info{{name = '{tag}', bridge = 'linewars', api = 1{header}}}\n{body}"),
    )
    .unwrap();
    let mut s = Scenario::load(&path, Limits::default()).unwrap();
    s.bind(&spec(), 1).unwrap();
    s.on_reset(0, 1).unwrap();
    s
}

struct Rows {
    planes: Vec<u8>,
    vector: Vec<f32>,
    events: [Event; 4],
}

impl Rows {
    fn new(spec: &EnvSpec) -> Rows {
        let ev = |kind, player| Event {
            kind,
            player,
            unit: 1,
            x: 2,
            y: 3,
            value: 1.0,
        };
        Rows {
            planes: vec![0u8; spec.planes.len()],
            vector: (0..20).map(|i| i as f32 / 20.0).collect(),
            events: [
                ev(event_kind::UNIT_CREATED, 0),
                ev(event_kind::LIFE_LOST, 1),
                ev(event_kind::RESOURCE_GATHERED, 0),
                ev(event_kind::LIFE_LOST, 0),
            ],
        }
    }

    fn step(&self, s: &mut Scenario) -> f32 {
        let (mut reward, mut cost, mut term, mut trunc) = ([0f32], [0f32], 0u8, 0u8);
        s.after_step(
            0,
            StepView {
                planes: PlanesRef::U8(black_box(&self.planes)),
                vector: black_box(&self.vector),
                events: black_box(&self.events),
                step: 1,
            },
            StepOutcome {
                reward: &mut reward,
                cost: &mut cost,
                terminated: &mut term,
                truncated: &mut trunc,
            },
        )
        .unwrap();
        black_box(reward[0])
    }
}

const CASES: [(&str, &str, &str); 7] = [
    ("no hooks", "", "function on_reset() end"),
    (
        "reward hook: constant",
        "",
        "function reward(obs, events) return 0.01 end",
    ),
    (
        "reward hook: vector_named + events:sum",
        "",
        "function reward(obs, events)\n  return 0.01 * obs:vector_named('gold') - 0.1 * events:sum(kind.LIFE_LOST, 0)\nend",
    ),
    (
        "reward hook: obs:vector(i) + #events",
        "",
        "local GOLD = 3\nfunction reward(obs, events) return obs:vector(GOLD) * 0.01 + #events * 0 end",
    ),
    (
        "on_event(LIFE_LOST) handler + reward",
        "",
        "local lost = 0\non_event(kind.LIFE_LOST, function(e) lost = lost + e.value end)\n\
         function reward(obs, events) local r = -0.1 * lost; lost = 0; return r end",
    ),
    (
        "reward + cost + terminate",
        "",
        "function reward(obs, events) return 0.01 end\n\
         function cost(obs, events) return events:count(kind.LIFE_LOST, 0) end\n\
         function terminate(obs) return false, false end",
    ),
    (
        "reward hook with planes = true (copies 5940 plane bytes)",
        ", planes = true",
        "function reward(obs) return obs:plane(1, 1, 1) end",
    ),
];

fn tag(name: &str) -> String {
    name.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
}

fn bench(c: &mut Criterion) {
    let rows = Rows::new(&spec());
    let mut group = c.benchmark_group("after_step");
    for (name, header, body) in CASES {
        let mut s = scenario(&tag(name), header, body);
        group.bench_function(name, |b| b.iter(|| rows.step(&mut s)));
    }
    group.finish();
}

/// Median over rounds of (with − without), the two timed back to back in each round.
fn added_per_step() {
    const STEPS: u32 = 20_000;
    const ROUNDS: usize = 41;
    let rows = Rows::new(&spec());
    let (_, h, b) = CASES[0];
    let mut without = scenario("paired_none", h, b);
    let time = |s: &mut Scenario| {
        let t = Instant::now();
        for _ in 0..STEPS {
            rows.step(s);
        }
        t.elapsed().as_nanos() as f64 / STEPS as f64
    };
    println!("\nadded per env step (paired, median of {ROUNDS} rounds of {STEPS} steps):");
    for (name, header, body) in &CASES[1..] {
        let mut with = scenario(&format!("paired_{}", tag(name)), header, body);
        let (mut adds, mut base) = (Vec::new(), Vec::new());
        for _ in 0..ROUNDS {
            let a = time(&mut without);
            let b = time(&mut with);
            adds.push(b - a);
            base.push(a);
        }
        adds.sort_by(f64::total_cmp);
        base.sort_by(f64::total_cmp);
        println!(
            "  {name:58} {:7.1} ns  (no hooks: {:.1} ns)",
            adds[ROUNDS / 2],
            base[ROUNDS / 2]
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    added_per_step();
    Criterion::default().configure_from_args().final_summary();
}
