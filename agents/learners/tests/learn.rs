//! Each algorithm learns the corridor (which random play fails) within a CI-sized budget, and
//! never picks a masked action on the way (the corridor refuses one, failing the run).

mod common;

use bot_host_learners::a2c::A2C;
use bot_host_learners::dqn::DQN;
use bot_host_learners::impala::IMPALA;
use bot_host_learners::ppo::PPO;
use bot_host_learners::rainbow::RAINBOW;
use bot_host_learners::{Algorithm, NoHooks, TrainConfig, evaluate, load_agent, train};
use bot_host_policy::{Random, VecEnv};
use common::{corridor, corridors, small_net, tmp};
use serde_json::json;

fn learns(algo: &dyn Algorithm, steps: u64, extra: serde_json::Value, per_cell: bool) {
    let mut hyper = small_net();
    hyper.extend(extra.as_object().unwrap().clone());
    let cfg = TrainConfig {
        steps,
        seed: 7,
        hyper,
        checkpoint_every: 0,
        eval_every: steps / 4,
        ..TrainConfig::default()
    };
    let dir = tmp(&format!("learn-{algo}-{per_cell}"));
    let t = std::time::Instant::now();
    let s = train(algo, corridors(2, 4, per_cell), &cfg, &dir, &mut NoHooks).unwrap();
    let mut env = corridor(8, per_cell);
    let mut agent = load_agent(&dir, env.spec(), tch::Device::Cpu).unwrap();
    let trained = evaluate(agent.as_mut(), &mut env, 64, 99).unwrap();
    let random = evaluate(&mut Random::new(), &mut env, 64, 99).unwrap();
    eprintln!(
        "{algo}: {} steps in {:.1}s, training win rate {:.2}, eval {:.2}, random {:.2}",
        s.last.env_steps,
        t.elapsed().as_secs_f64(),
        s.last.win_rate,
        trained.win_rate(),
        random.win_rate()
    );
    assert!(
        random.win_rate() < 0.35,
        "the task must be hard for random play"
    );
    assert!(
        trained.win_rate() >= 0.9,
        "{algo} wins only {:.2}",
        trained.win_rate()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ppo_learns_the_corridor() {
    learns(
        &PPO,
        4000,
        json!({"num_steps": 16, "learning_rate": 2.5e-3}),
        false,
    );
}

#[test]
fn ppo_learns_the_corridor_with_per_cell_actions() {
    learns(
        &PPO,
        4000,
        json!({"num_steps": 16, "learning_rate": 2.5e-3}),
        true,
    );
}

#[test]
fn a2c_learns_the_corridor() {
    learns(&A2C, 6000, json!({"learning_rate": 3e-3}), false);
}

#[test]
fn dqn_learns_the_corridor() {
    let h = json!({"learning_starts": 500, "buffer_size": 5000, "target_network_frequency": 200,
                   "exploration_fraction": 0.5, "train_frequency": 1.0, "learning_rate": 1e-3});
    learns(&DQN, 5000, h, false);
}

#[test]
fn rainbow_learns_the_corridor() {
    let h = json!({"learning_starts": 500, "buffer_size": 5000, "target_network_frequency": 200,
                   "train_frequency": 1.0, "learning_rate": 1e-3, "atoms": 11, "v_min": -1.0, "v_max": 1.0});
    learns(&RAINBOW, 5000, h, false);
}

#[test]
fn impala_learns_the_corridor() {
    let h = json!({"unroll_length": 16, "learning_rate": 2e-3, "entropy_cost": 0.01});
    learns(&IMPALA, 8000, h, false);
}
