//! Crate-internal tests: what a learner holds in memory and what `load_agent` rebuilds from its
//! checkpoint must act the same; every learner bootstraps across time limits.

#[path = "../tests/common/mod.rs"]
mod corridor;
#[path = "../tests/common/treadmill.rs"]
mod treadmill;

use bot_host_nn::checkpoint::SpecFingerprint;
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_policy::VecEnv;
use bot_host_policy::random::sample_legal;
use bot_host_sdk::Rng;
use serde_json::json;
use tch::Device;

use crate::algorithm::{ALGORITHMS, Algorithm, Setup};
use crate::run::{Ctx, Learner, Progress, save_checkpoint};
use crate::stats::EpisodeStats;
use crate::{AgentOptions, LearnError, load_agent_with};

/// `algo`'s learner on the CPU, without an expert.
fn build(
    algo: &dyn Algorithm,
    envs: Vec<Box<dyn VecEnv + Send>>,
    spec: &bot_host_sdk::EnvSpec,
    hyper: &serde_json::Map<String, serde_json::Value>,
    seed: u64,
) -> Result<Box<dyn Learner>, LearnError> {
    algo.build(Setup {
        envs,
        spec,
        hyper,
        seed,
        device: Device::Cpu,
        expert: None,
    })
}

/// Protects the checkpoint round trip of every algorithm: after some training, the agent
/// loaded from the saved file takes exactly the greedy actions of the learner's own network,
/// on many states with different masks.
#[test]
fn loaded_agents_act_like_the_learner_that_saved_them() {
    for algo in ALGORITHMS {
        let mut hyper = corridor::small_net();
        let extra = match algo.name() {
            "dqn" | "rainbow" => {
                json!({"learning_starts": 32, "batch_size": 8, "buffer_size": 256})
            }
            "ppo" => json!({"num_steps": 8}),
            "impala" => json!({"unroll_length": 8}),
            _ => json!({}), // a2c
        };
        hyper.extend(extra.as_object().unwrap().clone());
        let env = corridor::corridors(1, 4, false);
        let spec = env[0].spec().clone();
        let mut learner = build(algo, env, &spec, &hyper, 1).unwrap();
        let mut ctx = Ctx {
            env_steps: 0,
            updates: 0,
            total_steps: 10_000,
            stats: EpisodeStats::default(),
            rng: Rng::seed(1),
            device: Device::Cpu,
        };
        while ctx.updates < 5 {
            learner.iterate(&mut ctx).unwrap();
        }
        let dir = corridor::tmp(&format!("roundtrip-{algo}"));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.safetensors");
        save_checkpoint(
            &path,
            algo.name(),
            &SpecFingerprint::of(&spec),
            &*learner,
            &ctx,
            &Progress::default(),
            1,
        )
        .unwrap();
        let mut agent = load_agent_with(
            &path,
            &spec,
            Device::Cpu,
            AgentOptions {
                greedy: true,
                epsilon: Some(0.0),
            },
        )
        .unwrap();

        let mut probe = corridor::corridor(8, false);
        probe.reset(3).unwrap();
        let mut rng = Rng::seed(9);
        let rows: Vec<usize> = (0..8).collect();
        for _ in 0..10 {
            let mut obs = ObsRows::new(ObsDims::new(&spec));
            obs.push_batch(&probe.batch(), 8);
            let want = learner.greedy(&obs, Device::Cpu);
            let mut got = vec![-1i32; 8];
            agent.act(&probe.batch(), &rows, &mut got);
            assert_eq!(got, want, "{algo}: loaded agent and learner disagree");
            let mut a = vec![0i32; 8];
            for r in 0..8 {
                sample_legal(&[3], probe.batch().mask_row(r), &mut rng, &mut a[r..r + 1]);
            }
            probe.step(&a).unwrap();
        }
        learner.finish();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// The value each algorithm learns for the treadmill's one state after `steps` env steps.
fn treadmill_value(algo: &dyn Algorithm, terminal: bool, steps: u64) -> f32 {
    let mut hyper = corridor::small_net();
    let extra = match algo.name() {
        "ppo" => json!({"gamma": 0.8, "num_steps": 8, "learning_rate": 2.5e-3}),
        "a2c" => json!({"gamma": 0.8, "learning_rate": 3e-3}),
        "impala" => json!({"discounting": 0.8, "unroll_length": 8, "batch_size": 4,
                               "learning_rate": 2e-3}),
        "dqn" => json!({"gamma": 0.8, "learning_starts": 64, "buffer_size": 2000,
                            "target_network_frequency": 50, "train_frequency": 1.0,
                            "learning_rate": 1e-3, "batch_size": 32}),
        "rainbow" => json!({"gamma": 0.8, "n_step": 2, "learning_starts": 64,
                                "buffer_size": 2000, "target_network_frequency": 50,
                                "train_frequency": 2.0, "learning_rate": 2e-3, "batch_size": 32,
                                "atoms": 21, "v_min": 0.0, "v_max": 8.0}),
        other => panic!("no treadmill settings for {other}"),
    };
    hyper.extend(extra.as_object().unwrap().clone());
    let envs = treadmill::treadmills(1, 4, terminal);
    let spec = envs[0].spec().clone();
    let mut learner = build(algo, envs, &spec, &hyper, 3).unwrap();
    let mut ctx = Ctx {
        env_steps: 0,
        updates: 0,
        total_steps: steps,
        stats: EpisodeStats::default(),
        rng: Rng::seed(2),
        device: Device::Cpu,
    };
    while ctx.env_steps < steps {
        learner.iterate(&mut ctx).unwrap();
    }
    let mut probe = treadmill::treadmills(1, 1, terminal).remove(0);
    probe.reset(1).unwrap();
    let mut obs = ObsRows::new(ObsDims::new(&spec));
    obs.push_batch(&probe.batch(), 1);
    let v = learner.value(&obs, Device::Cpu)[0];
    learner.finish();
    v
}

/// Protects bootstrapping across time limits (Pardo et al. 2018) in every learner: on the
/// treadmill (reward 1 every step, episodes cut after 3 steps, an observation that never
/// changes) with gamma 0.8 (3 000 env steps, IMPALA 12 000), a cut reported as truncated must leave the learned value near
/// `1 / (1 - 0.8) = 5`, while the same cut reported as terminated gives about 1.75 (the mean
/// of `(1 - 0.8^k) / 0.2` over k = 1..3, what the on-policy returns estimate) to 2.14 (the
/// fixed point of one-step Q targets over the three steps, `Q = (2 (1 + 0.8 Q) + 1) / 3`),
/// plus the max-over-actions bias of the Q learners. Treating truncation as an end, as these
/// learners did before, learns the second value for both.
#[test]
fn learners_bootstrap_across_truncation_but_not_termination() {
    for algo in ALGORITHMS {
        let t = std::time::Instant::now();
        // IMPALA's actors run ahead of its learner by a number of unrolls that depends on
        // thread timing; more steps let its value settle however busy the machine is.
        let steps = if algo.name() == "impala" {
            12_000
        } else {
            3_000
        };
        let truncated = treadmill_value(algo, false, steps);
        let terminated = treadmill_value(algo, true, steps);
        eprintln!(
            "{algo}: value {truncated:.2} when cut by truncation, {terminated:.2} by termination \
             ({:.1}s)",
            t.elapsed().as_secs_f64()
        );
        assert!(
            (3.8..=6.2).contains(&truncated),
            "{algo}: truncated value {truncated}"
        );
        assert!(
            (1.2..=3.0).contains(&terminated),
            "{algo}: terminated value {terminated}"
        );
    }
}

/// Protects `Versus`' share of the final observations: of a two-runner treadmill's
/// truncations it forwards the learner's rows only, numbered as the learner's rows.
#[test]
fn versus_forwards_only_the_learners_final_observations() {
    let env = bot_host_policy::DirectVecEnv::<treadmill::Treadmill>::new(
        &["host", "host"],
        json!({"limit": 2}),
        3,
    )
    .unwrap();
    let mut v =
        crate::Versus::new(Box::new(env), Box::new(bot_host_policy::Random::new())).unwrap();
    v.reset(1).unwrap();
    v.step(&[0; 3]).unwrap();
    assert!(v.finals().is_none(), "nothing was cut yet");
    v.step(&[1; 3]).unwrap();
    let f = v.finals().expect("every game was cut after 2 steps");
    assert_eq!(f.rows, [0, 1, 2]);
    assert_eq!(f.batch.vector, [0.5; 3]);
    assert_eq!(v.done(1), (false, true));
}
