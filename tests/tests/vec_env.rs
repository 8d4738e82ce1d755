//! A plugin pool through the C ABI as the one vector env (`PoolEnv` over the host's `Pool`):
//! auto-reset on the episode's last step, one row per host slot, outcomes and episode rows
//! reported on the step an episode ends, the observation each truncated episode ended on kept
//! aside, and the same trajectories as the bridge's own auto-reset.

use bot_host::plugin::{Plugin, Pool};
use bot_host_policy::{EpisodeCounter, Episodes, PlanesRef, PoolEnv, RowOutcome, VecEnv};
use bot_host_sdk::RawPool;
use bot_host_sdk::rng::mix_seed;
use bot_host_tests::plugin;

type PoolVecEnv = PoolEnv<Pool>;

/// `players` of plugin `p` with `options`, `n` envs, as a vector env.
fn pool_env(
    p: &std::sync::Arc<Plugin>,
    players: &[&str],
    options: &serde_json::Value,
    n: usize,
) -> PoolVecEnv {
    let config = serde_json::json!({"players": players, "auto_reset": false, "options": options});
    PoolEnv::over(Pool::create(p, &config, n).unwrap())
}

/// A uniformly drawn legal action for every row of `env` (one action component each).
fn legal_random(env: &PoolVecEnv, rng: &mut bot_host_sdk::Rng, actions: &mut [i32]) {
    let nvec = &env.spec().action.nvec;
    for (row, a) in actions.chunks_mut(nvec.len()).enumerate() {
        bot_host_policy::random::sample_legal(nvec, env.batch().mask_row(row), rng, a);
    }
}

#[test]
fn episodes_auto_reset_and_report_their_outcome_once() {
    let p = Plugin::load(&plugin("testkit-faulty")).unwrap();
    let mut env = pool_env(&p, &["host"], &serde_json::json!({}), 3);
    assert_eq!(env.rows(), 3);
    env.reset(5).unwrap();
    let actions = vec![1; 3];
    for step in 1..=25 {
        env.step(&actions).unwrap();
        let ends = step % 10 == 0;
        for row in 0..3 {
            assert_eq!(env.done(row), (false, ends), "step {step}");
            let want = if ends {
                RowOutcome::Draw
            } else {
                RowOutcome::Running
            };
            assert_eq!(env.outcome(row), want, "step {step}");
            // The testkit game counts steps; after the last step it shows the next episode.
            assert_eq!(
                env.batch().vector_row(row)[0],
                (step % 10) as f32,
                "step {step}"
            );
        }
        // Its episodes are truncated: the count they ended on is kept for bootstrapping.
        match env.finals() {
            Some(f) => {
                assert!(ends, "step {step}: final observations without a truncation");
                assert_eq!(f.rows, [0, 1, 2]);
                for k in 0..3 {
                    assert_eq!(f.batch.vector_row(k)[0], 10.0, "step {step}");
                }
            }
            None => assert!(!ends, "step {step}: truncated without final observations"),
        }
    }
}

