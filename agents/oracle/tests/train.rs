//! S-ORACLE through its public API: a training run (scheme 1 and scheme 2) into a run folder,
//! then play from the folder with `load_agent`.

mod common;

use bot_host_learners::{LearnError, NoHooks, TrainConfig, TrainSummary, evaluate};
use bot_host_oracle::{Scheme, load_agent, train, train_scheme2};
use bot_host_policy::{Agent, Batch, Random};
use serde_json::json;
use tch::Device;

fn config(steps: u64, extra: serde_json::Value) -> TrainConfig {
    let mut hyper = common::small();
    hyper.extend(extra.as_object().unwrap().clone());
    TrainConfig {
        steps,
        seed: 1,
        device: Device::Cpu,
        hyper,
        checkpoint_every: 0,
        eval_every: steps / 4,
        resume: false,
    }
}

/// A scheme-1 run on `envs` corridors (7 cells) into `dir`.
fn train_corridors(
    envs: usize,
    cfg: &TrainConfig,
    dir: &std::path::Path,
) -> Result<TrainSummary, LearnError> {
    train(
        common::corridors(1, envs, 7),
        cfg,
        Scheme::Concurrent,
        dir,
        &mut NoHooks,
    )
}

/// An expert for scheme 2: always steps right (the corridor's best play).
struct Right;

impl Agent for Right {
    fn name(&self) -> &str {
        "right"
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        let a = batch.spec.action.len();
        for &r in rows {
            actions[r * a] = 1;
        }
    }
}

/// Protects the whole algorithm end to end: after a short scheme-1 run on the corridor, the
/// ensemble played from the run folder wins clearly more often than uniformly random legal
/// play, and never picks a masked action (the corridor panics on one).
/// Heavy for a debug build: run with `cargo test --release -p bot-host-oracle -- --ignored`.
/// `ORACLE_TEST_HYPER='{"key": value}'` adds hyperparameter overrides (for experiments).
/// Seeds 1, 2 and 3 reach the optimal 6-step walk; seed 4 does not yet (see the report).
#[test]
#[ignore = "trains for about a minute in release; run in --release with --ignored"]
fn trained_oracle_beats_random_on_the_corridor() {
    let dir = common::tmp("beats-random");
    let extra = std::env::var("ORACLE_TEST_HYPER").unwrap_or_else(|_| "{}".into());
    let cfg = config(8000, serde_json::from_str(&extra).unwrap());
    let s = train_corridors(8, &cfg, &dir).unwrap();
    assert_eq!(s.algorithm, "oracle");
    let spec = common::spec(7, 12);
    let mut agent = load_agent(&dir, &spec, Device::Cpu).unwrap();
    let mut env = common::corridor(8, 7, 12, false);
    let got = evaluate(agent.as_mut(), &mut env, 20, 3).unwrap();
    let mut env = common::corridor(8, 7, 12, false);
    let random = evaluate(&mut Random::new(), &mut env, 20, 3).unwrap();
    eprintln!("oracle {got:?}\nrandom {random:?}");
    assert!(
        got.win_rate() >= random.win_rate() + 0.3,
        "oracle {got:?} vs random {random:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Protects scheme 2's phases and the run folder: expert traces first, then offline rounds in
/// the model, then live steps; the run writes final.safetensors, metrics.csv with the oracle
/// diagnostics (the last row in the live phase) and summary.json, and its agent plays.
#[test]
fn scheme2_runs_its_phases_and_writes_the_run_folder() {
    let dir = common::tmp("scheme2");
    let cfg = config(
        400,
        json!({"expert_steps": 240, "offline_updates": 3, "learning_starts": 100}),
    );
    let s = train_scheme2(
        common::corridors(1, 4, 7),
        &cfg,
        Box::new(Right),
        &dir,
        &mut NoHooks,
    )
    .unwrap();
    assert!(s.last.env_steps >= 400 && s.last.updates >= 3, "{s:?}");
    let csv = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in ["wm_loss", "kl", "loss_ppo", "vote_agreement", "phase"] {
        assert!(header.contains(&col), "metrics.csv lacks {col}: {header:?}");
    }
    let phase = header.iter().position(|c| *c == "phase").unwrap();
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    assert_eq!(last[phase].parse::<f64>().unwrap(), 2.0, "{csv}");
    assert!(dir.join("final.safetensors").is_file() && dir.join("summary.json").is_file());
    let spec = common::spec(7, 12);
    let mut agent = load_agent(&dir, &spec, Device::Cpu).unwrap();
    let mut env = common::corridor(4, 7, 12, false);
    let e = evaluate(agent.as_mut(), &mut env, 4, 1).unwrap();
    assert_eq!(e.episodes, 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Protects the input checks: an unknown or out-of-range hyperparameter and scheme 2's
/// missing traces are refused before anything is written, naming the key.
#[test]
fn bad_hyperparameters_are_refused_by_name() {
    let dir = common::tmp("bad-hyper");
    let cfg = config(100, json!({"latent_leap": 30}));
    let e = train_corridors(2, &cfg, &dir).unwrap_err().to_string();
    assert!(
        e.contains("latent_leap") && e.contains("latent_leaps"),
        "{e}"
    );
    let cfg = config(100, json!({"rho": 1.5}));
    let e = train_corridors(2, &cfg, &dir).unwrap_err().to_string();
    assert!(e.contains("rho"), "{e}");
    assert!(!dir.join("final.safetensors").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Protects resume: a run continued from its checkpoint restores every tensor it saved (world
/// model, SWA copy, the five members with their targets, behaviour copy and optimisers) and
/// goes on to the new step count.
#[test]
fn a_run_resumes_from_its_checkpoint() {
    let dir = common::tmp("resume");
    let cfg = config(240, json!({"learning_starts": 100}));
    let first = train_corridors(4, &cfg, &dir).unwrap();
    let mut more = config(400, json!({"learning_starts": 100}));
    more.resume = true;
    let s = train_corridors(4, &more, &dir).unwrap();
    assert_eq!(s.resumed_from, Some(first.last.env_steps));
    assert!(s.last.env_steps >= 400 && s.last.updates > first.last.updates);
    std::fs::remove_dir_all(&dir).unwrap();
}
