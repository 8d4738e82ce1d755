//! Evaluation episodes apart from training: an agent on every host row ([`evaluate`]), or one
//! agent per host slot ([`evaluate_slots`], e.g. a learned agent against `random` when both
//! players are host slots). Each row plays a fixed quota of episodes, so short episodes are
//! not over-counted; episode seeds derive from the evaluation seed.

use bot_host_policy::{Agent, RowOutcome, VecEnv};
use bot_host_sdk::rng::mix_seed;
use serde::Serialize;

use crate::LearnError;
use crate::stats::RowTotals;

/// Results of the counted rows (all rows for [`evaluate`], slot 0 for [`evaluate_slots`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Evaluation {
    pub episodes: u64,
    pub wins: u64,
    pub losses: u64,
    pub draws: u64,
    pub mean_return: f64,
    pub mean_cost: f64,
    pub mean_len: f64,
    pub steps: u64,
}

impl Evaluation {
    pub fn win_rate(&self) -> f64 {
        self.wins as f64 / self.episodes.max(1) as f64
    }
}

/// `agent` drives every row of `env` until `episodes` episodes have been counted.
pub fn evaluate(
    agent: &mut dyn Agent,
    env: &mut dyn VecEnv,
    episodes: usize,
    seed: u64,
) -> Result<Evaluation, LearnError> {
    let rows = env.rows();
    run(
        &mut [agent],
        env,
        episodes,
        seed,
        &(0..rows).collect::<Vec<_>>(),
    )
}

/// `agents[s]` drives host slot `s` of every env; the results are slot 0's.
pub fn evaluate_slots(
    agents: &mut [&mut dyn Agent],
    env: &mut dyn VecEnv,
    episodes: usize,
    seed: u64,
) -> Result<Evaluation, LearnError> {
    let slots = agents.len();
    let rows = env.rows();
    if slots == 0 || !rows.is_multiple_of(slots) {
        return Err(LearnError::Env(format!(
            "{rows} rows cannot be split among {slots} agents"
        )));
    }
    let counted: Vec<usize> = (0..rows).step_by(slots).collect();
    run(agents, env, episodes, seed, &counted)
}

fn run(
    agents: &mut [&mut dyn Agent],
    env: &mut dyn VecEnv,
    episodes: usize,
    seed: u64,
    counted: &[usize],
) -> Result<Evaluation, LearnError> {
    let rows = env.rows();
    let slots = agents.len();
    let alen = env.spec().action.len();
    let env_err = |e: bot_host_sdk::BridgeError| LearnError::Env(e.to_string());
    env.reset(seed).map_err(env_err)?;
    let mut episode_no = vec![0u64; rows];
    for r in 0..rows {
        agents[r % slots].reset(r, mix_seed(seed ^ mix_seed(r as u64)));
    }
    // Row quotas: `episodes` spread over the counted rows.
    let mut quota = vec![0usize; rows];
    for k in 0..episodes {
        quota[counted[k % counted.len()]] += 1;
    }
    let slot_rows: Vec<Vec<usize>> = (0..slots)
        .map(|s| (s..rows).step_by(slots).collect())
        .collect();
    let mut totals = RowTotals::new(rows);
    let mut ev = Evaluation::default();
    let (mut ret, mut cost, mut len) = (0.0, 0.0, 0.0);
    let mut actions = vec![0i32; rows * alen];
    while quota.iter().any(|&q| q > 0) {
        for (s, agent) in agents.iter_mut().enumerate() {
            agent.act(&env.batch(), &slot_rows[s], &mut actions);
        }
        env.step(&actions).map_err(env_err)?;
        ev.steps += rows as u64;
        for r in 0..rows {
            let (t, u) = env.done(r);
            let (rw, c) = (env.rewards()[r], env.costs()[r]);
            let Some(e) = totals.add(r, rw, c, t || u, env.outcome(r)) else {
                continue;
            };
            episode_no[r] += 1;
            agents[r % slots].reset(r, mix_seed(seed ^ mix_seed(r as u64) ^ episode_no[r]));
            if quota[r] == 0 {
                continue;
            }
            quota[r] -= 1;
            ev.episodes += 1;
            match e.outcome {
                RowOutcome::Win => ev.wins += 1,
                RowOutcome::Loss => ev.losses += 1,
                _ => ev.draws += 1,
            }
            ret += e.ret;
            cost += e.cost;
            len += e.len as f64;
        }
    }
    let n = ev.episodes.max(1) as f64;
    ev.mean_return = ret / n;
    ev.mean_cost = cost / n;
    ev.mean_len = len / n;
    Ok(ev)
}