/// Protects the hand-made reset of `PoolVecEnv`: ELF games cut by a short tick limit, played
/// with the same actions through `PoolVecEnv` and through a pool that resets itself, give the
/// same observations, rewards and flags at every step (the seed chain and the kept outputs
/// match the bridge's auto-reset), and every truncation comes with a final observation that
/// differs from the next episode's first.
#[test]
fn hand_made_resets_match_the_bridges_auto_reset() {
    let p = Plugin::load(&plugin("elf")).unwrap();
    let options = serde_json::json!({"max_tick": 200});
    let players = ["host", "simple"];
    let mut env = pool_env(&p, &players, &options, 2);
    let config = serde_json::json!({"players": players, "auto_reset": true, "options": options});
    let mut pool = Pool::create(&p, &config, 2).unwrap();
    env.reset(4).unwrap();
    // An endless plan starts env `e` from `mix_seed(seed ^ mix_seed(e))`.
    let seeds: Vec<u64> = (0..2u64).map(|e| mix_seed(4 ^ mix_seed(e))).collect();
    pool.reset(&[0, 1], &seeds).unwrap();
    let planes = |b: &bot_host_policy::Batch<'_>| match b.planes {
        PlanesRef::F32(p) => p.to_vec(),
        PlanesRef::U8(p) => p.iter().map(|&v| f32::from(v)).collect(),
    };
    let mut rng = bot_host_sdk::Rng::seed(8);
    let mut truncations = 0;
    for step in 0..40 {
        let mut actions = vec![0i32; 2];
        legal_random(&env, &mut rng, &mut actions);
        env.step(&actions).unwrap();
        pool.step(&[0, 1], &actions).unwrap();
        let (a, b) = (env.batch(), pool.batch());
        assert_eq!(planes(&a), planes(&b), "step {step}: planes");
        assert_eq!(a.vector, b.vector, "step {step}: vector");
        assert_eq!(a.mask, b.mask, "step {step}: mask");
        assert_eq!(env.rewards(), &pool.buffers.reward[..], "step {step}");
        for row in 0..2 {
            let flags = (
                pool.buffers.terminated[row] != 0,
                pool.buffers.truncated[row] != 0,
            );
            assert_eq!(env.done(row), flags, "step {step}, row {row}");
        }
        let truncated: Vec<usize> = (0..2).filter(|&r| env.done(r).1).collect();
        match env.finals() {
            Some(f) => {
                assert_eq!(f.rows, &truncated[..], "step {step}");
                for (k, &r) in f.rows.iter().enumerate() {
                    assert_ne!(f.batch.vector_row(k), a.vector_row(r), "step {step}");
                }
                truncations += f.rows.len();
            }
            None => assert!(truncated.is_empty(), "step {step}"),
        }
    }
    assert!(truncations >= 4, "{truncations} truncations in 40 steps");
}

#[test]
fn linewars_against_its_expert_gives_one_learner_row_per_env() {
    let p = Plugin::load(&plugin("linewars")).unwrap();
    let players = ["host", "expert"];
    let mut env = pool_env(&p, &players, &serde_json::json!({"map": "12x11"}), 2);
    assert_eq!(env.rows(), 2);
    env.reset(1).unwrap();
    let mut actions = vec![0i32; 2 * env.spec().action.len()];
    let mut rng = bot_host_sdk::Rng::seed(3);
    let mut ended = 0;
    for _ in 0..20_000 {
        legal_random(&env, &mut rng, &mut actions);
        env.step(&actions).unwrap();
        ended += (0..2)
            .filter(|&r| env.outcome(r) != RowOutcome::Running)
            .count();
        if ended >= 2 {
            break;
        }
    }
    assert!(ended >= 2, "episodes end and are reported");
}

/// Protects the one episode loop's books: a numbered plan of 7 episodes over 3 envs plays
/// exactly episodes 0..7, each once and from its own seed, reports each as one row on the
/// step it ends, and leaves every env idle once the plan is spent.
#[test]
fn a_numbered_plan_plays_each_episode_once_and_then_goes_idle() {
    let p = Plugin::load(&plugin("testkit-faulty")).unwrap();
    let mut env = pool_env(&p, &["host"], &serde_json::json!({}), 3);
    env.start(Episodes::Numbered(EpisodeCounter::new(9, 7)))
        .unwrap();
    let mut rows = Vec::new();
    let mut starts = env.started().to_vec();
    let actions = vec![1; 3];
    while !env.live_rows().is_empty() {
        env.step(&actions).unwrap();
        rows.extend(env.finished().iter().cloned());
        starts.extend(env.started().iter().copied());
    }
    let mut indices: Vec<usize> = rows.iter().map(|r| r.index).collect();
    indices.sort();
    assert_eq!(indices, (0..7).collect::<Vec<_>>());
    for r in &rows {
        assert_eq!(r.steps, 10, "the testkit game lasts 10 steps");
        assert!(r.truncated);
        assert_eq!(r.seed, mix_seed(9 ^ mix_seed(r.index as u64)));
    }
    assert_eq!(starts.len(), 7, "{starts:?}");
}
