//! [`VecEnv`]: a batch of environments that reset themselves, as every consumer sees it.

use bot_host_sdk::{Batch, BridgeError, EnvSpec};

use crate::episodes::Episodes;
use crate::finals::Finals;
use crate::results::{EpisodeRow, Outcome};

/// How an episode ended for one row, reported on the step where it ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowOutcome {
    /// The episode goes on.
    Running,
    Win,
    Loss,
    Draw,
}

impl From<Outcome> for RowOutcome {
    fn from(o: Outcome) -> RowOutcome {
        match o {
            Outcome::Win => RowOutcome::Win,
            Outcome::Loss => RowOutcome::Loss,
            Outcome::Draw => RowOutcome::Draw,
        }
    }
}

/// A row started an episode (in the last `start` or `step`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Start {
    pub row: usize,
    /// The episode's number in its plan (see [`EpisodeRow::index`]).
    pub index: usize,
    /// The episode's seed (agents reseed from it for reproducible play).
    pub seed: u64,
}

/// A vector of environments that reset themselves when an episode ends (Gymnasium's
/// same-step auto-reset: after a terminal step the observation is the next episode's first,
/// while rewards, costs and flags are the finished episode's last; the observation a truncated
/// episode ended on is kept aside, see [`VecEnv::finals`]).
///
/// The episode loop every consumer runs:
///
/// ```text
/// env.start(plan)?;                       // agents reset the rows in env.started()
/// while !env.live_rows().is_empty() {     // always true for an endless plan
///     agents act on env.batch() for env.live_rows();
///     env.step(&actions)?;                // env.finished(): the episodes that ended;
/// }                                       // env.started(): rows that began a new one
/// ```
///
/// Rows of an env that has gone idle (its plan ran out) keep their last outputs and are not
/// stepped again; their actions are ignored.
pub trait VecEnv {
    fn spec(&self) -> &EnvSpec;

    /// `envs * host_slots`.
    fn rows(&self) -> usize;

    /// Start every env on an episode of `plan` (an env the plan has none for stays idle).
    fn start(&mut self, plan: Episodes) -> Result<(), BridgeError>;

    /// [`VecEnv::start`] on an endless plan: env `e`'s episodes derive from `seed`, `e` and
    /// their count.
    fn reset(&mut self, seed: u64) -> Result<(), BridgeError> {
        self.start(Episodes::Endless { seed })
    }

    /// One action row per row (`rows * spec.action.len()` values); a row may delegate to its
    /// stand-in bot (`ACTION_DELEGATE` first).
    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError>;

    /// Current observations and masks.
    fn batch(&self) -> Batch<'_>;

    /// Rows still playing, ascending (every row under an endless plan).
    fn live_rows(&self) -> &[usize];

    /// Per row: the reward and safety cost of the last step.
    fn rewards(&self) -> &[f32];
    fn costs(&self) -> &[f32];

    /// The action row `row` played on the last step (`spec.action.len()` values): what it
    /// sent, or what its stand-in bot chose for it. A view, never a copy.
    fn taken(&self, row: usize) -> &[i32];

    /// Whether row `row`'s episode ended on the last step (terminated, truncated).
    fn done(&self, row: usize) -> (bool, bool);

    /// How row `row`'s episode ended, if it ended on the last step.
    fn outcome(&self, row: usize) -> RowOutcome;

    /// The episodes that ended on the last step, one per row, in row order.
    fn finished(&self) -> &[EpisodeRow];

    /// The rows that started an episode in the last call, in row order.
    fn started(&self) -> &[Start];

    /// The observations the episodes truncated on the last step ended on (Gymnasium's
    /// `final_observation`), for bootstrapping past the cut. `None` when no episode was
    /// truncated, or when this vector env cannot keep them (learners then treat the cut as
    /// an end).
    fn finals(&self) -> Option<Finals<'_>> {
        None
    }
}
