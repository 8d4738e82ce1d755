//! The consumer side of the one episode loop: agents act on a [`VecEnv`] until its plan is
//! spent. `play`, `serve` and the learners' evaluation all run their episodes through
//! [`play_plan`]; training drives the same `VecEnv` step by step from its learner instead.

use std::ops::DerefMut;

use bot_host_env::{EpisodeRow, Episodes, VecEnv};
use bot_host_sdk::BridgeError;
use bot_host_sdk::rng::mix_seed;

use crate::Agent;

/// Start `env` on `plan` and play it out: `agents[s]` drives host slot `s` of every env (row
/// `r` is slot `r % agents.len()`; boxed agents or `&mut dyn Agent`s), reseeded from each episode's seed as it starts
/// (`mix_seed(seed ^ slot)`), so an episode's result depends only on its seed. Every finished
/// episode row is handed to `on_finished` on the step it ends.
///
/// # Panics
/// If `agents` is empty or does not divide the env's rows.
pub fn play_plan<T: Agent + ?Sized, A: DerefMut<Target = T>>(
    env: &mut dyn VecEnv,
    agents: &mut [A],
    plan: Episodes,
    mut on_finished: impl FnMut(&EpisodeRow),
) -> Result<(), BridgeError> {
    let slots = agents.len();
    assert!(
        slots > 0 && env.rows().is_multiple_of(slots),
        "{slots} agents for {} rows",
        env.rows()
    );
    let mut actions = vec![0i32; env.rows() * env.spec().action.len()];
    let mut rows: Vec<usize> = Vec::with_capacity(env.rows());
    env.start(plan)?;
    loop {
        for s in env.started() {
            let slot = s.row % slots;
            agents[slot].reset(s.row, mix_seed(s.seed ^ slot as u64));
        }
        if env.live_rows().is_empty() {
            return Ok(());
        }
        for (slot, agent) in agents.iter_mut().enumerate() {
            rows.clear();
            rows.extend(env.live_rows().iter().filter(|&&r| r % slots == slot));
            agent.act(&env.batch(), &rows, &mut actions);
        }
        env.step(&actions)?;
        env.finished().iter().for_each(&mut on_finished);
    }
}
