//! The one environment interface of bot-host: every consumer above a bridge (play, serve,
//! train, the learners' evaluation, the conformance check, and later the Python package)
//! drives a [`VecEnv`], and every pool-backed `VecEnv` is a [`PoolEnv`] over a
//! [`RawPool`](bot_host_sdk::RawPool): the host's plugin pool, the in-process
//! [`DirectPool`](bot_host_sdk::DirectPool), or a wrapper of either (the host's Lua scenario
//! wrapper).
//!
//! A `PoolEnv` owns the episode loop: it resets finished environments itself (Gymnasium's
//! same-step auto-reset, keeping the final observation of every truncated episode, see
//! [`Finals`]), draws each new episode's seed from its [`Episodes`] plan (endless, as learners
//! train, or a numbered set of episodes shared by many pools, as `play` runs them), keeps each
//! row's books, and reports each finished episode as an [`EpisodeRow`]. The results of a run are
//! [`EpisodeRow`]s and their [`Summary`], whatever drove them.
//!
//! This crate must never know a game, an agent or a learner: it sees an `EnvSpec`, buffers and
//! actions. It allocates nothing per step once its buffers have been sized.

pub mod episodes;
pub mod finals;
pub mod pool_env;
pub mod results;
pub mod vec_env;

pub use episodes::{EpisodeCounter, Episodes, episode_seed};
pub use finals::{FinalRows, Finals};
pub use pool_env::{DirectVecEnv, PoolEnv};
pub use results::{EpisodeRow, Outcome, Summary};
pub use vec_env::{RowOutcome, Start, VecEnv};
