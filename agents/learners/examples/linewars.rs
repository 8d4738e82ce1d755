//! Train and evaluate the learners on Deep Line Wars, in-process (no plugin loading).
//!
//! ```text
//! cargo run --release -p bot-host-learners --example linewars -- train ALGO --steps N --out DIR
//!     [--map 12x11] [--opponent expert|random|mix] [--workers 2] [--envs 8] [--seed 1]
//!     [--threads 1] [--paper true] [--set key=value]...
//! cargo run --release -p bot-host-learners --example linewars -- eval PATH
//!     [--map 12x11] [--opponent expert|random] [--episodes 200] [--greedy] [--epsilon E]
//!     [--seed 12345]
//! cargo run --release -p bot-host-learners --example linewars -- baseline [--map 12x11]
//!     [--opponent expert|random] [--episodes 200]
//! ```
//!
//! `train` plays the learner as player 1 against the built-in expert (or the random agent, or
//! both); DQN and Rainbow start from the adapted hyperparameters of [`preset`] unless
//! `--paper true` is given; `eval` plays a checkpoint
//! (file or training folder) against the expert or, with both slots on the host, against the
//! random agent; `baseline` reports random play against the expert.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

use bot_host_learners::eval::evaluate_slots;
use bot_host_learners::{
    ALGORITHMS, AgentOptions, Algorithm, Progress, TrainConfig, TrainHooks, Versus, evaluate,
    load_agent_with, train,
};
use bot_host_policy::{Agent, DirectVecEnv, Random, VecEnv};
use linewars::LineWars;
use serde_json::{Value, json};

/// Replay-learner hyperparameters adapted to Deep Line Wars on the small maps (applied under
/// any `--set`; `--paper true` trains with the algorithm's own defaults instead). The game pays a
/// single +1/-1 when it ends, after about 200-450 steps, and the runs here are 5e4-2.5e5 env
/// steps on a shared CPU, while the defaults are tuned for Atari runs of 1e7 (CleanRL's
/// `dqn_atari.py`) or 5e7 (Rainbow) steps with dense clipped rewards.
fn preset(algo: &dyn Algorithm) -> serde_json::Map<String, Value> {
    let v = match algo.name() {
        // CleanRL's small-task DQN settings (`dqn.py`: lr 2.5e-4, batch 128, buffer 1e4,
        // one update per 10 steps, 1e4 warm-up steps, final epsilon 0.05) in place of
        // `dqn_atari.py`'s, whose 8e4-step warm-up and 1e6-step exploration a 1e5-step run
        // never leaves. Two changes from it, both against the maximisation bias of a game
        // that pays one +-1 after ~300 steps among up to 12 nearly equal legal actions:
        // the target net is copied every 4000 env steps (400 updates; `dqn.py` copies every
        // 50 updates, which left the online and target nets so alike that the double-Q
        // target kept the max's bias and the mean Q rose to 1.0, above any return), and
        // epsilon reaches its floor after 20% of the run, not 50%, so the replay holds the
        // greedy policy's own games while it learns. The smaller network is for CPU speed.
        // Not yet enough: on 12x11 against random, 1e5-step runs with these settings swing
        // between ~25% and ~58% wins from one checkpoint to the next, the greedy policy
        // drifting towards hoarding gold (cursor moves), where more actions are legal and so
        // the max over next actions is biased higher. What fixed it (session 3) was the
        // decision interval, not these settings: through `bot-host train --option
        // frame_skip=40` (this example keeps the bridge's 10), with the target copied every
        // 1000 env steps and 30% exploration, two 6e4-step seeds beat random 334/400 and
        // 323/400 (random vs random: 230/400); the same settings at frame_skip 10 won 199/400.
        // The README's "Training" section has the command.
        "dqn" => json!({
            "learning_rate": 2.5e-4,
            "batch_size": 128,
            "buffer_size": 10_000,
            "target_network_frequency": 4000,
            "train_frequency": 10.0,
            "learning_starts": 10_000,
            "exploration_fraction": 0.2,
            "end_e": 0.05,
            "net_channels": [16, 32],
            "net_hidden": 128,
        }),
        // Rainbow: every return of this game lies in [-1, 1] (one +1/-1 at the end, 0 before
        // it), so the C51 support is [-1, 1]; the paper's [-10, 10] leaves those returns 5 of
        // the 51 atoms, 0.4 apart, far coarser than the action gaps (~0.01). Warm-up and target
        // period are scaled from the paper's 5e7-step runs (20k and 8k steps) to 5e4-step
        // ones, and the learning rate is CleanRL's small-task one (`c51.py`), since 6.25e-5
        // barely moves the network in 1e4 updates. Still seed-sensitive: of two 5e4-step runs
        // on 12x11 against random, seed 1 ends at 76% wins, seed 2 at 0% (it only moves the
        // cursor, DQN's hoarding failure taken to its end).
        "rainbow" => json!({
            "v_min": -1.0,
            "v_max": 1.0,
            "learning_rate": 2.5e-4,
            "learning_starts": 5_000,
            "target_network_frequency": 2_000,
            "net_channels": [16, 32],
            "net_hidden": 128,
        }),
        _ => json!({}),
    };
    v.as_object().cloned().unwrap_or_default()
}

