//! Engine speed, single thread: one random learner (actions 0..=4 uniform) and taxis-1
//! Manhattan co-agents, tps 1, constant control, random spawn, seed-555 delivery points; the
//! world resets when the learner's episode ends (its crash, or `--max-steps`). Prints
//! `steps_per_s <float>` and comment lines starting with `#`.
//!
//! `cargo run --release -p warehouse --example speed -- --width 11 --height 11 --taxis 10 \
//!  --steps 100000 --seed 1 [--respawn] [--max-steps N]`

use std::io::Write;
use std::time::Instant;

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use warehouse::engine::source::below;
use warehouse::engine::{Action, Cause, Config, Event, Map, World};

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    match args.iter().position(|a| a == name) {
        None => default,
        Some(i) => match args.get(i + 1).map(|v| v.parse()) {
            Some(Ok(v)) => v,
            _ => {
                eprintln!("{name} needs a value");
                std::process::exit(2);
            }
        },
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let width: i64 = arg(&args, "--width", 11);
    let height: i64 = arg(&args, "--height", 11);
    let taxis: usize = arg(&args, "--taxis", 10);
    let steps: u64 = arg(&args, "--steps", 100_000);
    let seed: u64 = arg(&args, "--seed", 1);
    let max_steps: u64 = arg(&args, "--max-steps", 0);
    let respawn = args.iter().any(|a| a == "--respawn");
    let map = Map::generated(width, height, 555).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let mut cfg = Config::new(&map, taxis);
    cfg.respawn = respawn;
    let mut world = World::new(cfg).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let start = Instant::now();
    let mut episodes = 1u64;
    let mut on_grid = 0u64;
    let mut in_episode = 0u64;
    let mut causes = [0u64; 3];
    world.reset(seed).expect("reset");
    for _ in 0..steps {
        let a = Action::ALL[below(&mut rng, 5)];
        world.act(0, a);
        world.tick();
        in_episode += 1;
        on_grid += world.on_grid() as u64;
        let down = world.taxi(0).state.is_down();
        if down {
            for e in world.events() {
                if let Event::Crash { taxi: 0, cause, .. } = e {
                    causes[match cause {
                        Cause::Wall => 0,
                        Cause::Rammed(_) => 1,
                        Cause::RammedBy(_) => 2,
                    }] += 1;
                }
            }
        }
        if down || (max_steps > 0 && in_episode >= max_steps) {
            world.reset(seed.wrapping_add(episodes)).expect("reset");
            episodes += 1;
            in_episode = 0;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    // A closed pipe (`| head -1`) is not an error of the measurement: ignore write failures.
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "steps_per_s {:.1}", steps as f64 / secs);
    let _ = writeln!(
        out,
        "# {width}x{height}, {taxis} taxis, respawn {respawn}: {steps} steps in {secs:.3} s, \
         {episodes} episodes (mean {:.1} steps), mean taxis on the grid {:.2}",
        steps as f64 / episodes as f64,
        on_grid as f64 / steps as f64
    );
    let crashes = causes.iter().sum::<u64>().max(1) as f64;
    let _ = writeln!(
        out,
        "# learner crashes: wall {:.1} %, learner_hit_agent {:.1} %, hit_by_agent {:.1} %",
        100.0 * causes[0] as f64 / crashes,
        100.0 * causes[1] as f64 / crashes,
        100.0 * causes[2] as f64 / crashes
    );
}
