//! Evaluation episodes apart from training, through the one episode loop: a numbered plan of
//! episodes on the vector env ([`VecEnv::start`]), an agent on every host row ([`evaluate`]) or
//! one agent per host slot ([`evaluate_slots`], e.g. a learned agent against `random` when
//! both players are host slots). Episode `i` always runs from the same seed, whichever env
//! plays it, and every episode the plan hands out is played to its end, so short episodes are
//! not over-counted. The results are the env's [`EpisodeRow`]s and their [`Summary`].

use bot_host_policy::{Agent, EpisodeCounter, EpisodeRow, Episodes, Summary, VecEnv, play_plan};

use crate::LearnError;

/// What an evaluation reports: the counted rows' [`Summary`].
pub type Evaluation = Summary;

/// `agent` drives every row of `env` until `episodes` episodes have been counted.
pub fn evaluate(
    agent: &mut dyn Agent,
    env: &mut dyn VecEnv,
    episodes: usize,
    seed: u64,
) -> Result<Evaluation, LearnError> {
    let rows = run(&mut [agent], env, episodes, seed, true)?;
    Ok(Summary::of(&rows))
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
    Ok(Summary::of(&run(agents, env, episodes, seed, false)?))
}

/// Play until `episodes` counted rows have finished (every row, or slot 0's rows when
/// `all_rows` is false); the rows, by episode index and row.
fn run(
    agents: &mut [&mut dyn Agent],
    env: &mut dyn VecEnv,
    episodes: usize,
    seed: u64,
    all_rows: bool,
) -> Result<Vec<EpisodeRow>, LearnError> {
    let slots = agents.len();
    // An episode gives one row per host slot of its env.
    let counted_per_episode = if all_rows {
        env.spec().host_slots().max(1)
    } else {
        1
    };
    let plan = Episodes::Numbered(EpisodeCounter::new(
        seed,
        episodes.div_ceil(counted_per_episode),
    ));
    let mut done = Vec::with_capacity(episodes);
    play_plan(env, agents, plan, |r| {
        if all_rows || r.row % slots == 0 {
            done.push(r.clone());
        }
    })
    .map_err(|e| LearnError::Env(e.to_string()))?;
    done.sort_by_key(|r| (r.index, r.row));
    done.truncate(episodes);
    Ok(done)
}
