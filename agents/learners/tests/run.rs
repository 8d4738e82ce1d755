//! The training run's contract: what lands in the out folder, resume, a clean stop, refusals
//! (existing runs, unknown hyperparameters and algorithms, damaged or foreign checkpoints),
//! masked actions never taken, determinism, and checkpoints that act the same after loading.

mod common;

use std::cell::Cell;
use std::path::Path;

use bot_host_learners::a2c::A2C;
use bot_host_learners::dqn::DQN;
use bot_host_learners::ppo::PPO;
use bot_host_learners::{
    ALGORITHMS, Algorithm, LearnError, NoHooks, Progress, TrainConfig, TrainHooks, evaluate, find,
    load_agent, train,
};
use bot_host_nn::checkpoint::Checkpoint;
use bot_host_policy::{Agent, VecEnv};
use common::{corridor, corridors, small_net, tmp};
use serde_json::json;

/// libtorch's RNG (weight initialisation, noise) is process-wide: runs in parallel test
/// threads would draw from it in turn and break the determinism test, so tests here run one
/// at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn cfg(steps: u64) -> TrainConfig {
    TrainConfig {
        steps,
        seed: 3,
        hyper: small_net(),
        checkpoint_every: 0,
        eval_every: 0,
        ..TrainConfig::default()
    }
}

fn short(algo: &dyn Algorithm) -> serde_json::Value {
    match algo.name() {
        "ppo" => json!({"num_steps": 8}),
        "dqn" | "rainbow" => {
            json!({"learning_starts": 64, "buffer_size": 500, "batch_size": 16})
        }
        "impala" => json!({"unroll_length": 8}),
        _ => json!({}), // a2c
    }
}

fn cfg_for(algo: &dyn Algorithm, steps: u64) -> TrainConfig {
    let mut c = cfg(steps);
    c.hyper.extend(short(algo).as_object().unwrap().clone());
    c
}

