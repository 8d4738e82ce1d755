//! The agent side of the common observation/action adapter.
//!
//! This crate owns the [`Agent`] trait every bot in the host implements (scripted, learned,
//! random), the [`Batch`] view of the host's buffers an agent reads, and the [`Random`]
//! (uniform over legal actions) and [`Uniform`] (uniform over all actions) agents. Agents see an
//! `EnvSpec` and batches of rows: they must never know which game they play, and nothing here
//! may depend on a bridge, tch or the host.

pub mod random;
pub mod turnover;
pub mod vec_env;

pub use bot_host_sdk::EnvSpec;
pub use random::{Random, Uniform};
pub use turnover::{FinalRows, Finals, StepOutputs, Turnover};
pub use vec_env::{DirectVecEnv, RowOutcome, VecEnv};

/// Observation planes of a batch, in the dtype the spec declares.
#[derive(Debug, Clone, Copy)]
pub enum PlanesRef<'a> {
    U8(&'a [u8]),
    F32(&'a [f32]),
}

/// Read-only view of the host's buffers for one pool: `rows = num_envs * host_slots`.
#[derive(Debug, Clone, Copy)]
pub struct Batch<'a> {
    pub spec: &'a EnvSpec,
    pub planes: PlanesRef<'a>,
    pub vector: &'a [f32],
    pub mask: &'a [u8],
}

impl<'a> Batch<'a> {
    /// The legality mask of one row: one byte per logit, components laid out cell by cell.
    pub fn mask_row(&self, row: usize) -> &'a [u8] {
        let n = self.spec.action.mask_len();
        &self.mask[row * n..(row + 1) * n]
    }

    pub fn vector_row(&self, row: usize) -> &'a [f32] {
        let n = self.spec.vector.len();
        &self.vector[row * n..(row + 1) * n]
    }
}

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