struct Args {
    positional: Vec<String>,
    flags: HashMap<String, String>,
    sets: Vec<(String, String)>,
}

fn parse() -> Args {
    let mut a = Args {
        positional: vec![],
        flags: HashMap::new(),
        sets: vec![],
    };
    let mut it = std::env::args().skip(1);
    while let Some(x) = it.next() {
        if let Some(k) = x.strip_prefix("--") {
            if k == "greedy" {
                a.flags.insert(k.into(), "true".into());
                continue;
            }
            let v = it.next().unwrap_or_else(|| panic!("--{k} needs a value"));
            if k == "set" {
                let (k, v) = v
                    .split_once('=')
                    .unwrap_or_else(|| panic!("--set wants key=value, got {v}"));
                a.sets.push((k.into(), v.into()));
            } else {
                a.flags.insert(k.into(), v);
            }
        } else {
            a.positional.push(x);
        }
    }
    a
}

impl Args {
    fn get<T: std::str::FromStr>(&self, k: &str, d: T) -> T {
        self.flags
            .get(k)
            .map_or(d, |v| v.parse().unwrap_or_else(|_| panic!("bad --{k} {v}")))
    }
}

fn env(map: &str, players: &[&str], n: usize) -> DirectVecEnv<LineWars> {
    DirectVecEnv::<LineWars>::new(players, json!({"map": map}), n)
        .unwrap_or_else(|e| panic!("linewars: {e}"))
}

/// Counts the values an agent picks (`eval` reports them as `action_counts`).
struct Counting<'a> {
    inner: &'a mut dyn Agent,
    counts: Vec<u64>,
}

impl Agent for Counting<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn reset(&mut self, row: usize, seed: u64) {
        self.inner.reset(row, seed);
    }
    fn act(&mut self, batch: &bot_host_policy::Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        self.inner.act(batch, rows, actions);
        let n = batch.spec.action.len();
        for &r in rows {
            for &v in &actions[r * n..(r + 1) * n] {
                let v = v.max(0) as usize;
                if self.counts.len() <= v {
                    self.counts.resize(v + 1, 0);
                }
                self.counts[v] += 1;
            }
        }
    }
}

struct Printer {
    t: Instant,
    every: f64,
}

impl TrainHooks for Printer {
    fn on_progress(&mut self, p: &Progress) {
        if self.t.elapsed().as_secs_f64() >= self.every || p.env_steps >= p.total_steps {
            eprintln!(
                "steps {:>9}/{} {:>7.0}s {:>6.0}/s updates {:>6} episodes {:>6} return {:+.3} win {:.3} cost {:.1}",
                p.env_steps,
                p.total_steps,
                p.wall_s,
                p.steps_per_s,
                p.updates,
                p.episodes,
                p.mean_return,
                p.win_rate,
                p.mean_cost
            );
            self.t = Instant::now();
        }
    }
    fn should_stop(&self) -> bool {
        false
    }
}