/// Protects the folder layout the CLI documents: periodic checkpoints, final.safetensors,
/// metrics.csv with the required columns, curves.svg drawn from the last of its rows,
/// summary.json with the algorithm and its hyperparameters.
#[test]
fn a_run_writes_checkpoints_metrics_and_summary() {
    let _serial = serial();
    let dir = tmp("layout");
    let mut c = cfg_for(&PPO, 512);
    c.checkpoint_every = 128;
    c.eval_every = 128;
    let s = train(&PPO, corridors(2, 2, false), &c, &dir, &mut NoHooks).unwrap();
    assert_eq!(s.last.env_steps, 512);
    for step in [128, 256, 384, 512] {
        assert!(
            dir.join(format!("checkpoint-{step}.safetensors")).is_file(),
            "checkpoint-{step}"
        );
    }
    assert!(dir.join("final.safetensors").is_file());
    let csv = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    for col in [
        "env_steps",
        "wall_s",
        "mean_return",
        "win_rate",
        "mean_cost",
        "cumulative_cost",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "column {col} in {header}"
        );
    }
    let steps: Vec<u64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(steps, vec![128, 256, 384, 512]);
    let curves = std::fs::read_to_string(dir.join("curves.svg")).unwrap();
    assert_eq!(curves, bot_host_plots::training_curves(&csv).unwrap());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["algorithm"], "ppo");
    assert_eq!(summary["env_steps"], 512);
    assert_eq!(summary["hyperparameters"]["num_steps"], 8);
    assert!(
        summary["cumulative_cost"].as_f64().unwrap() > 0.0,
        "moving left costs"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Protects "resume starts from the last good checkpoint": a damaged newest checkpoint (a
/// flipped byte, a truncation) is skipped with its error, the one before it is resumed, and
/// what a killed write left behind (a temporary file) is cleared at the next start.
#[test]
fn resume_skips_a_damaged_newest_checkpoint() {
    let _serial = serial();
    let dir = tmp("resume-damaged");
    let mut c = cfg_for(&DQN, 384);
    c.checkpoint_every = 128;
    train(&DQN, corridors(1, 4, false), &c, &dir, &mut NoHooks).unwrap();
    let ckpts = bot_host_learners::checkpoints(&dir);
    let steps: Vec<u64> = ckpts.iter().map(|(n, _)| *n).collect();
    assert_eq!(steps, vec![128, 256, 384]);
    let newest = &ckpts[2].1;
    let mut bytes = std::fs::read(newest).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x40;
    std::fs::write(newest, &bytes).unwrap();
    std::fs::write(dir.join(".metrics.csv.tmp-99999"), "half a row").unwrap();
    let (from, damaged) = bot_host_learners::resume_point(&dir);
    assert_eq!(from.map(|c| c.meta.env_steps), Some(256));
    assert_eq!(damaged.len(), 1);
    let e = damaged[0].to_string();
    assert!(
        e.contains("checkpoint-384") && e.contains("checksum"),
        "{e}"
    );
    let more = TrainConfig {
        steps: 512,
        resume: true,
        ..c
    };
    let s = train(&DQN, corridors(1, 4, false), &more, &dir, &mut NoHooks).unwrap();
    assert_eq!(s.resumed_from, Some(256));
    assert_eq!(s.last.env_steps, 512);
    assert!(!dir.join(".metrics.csv.tmp-99999").exists());
    Checkpoint::load(&dir.join("checkpoint-384.safetensors"))
        .expect("the redone part rewrote the damaged checkpoint");
}

/// Protects resume: a second run into the same folder is refused unless resuming; resuming
/// continues from the newest checkpoint's step and counters, and keeps metrics.csv in order.
#[test]
fn resume_continues_from_the_newest_checkpoint() {
    let _serial = serial();
    let dir = tmp("resume");
    let mut c = cfg_for(&DQN, 256);
    c.checkpoint_every = 128;
    c.eval_every = 64;
    let first = train(&DQN, corridors(1, 4, false), &c, &dir, &mut NoHooks).unwrap();
    let again = train(&DQN, corridors(1, 4, false), &c, &dir, &mut NoHooks).unwrap_err();
    assert!(
        again.to_string().contains("already holds a training run"),
        "{again}"
    );
    let wrong = TrainConfig {
        resume: true,
        ..c.clone()
    };
    let e = train(&PPO, corridors(1, 4, false), &wrong, &dir, &mut NoHooks).unwrap_err();
    assert!(e.to_string().contains("not ppo"), "{e}");
    let more = TrainConfig {
        steps: 512,
        resume: true,
        ..c
    };
    let s = train(
        &DQN,
        corridors(1, 4, false),
        &more.clone(),
        &dir,
        &mut NoHooks,
    )
    .unwrap();
    assert_eq!(s.resumed_from, Some(256));
    assert_eq!(s.last.env_steps, 512);
    assert!(s.last.episodes > first.last.episodes && s.last.updates > first.last.updates);
    assert!(s.last.wall_s >= first.last.wall_s);
    let csv = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let steps: Vec<u64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(steps, (1..=8).map(|k| k * 64).collect::<Vec<_>>());
    // Resuming a run that is done says so, and adds nothing to metrics.csv.
    let done = train(&DQN, corridors(1, 4, false), &more, &dir, &mut NoHooks).unwrap_err();
    assert!(
        done.to_string().contains(
            "already trained for 512 env steps, and --steps asks for 512: nothing left to do"
        ),
        "{done}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("metrics.csv")).unwrap(),
        csv
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

struct StopAfter {
    checks: Cell<u32>,
    limit: u32,
}

impl TrainHooks for StopAfter {
    fn on_progress(&mut self, _: &Progress) {}
    fn should_stop(&self) -> bool {
        self.checks.set(self.checks.get() + 1);
        self.checks.get() > self.limit
    }
}

/// Protects the Ctrl-C path: a stop request saves a checkpoint and final.safetensors and
/// writes a summary marked interrupted, from which the run resumes.
#[test]
fn a_stop_request_saves_before_returning() {
    let _serial = serial();
    let dir = tmp("stop");
    let c = cfg_for(&A2C, 100_000);
    let s = train(
        &A2C,
        corridors(1, 4, false),
        &c,
        &dir,
        &mut StopAfter {
            checks: Cell::new(0),
            limit: 3,
        },
    )
    .unwrap();
    assert!(s.interrupted);
    assert_eq!(s.last.env_steps, 3 * 5 * 4);
    assert!(dir.join("checkpoint-60.safetensors").is_file());
    assert!(dir.join("final.safetensors").is_file());
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains("\"interrupted\": true"));
    let resumed = train(
        &A2C,
        corridors(1, 4, false),
        &TrainConfig {
            steps: 80,
            resume: true,
            ..c
        },
        &dir,
        &mut NoHooks,
    )
    .unwrap();
    assert_eq!(resumed.resumed_from, Some(60));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Protects the refusals of bad configuration: unknown or ill-typed hyperparameters are named
/// with the valid keys, unknown algorithm names list the valid ones.
#[test]
fn bad_hyperparameters_and_algorithm_names_are_refused_by_name() {
    let _serial = serial();
    let dir = tmp("hyper");
    let mut c = cfg(64);
    c.hyper.insert("learnin_rate".into(), json!(0.1));
    let e = train(&PPO, corridors(1, 2, false), &c, &dir, &mut NoHooks)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown hyperparameter `learnin_rate`") && e.contains("learning_rate"),
        "{e}"
    );
    let mut c = cfg(64);
    c.hyper.insert("num_steps".into(), json!("many"));
    let e = train(&PPO, corridors(1, 2, false), &c, &dir, &mut NoHooks)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`num_steps`"), "{e}");
    let e = find(&ALGORITHMS, "sac").unwrap_err().to_string();
    assert!(
        e.contains("`sac`") && e.contains("ppo, a2c, dqn, rainbow, impala"),
        "{e}"
    );
    for a in ALGORITHMS {
        let named = find(&ALGORITHMS, &a.name().to_uppercase()).unwrap();
        assert_eq!(named.name(), a.name());
        assert!(a.default_hyper().get("net_hidden").is_some());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn copy_with(src: &Path, dst: &Path, f: impl Fn(&mut Vec<u8>)) {
    let mut b = std::fs::read(src).unwrap();
    f(&mut b);
    std::fs::write(dst, b).unwrap();
}

/// Protects `load_agent`'s refusals: truncated, bit-flipped and foreign files name the file;
/// a checkpoint for another spec names both specs; a folder without checkpoints says so.
#[test]
fn damaged_and_foreign_checkpoints_are_refused() {
    let _serial = serial();
    let dir = tmp("damaged");
    train(
        &PPO,
        corridors(1, 2, false),
        &cfg_for(&PPO, 64),
        &dir.join("run"),
        &mut NoHooks,
    )
    .unwrap();
    let good = dir.join("run/final.safetensors");
    let spec = corridor(1, false).spec().clone();
    let err = |p: &Path| match load_agent(p, &spec, tch::Device::Cpu) {
        Ok(_) => panic!("{} was accepted", p.display()),
        Err(e) => e.to_string(),
    };
    let len = std::fs::metadata(&good).unwrap().len() as usize;
    for (name, cut) in [
        ("empty", 0),
        ("short", 6),
        ("header", 100),
        ("data", len - 3),
    ] {
        let p = dir.join(format!("{name}.safetensors"));
        copy_with(&good, &p, |b| b.truncate(cut));
        let e = err(&p);
        assert!(e.contains(&p.display().to_string()), "{e}");
    }
    let p = dir.join("flipped.safetensors");
    copy_with(&good, &p, |b| {
        let n = b.len();
        b[n - 5] ^= 0x40;
    });
    assert!(err(&p).contains("checksum"));
    let other = DirectVecEnvLen::spec(9);
    match load_agent(&good, &other, tch::Device::Cpu) {
        Ok(_) => panic!("a checkpoint for length 7 loaded for length 9"),
        Err(e @ LearnError::SpecMismatch { .. }) => {
            let e = e.to_string();
            assert!(e.contains("1x1x7") && e.contains("1x1x9"), "{e}");
        }
        Err(e) => panic!("wrong error {e}"),
    }
    std::fs::create_dir_all(dir.join("empty-run")).unwrap();
    assert!(err(&dir.join("empty-run")).contains("neither final.safetensors"));
    assert!(err(&dir.join("missing")).contains("no such checkpoint"));
    std::fs::remove_dir_all(&dir).unwrap();
}

struct DirectVecEnvLen;

impl DirectVecEnvLen {
    fn spec(len: usize) -> bot_host_sdk::EnvSpec {
        let e = bot_host_policy::DirectVecEnv::<common::Corridor>::new(
            &["host"],
            json!({"length": len}),
            1,
        )
        .unwrap();
        e.spec().clone()
    }
}

/// Protects masking during training for every algorithm, with a GridNet action where most
/// values of most cells are masked: the corridor fails the run if one is ever chosen.
#[test]
fn no_algorithm_ever_takes_a_masked_action() {
    let _serial = serial();
    for algo in ALGORITHMS {
        let dir = tmp(&format!("masked-{algo}"));
        let s = train(
            algo,
            corridors(2, 2, true),
            &cfg_for(algo, 400),
            &dir,
            &mut NoHooks,
        )
        .unwrap_or_else(|e| panic!("{algo}: {e}"));
        assert!(s.last.env_steps >= 400);
        let mut env = corridor(4, true);
        let mut agent = load_agent(&dir, env.spec(), tch::Device::Cpu).unwrap();
        evaluate(agent.as_mut(), &mut env, 16, 1).unwrap_or_else(|e| panic!("{algo} agent: {e}"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

fn actions_of(agent: &mut dyn Agent, seed: u64) -> Vec<i32> {
    let mut env = corridor(6, false);
    env.reset(seed).unwrap();
    let rows: Vec<usize> = (0..6).collect();
    rows.iter().for_each(|&r| agent.reset(r, seed + r as u64));
    let mut all = Vec::new();
    let mut a = vec![0i32; 6];
    for _ in 0..20 {
        agent.act(&env.batch(), &rows, &mut a);
        all.extend_from_slice(&a);
        env.step(&a).unwrap();
    }
    all
}

/// Protects determinism and the checkpoint round trip: two runs with one seed save identical
/// weights; a checkpoint re-saved from what was loaded, and the folder itself, give agents
/// that act identically, including their seeded sampling.
#[test]
fn same_seed_same_weights_and_reloaded_agents_act_identically() {
    let _serial = serial();
    let dir = tmp("determinism");
    // IMPALA's actors run asynchronously by design, so it is left out.
    for algo in ALGORITHMS.into_iter().filter(|a| a.name() != "impala") {
        let (a, b) = (dir.join(format!("{algo}-a")), dir.join(format!("{algo}-b")));
        for d in [&a, &b] {
            let c = cfg_for(algo, 256);
            train(algo, corridors(2, 2, false), &c, d, &mut NoHooks).unwrap();
        }
        let (ca, cb) = (
            Checkpoint::load(&a.join("final.safetensors")).unwrap(),
            Checkpoint::load(&b.join("final.safetensors")).unwrap(),
        );
        assert!(ca.meta.updates > 0, "{algo} made no update");
        assert_eq!(ca.tensors.len(), cb.tensors.len());
        for (k, t) in &ca.tensors {
            assert!(
                t.equal(&cb.tensors[k]),
                "{algo}: tensor {k} differs between same-seed runs"
            );
        }
    }
    let a = dir.join("ppo-a");
    let ca = Checkpoint::load(&a.join("final.safetensors")).unwrap();
    let copy = dir.join("copy.safetensors");
    let named: Vec<(String, tch::Tensor)> = ca
        .tensors
        .iter()
        .map(|(k, t)| (k.clone(), t.shallow_clone()))
        .collect();
    Checkpoint::save(&copy, &ca.meta, &named).unwrap();
    let spec = corridor(1, false).spec().clone();
    let mut from_dir = load_agent(&a, &spec, tch::Device::Cpu).unwrap();
    let mut from_copy = load_agent(&copy, &spec, tch::Device::Cpu).unwrap();
    assert_eq!(
        actions_of(from_dir.as_mut(), 5),
        actions_of(from_copy.as_mut(), 5)
    );
    assert_eq!(
        actions_of(from_dir.as_mut(), 5),
        actions_of(from_dir.as_mut(), 5)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
