//! The learners on a real bridge: every algorithm trains on Deep Line Wars 12x11 against the
//! expert and its checkpoint plays; [`Versus`] lets a host agent be the opponent.

mod common;

use bot_host_learners::{ALGORITHMS, NoHooks, TrainConfig, Versus, evaluate, load_agent, train};
use bot_host_policy::{DirectVecEnv, Random, VecEnv};
use common::{small_net, tmp};
use linewars::LineWars;
use serde_json::json;

fn dlw(players: &[&str], n: usize) -> DirectVecEnv<LineWars> {
    DirectVecEnv::<LineWars>::new(players, json!({"map": "12x11"}), n).unwrap()
}

fn vs_random(n: usize) -> Box<dyn VecEnv + Send> {
    Box::new(Versus::new(Box::new(dlw(&["host", "host"], n)), Box::new(Random::new())).unwrap())
}

/// Protects the adapter end to end: each algorithm trains on the real bridge (with one worker
/// against the expert and one against a host-driven random opponent), and the checkpoint it
/// writes loads and plays whole games on the map.
#[test]
fn every_algorithm_trains_and_plays_on_deep_line_wars() {
    for algo in ALGORITHMS {
        let mut hyper = small_net();
        let extra = match algo.name() {
            "ppo" => json!({"num_steps": 16}),
            "dqn" | "rainbow" => json!({"learning_starts": 64, "batch_size": 16}),
            "impala" => json!({"unroll_length": 16}),
            _ => json!({}), // a2c
        };
        hyper.extend(extra.as_object().unwrap().clone());
        let cfg = TrainConfig {
            steps: 256,
            hyper,
            checkpoint_every: 0,
            eval_every: 0,
            ..TrainConfig::default()
        };
        let dir = tmp(&format!("dlw-{algo}"));
        let envs: Vec<Box<dyn VecEnv + Send>> =
            vec![Box::new(dlw(&["host", "expert"], 4)), vs_random(4)];
        let s =
            train(algo, envs, &cfg, &dir, &mut NoHooks).unwrap_or_else(|e| panic!("{algo}: {e}"));
        assert!(s.last.env_steps >= 256);
        let mut env = dlw(&["host", "expert"], 2);
        let mut agent = load_agent(&dir, env.spec(), tch::Device::Cpu).unwrap();
        let ev = evaluate(agent.as_mut(), &mut env, 2, 1).unwrap();
        assert_eq!(ev.episodes, 2);
        assert_eq!(ev.wins + ev.losses + ev.draws, 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// Protects `Versus`: the learner sees one row per env with its own spec shape, the opponent's
/// slot is marked as driven elsewhere, and the outcomes counted are the learner's.
#[test]
fn versus_shows_the_learner_only_its_own_rows() {
    let mut v = vs_random(3);
    assert_eq!(v.rows(), 3);
    assert_eq!(v.spec().host_slots(), 1);
    let plain = dlw(&["host", "expert"], 1);
    assert_eq!(
        bot_host_nn::checkpoint::SpecFingerprint::of(v.spec()),
        bot_host_nn::checkpoint::SpecFingerprint::of(plain.spec())
    );
    let mut random = Random::new();
    let ev = evaluate(&mut random, v.as_mut(), 6, 4).unwrap();
    assert_eq!(ev.episodes, 6);
    assert_eq!(ev.wins + ev.losses + ev.draws, 6);
    assert!(ev.mean_len() > 10.0, "whole games were played");
}
