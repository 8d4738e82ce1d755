//! The ABI's overhead as a ratio robust to a noisy machine: rounds alternate the in-process
//! path (`DirectPool`) and the plugin path (`Pool` through dlopen and the vtable) on the same
//! Deep Line Wars workload, single thread, and report the median of per-round ratios.
//!
//! `cargo build --release -p linewars && cargo bench -p bot-host-tests --bench abi_ratio`
//! (`-- ROUNDS STEPS` to change the default 31 rounds of 200 steps).

use std::time::Instant;

use bot_host::plugin::{Plugin, Pool};
use bot_host_sdk::{DirectPool, RawPool, Rng, rng::mix_seed};
use linewars::LineWars;

mod support;
use support::{choose, linewars_plugin};

const CONFIG: &str = r#"{"players":["host","host"],"auto_reset":true}"#;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let rounds = args.first().copied().unwrap_or(31);
    let steps = args.get(1).copied().unwrap_or(200);
    let plugin = Plugin::load(&linewars_plugin())
        .unwrap_or_else(|e| panic!("{e}\nbuild it first: cargo build --release -p linewars"));
    let config: serde_json::Value = serde_json::from_str(CONFIG).unwrap();
    println!("abi_ratio: {rounds} rounds x {steps} env-step calls, single thread, linewars 30x11");
    println!(
        "{:>6} {:>14} {:>14} {:>10}",
        "batch", "direct st/s", "plugin st/s", "plugin/direct"
    );
    for batch in [1usize, 64] {
        let ids: Vec<u32> = (0..batch as u32).collect();
        let seeds: Vec<u64> = ids.iter().map(|&i| mix_seed(u64::from(i))).collect();
        let mut direct = DirectPool::<LineWars>::new(CONFIG, batch).unwrap();
        let mut pool = Pool::create(&plugin, &config, batch).unwrap();
        direct.reset(&ids, &seeds).unwrap();
        pool.reset(&ids, &seeds).unwrap();
        let nvec = direct.spec().action.nvec.clone();
        let mut actions = vec![0i32; direct.action_buffer_len()];
        let (mut rng_d, mut rng_p) = (Rng::seed(1), Rng::seed(1));
        let (mut d_rate, mut p_rate, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..rounds {
            let t = Instant::now();
            for _ in 0..steps {
                choose(&direct.mask, &nvec, batch * 2, &mut rng_d, &mut actions);
                direct.step(&ids, &actions).unwrap();
            }
            let d = t.elapsed().as_secs_f64();
            let t = Instant::now();
            for _ in 0..steps {
                choose(
                    &pool.buffers.mask,
                    &nvec,
                    batch * 2,
                    &mut rng_p,
                    &mut actions,
                );
                pool.step(&ids, &actions).unwrap();
            }
            let p = t.elapsed().as_secs_f64();
            let n = (steps * batch) as f64;
            d_rate.push(n / d);
            p_rate.push(n / p);
            ratio.push(p / d);
        }
        println!(
            "{batch:>6} {:>14.0} {:>14.0} {:>9.3}x",
            median(d_rate),
            median(p_rate),
            median(ratio)
        );
    }
}
