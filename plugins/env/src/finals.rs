//! The observations truncated episodes ended on (Gymnasium's `final_observation`).
//!
//! A vector env that resets an env in the step that ends its episode overwrites the observation
//! the episode ended on. A learner needs that observation when the episode was *truncated* (a
//! time limit, not a real end): the return goes on past the cut, so its target bootstraps from
//! the value of that observation (Pardo et al. 2018, "Time Limits in Reinforcement Learning").
//! [`FinalRows`] keeps compact copies of those rows before the reset.

use bot_host_sdk::{Batch, Dtype, EnvSpec, PlanesRef};

/// The observations truncated episodes ended on, for the rows whose episode was truncated on
/// the last step: row `k` of `batch` is row `rows[k]` of the vector env (ascending).
#[derive(Debug, Clone, Copy)]
pub struct Finals<'a> {
    pub rows: &'a [usize],
    pub batch: Batch<'a>,
}

/// Compact copies of some rows of batches, each under the row number it stands for: the store
/// behind [`Finals`], for vector envs that keep or forward final observations.
#[derive(Debug, Clone, Default)]
pub struct FinalRows {
    rows: Vec<usize>,
    planes_u8: Vec<u8>,
    planes_f32: Vec<f32>,
    vector: Vec<f32>,
    mask: Vec<u8>,
}

impl FinalRows {
    pub fn clear(&mut self) {
        self.rows.clear();
        self.planes_u8.clear();
        self.planes_f32.clear();
        self.vector.clear();
        self.mask.clear();
    }

    /// Keep row `row` of `from` as the final observation of row `as_row` (rows are pushed in
    /// ascending `as_row` order).
    pub fn push_row(&mut self, from: &Batch<'_>, row: usize, as_row: usize) {
        let n = from.spec.planes.len();
        match from.planes {
            PlanesRef::U8(p) => self.planes_u8.extend_from_slice(&p[row * n..(row + 1) * n]),
            PlanesRef::F32(p) => self
                .planes_f32
                .extend_from_slice(&p[row * n..(row + 1) * n]),
        }
        self.vector.extend_from_slice(from.vector_row(row));
        self.mask.extend_from_slice(from.mask_row(row));
        self.rows.push(as_row);
    }

    /// The rows kept, as [`Finals`] of a batch shaped by `spec` (`None` when there are none).
    pub fn get<'a>(&'a self, spec: &'a EnvSpec) -> Option<Finals<'a>> {
        if self.rows.is_empty() {
            return None;
        }
        let planes = match spec.planes.dtype {
            Dtype::U8 => PlanesRef::U8(&self.planes_u8),
            Dtype::F32 => PlanesRef::F32(&self.planes_f32),
        };
        Some(Finals {
            rows: &self.rows,
            batch: Batch {
                spec,
                planes,
                vector: &self.vector,
                mask: &self.mask,
            },
        })
    }
}
