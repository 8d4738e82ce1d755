//! A plugin pool seen by a learner (`PoolVecEnv`): auto-reset on the episode's last step, one
//! row per host slot, outcomes reported on the step an episode ends.

use bot_host::plugin::Plugin;
use bot_host::vec_env::PoolVecEnv;
use bot_host_policy::{RowOutcome, VecEnv};
use bot_host_tests::plugin;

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
    }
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
        for row in 0..2 {
            let mask = env.batch().mask_row(row);
            let nvec = env.spec().action.nvec.clone();
            bot_host_policy::random::sample_legal(
                &nvec,
                mask,
                &mut rng,
                &mut actions[row..row + 1],
            );
        }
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