/// The process's peak resident memory (VmHWM), in MiB.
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
    let a = parse();
    tch::set_num_threads(a.get("threads", 1));
    let map: String = a.get("map", "12x11".to_owned());
    match a.positional.first().map(String::as_str) {
        Some("train") => {
            let name = a.positional.get(1).expect("train ALGO");
            let algo = bot_host_learners::find(&ALGORITHMS, name).unwrap_or_else(|e| panic!("{e}"));
            let mut hyper = if a.flags.contains_key("paper") {
                serde_json::Map::new()
            } else {
                preset(algo)
            };
            for (k, v) in &a.sets {
                hyper.insert(
                    k.clone(),
                    serde_json::from_str(v).unwrap_or(Value::String(v.clone())),
                );
            }
            let steps = a.get("steps", 1_000_000u64);
            let cfg = TrainConfig {
                steps,
                seed: a.get("seed", 1),
                hyper,
                checkpoint_every: a.get("checkpoint-every", steps / 4),
                eval_every: a.get("eval-every", (steps / 50).max(1)),
                resume: a.flags.contains_key("resume"),
                ..TrainConfig::default()
            };
            let (workers, envs) = (a.get("workers", 2usize), a.get("envs", 8usize));
            let opponent: String = a.get("opponent", "expert".to_owned());
            // `mix`: even workers play the expert, odd ones the random agent.
            let vecs: Vec<Box<dyn VecEnv + Send>> = (0..workers)
                .map(|w| match (opponent.as_str(), w % 2) {
                    ("random", _) | ("mix", 1) => {
                        let e = Box::new(env(&map, &["host", "host"], envs));
                        Box::new(Versus::new(e, Box::new(Random::new())).unwrap())
                            as Box<dyn VecEnv + Send>
                    }
                    (o, _) => Box::new(env(
                        &map,
                        &["host", if o == "mix" { "expert" } else { o }],
                        envs,
                    )),
                })
                .collect();
            let out: PathBuf = a.flags.get("out").expect("--out DIR").into();
            let s = train(
                algo,
                vecs,
                &cfg,
                &out,
                &mut Printer {
                    t: Instant::now(),
                    every: 10.0,
                },
            )
            .unwrap_or_else(|e| panic!("{e}"));
            let mut v = serde_json::to_value(&s).unwrap_or_default();
            v["peak_rss_mib"] = json!(peak_rss_mib());
            println!("{v}");
        }
        Some("eval") => {
            let path: PathBuf = a.positional.get(1).expect("eval PATH").into();
            let episodes = a.get("episodes", 200usize);
            let seed = a.get("seed", 12345u64);
            let opts = AgentOptions {
                greedy: a.flags.contains_key("greedy"),
                epsilon: a.flags.get("epsilon").and_then(|e| e.parse().ok()),
            };
            let opponent: String = a.get("opponent", "expert".to_owned());
            let t = Instant::now();
            let mut nobody = Random::new();
            let mut counting = Counting {
                inner: &mut nobody,
                counts: vec![],
            };
            let mut counts = vec![];
            let ev = if opponent == "random" {
                let mut e = env(&map, &["host", "host"], 16);
                let mut agent = load_agent_with(&path, e.spec(), tch::Device::Cpu, opts)
                    .unwrap_or_else(|e| panic!("{e}"));
                let mut random = Random::new();
                counting.inner = agent.as_mut();
                let r = evaluate_slots(&mut [&mut counting, &mut random], &mut e, episodes, seed);
                counts = std::mem::take(&mut counting.counts);
                r
            } else {
                let mut e = env(&map, &["host", &opponent], 16);
                let mut agent = load_agent_with(&path, e.spec(), tch::Device::Cpu, opts)
                    .unwrap_or_else(|e| panic!("{e}"));
                counting.inner = agent.as_mut();
                let r = evaluate(&mut counting, &mut e, episodes, seed);
                counts = std::mem::take(&mut counting.counts);
                r
            }
            .unwrap_or_else(|e| panic!("{e}"));
            let mut v = serde_json::to_value(&ev).unwrap_or_default();
            v["win_rate"] = json!(ev.win_rate());
            v["opponent"] = json!(opponent);
            v["action_counts"] = json!(counts);
            v["wall_s"] = json!(t.elapsed().as_secs_f64());
            println!("{v}");
        }
        Some("baseline") => {
            let episodes = a.get("episodes", 200usize);
            let seed = a.get("seed", 12345u64);
            let opponent: String = a.get("opponent", "expert".to_owned());
            let t = Instant::now();
            let ev = if opponent == "random" {
                let mut e = env(&map, &["host", "host"], 16);
                let (mut x, mut y) = (Random::new(), Random::new());
                evaluate_slots(&mut [&mut x, &mut y], &mut e, episodes, seed)
            } else {
                let mut e = env(&map, &["host", &opponent], 16);
                evaluate(&mut Random::new(), &mut e, episodes, seed)
            }
            .unwrap_or_else(|e| panic!("{e}"));
            let mut v = serde_json::to_value(&ev).unwrap_or_default();
            v["win_rate"] = json!(ev.win_rate());
            v["steps_per_s"] = json!(ev.steps as f64 / t.elapsed().as_secs_f64());
            println!("random vs {opponent}: {v}");
        }
        _ => eprintln!(
            "usage: linewars train ALGO --steps N --out DIR | eval PATH | baseline (see the file's docs)"
        ),
    }
}
