//! Benchmarks of the learners on Deep Line Wars, in-process, libtorch on 1 thread:
//! - `train/<algo>`: env steps per second of a short training run on map 12x11 (16 envs on
//!   2 workers; replay learners start learning after 256 transitions so updates are included);
//! - `act/batch1`: one decision of the default PPO network at batch 1 on a 16x16 map, with
//!   p50/p99 over 2000 timed calls printed first (criterion's figures follow);
//! - the peak resident memory of the process after the training runs (VmHWM).
//!
//! `cargo bench -p bot-host-learners` (set LIBTORCH as for every build).

use std::time::{Duration, Instant};

use bot_host_learners::ppo::PPO;
use bot_host_learners::{ALGORITHMS, Algorithm, NoHooks, TrainConfig, load_agent, train};
use bot_host_policy::{DirectVecEnv, VecEnv};
use criterion::{Criterion, Throughput};
use linewars::LineWars;
use serde_json::json;

fn envs(map: &str, workers: usize, n: usize) -> Vec<Box<dyn VecEnv + Send>> {
    (0..workers)
        .map(|_| {
            Box::new(
                DirectVecEnv::<LineWars>::new(&["host", "expert"], json!({"map": map}), n).unwrap(),
            ) as Box<dyn VecEnv + Send>
        })
        .collect()
}

fn bench_hyper(algo: &dyn Algorithm) -> serde_json::Map<String, serde_json::Value> {
    let v = match algo.name() {
        "dqn" | "rainbow" => json!({"learning_starts": 256}),
        _ => json!({}),
    };
    v.as_object().cloned().unwrap_or_default()
}

fn run(algo: &dyn Algorithm, steps: u64) -> Duration {
    let dir = std::env::temp_dir().join(format!("bh-bench-{algo}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = TrainConfig {
        steps,
        hyper: bench_hyper(algo),
        checkpoint_every: 0,
        eval_every: 0,
        ..TrainConfig::default()
    };
    let t = Instant::now();
    train(algo, envs("12x11", 2, 8), &cfg, &dir, &mut NoHooks).unwrap();
    let el = t.elapsed();
    let _ = std::fs::remove_dir_all(&dir);
    el
}

fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    tch::set_num_threads(1);
    // A default-network agent for a 16x16 map (a short PPO run writes its checkpoint).
    let dir = std::env::temp_dir().join(format!("bh-bench-act-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = TrainConfig {
        steps: 256,
        checkpoint_every: 0,
        eval_every: 0,
        ..TrainConfig::default()
    };
    let mut small = cfg.clone();
    small.hyper.insert("num_steps".into(), json!(16));
    train(&PPO, envs("16x16", 1, 16), &small, &dir, &mut NoHooks).unwrap();
    let mut env =
        DirectVecEnv::<LineWars>::new(&["host", "expert"], json!({"map": "16x16"}), 1).unwrap();
    env.reset(1).unwrap();
    let mut agent = load_agent(&dir, env.spec(), tch::Device::Cpu).unwrap();
    let mut actions = vec![0i32; env.spec().action.len()];
    for _ in 0..50 {
        agent.act(&env.batch(), &[0], &mut actions);
    }
    let mut times: Vec<f64> = (0..2000)
        .map(|_| {
            let t = Instant::now();
            agent.act(&env.batch(), &[0], &mut actions);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!(
        "act/batch1 16x16 (default network, 1 thread): p50 {:.3} ms, p99 {:.3} ms",
        times[times.len() / 2],
        times[times.len() * 99 / 100]
    );
    let _ = std::fs::remove_dir_all(&dir);

    let mut c = Criterion::default()
        .configure_from_args()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1));
    c.bench_function("act/batch1", |b| {
        b.iter(|| agent.act(&env.batch(), &[0], &mut actions))
    });
    let mut g = c.benchmark_group("train");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for algo in ALGORITHMS {
        let steps = 2048;
        g.throughput(Throughput::Elements(steps));
        g.bench_function(algo.name(), |b| {
            b.iter_custom(|iters| (0..iters).map(|_| run(algo, steps)).sum())
        });
    }
    g.finish();
    c.final_summary();
    println!(
        "peak resident memory after the training runs: {:.0} MiB",
        peak_rss_mib()
    );
}
