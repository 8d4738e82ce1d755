//! A plugin pool seen by a learner (`PoolVecEnv`): auto-reset on the episode's last step, one
//! row per host slot, outcomes reported on the step an episode ends, the observation each
//! truncated episode ended on kept aside, and the same trajectories as the bridge's own
//! auto-reset.

use bot_host::plugin::{Plugin, Pool};
use bot_host::vec_env::PoolVecEnv;
use bot_host_policy::vec_env::RowBook;
use bot_host_policy::{PlanesRef, RowOutcome, VecEnv};
use bot_host_tests::plugin;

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
    let mut env = PoolVecEnv::new(&p, &["host".into()], &serde_json::json!({}), 3).unwrap();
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
    let players = ["host".to_string(), "simple".to_string()];
    let mut env = PoolVecEnv::new(&p, &players, &options, 2).unwrap();
    let config = serde_json::json!({"players": players, "auto_reset": true, "options": options});
    let mut pool = Pool::create(&p, &config, 2).unwrap();
    env.reset(4).unwrap();
    let seeds = RowBook::new(pool.spec(), 2).reset_seeds(4);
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
    let players = ["host".to_string(), "expert".to_string()];
    let mut env = PoolVecEnv::new(&p, &players, &serde_json::json!({"map": "12x11"}), 2).unwrap();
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
