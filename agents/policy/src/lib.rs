//! The agent side of the common observation/action adapter.
//!
//! This crate owns the [`Agent`] trait every bot in the host implements (scripted, learned,
//! random), and the [`Random`] (uniform over legal actions) and [`Uniform`] (uniform over all
//! actions) agents. Agents read a [`Batch`] (the SDK's view of a pool's buffers) and write
//! action rows: they see an `EnvSpec` and batches of rows, must never know which game they play,
//! and nothing here may depend on a bridge, tch or the host.
//!
//! The environment side, [`VecEnv`] and friends, lives in `bot-host-env` and is re-exported
//! here for the agents' convenience.

pub mod delegate;
pub mod drive;
pub mod random;

pub use bot_host_env::{
    DirectVecEnv, EpisodeCounter, EpisodeRow, Episodes, FinalRows, Finals, Outcome, PoolEnv,
    RowOutcome, Start, Summary, VecEnv,
};
pub use bot_host_sdk::{Batch, EnvSpec, PlanesRef};
pub use delegate::Delegate;
pub use drive::play_plan;
pub use random::{Random, Uniform};

/// A bot driving host player slots.
///
/// The runner calls `reset` when a row starts an episode and `act` with the rows that need a
/// decision; `actions` is the pool-sized action buffer (`rows * spec.action.len()` values), of
/// which `act` writes exactly the given rows.
pub trait Agent: Send {
    fn name(&self) -> &str;

    /// A new episode starts in `row`; `seed` is that episode's seed (for reproducible play).
    fn reset(&mut self, row: usize, seed: u64) {
        let _ = (row, seed);
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]);
}
