//! [`Turnover`]: finished episodes reset by the [`VecEnv`](crate::VecEnv) instead of the pool.
//!
//! A pool that resets itself in the step that ends an episode (Gymnasium's same-step
//! auto-reset) overwrites the observation the episode ended on. A learner needs that
//! observation when the episode was *truncated* (a time limit, not a real end): the return
//! goes on past the cut, so the target bootstraps from its value (Pardo et al. 2018, "Time
//! Limits in Reinforcement Learning"; Gymnasium's `final_observation`). So the vector envs
//! run their pools without auto-reset and, after each step, keep what the reset would
//! destroy: the final observation of every truncated env and the last step's rewards, costs
//! and flags. The next episode's seed continues the pool's own auto-reset chain
//! (`mix_seed(previous seed)`), so trajectories are the same as with auto-reset on.

use bot_host_sdk::{EnvSpec, rng::mix_seed};

use crate::{Batch, PlanesRef};

/// The observations truncated episodes ended on, for the rows whose episode was truncated on
/// the last step: row `k` of `batch` is learner row `rows[k]` (ascending).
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
            bot_host_sdk::Dtype::U8 => PlanesRef::U8(&self.planes_u8),
            bot_host_sdk::Dtype::F32 => PlanesRef::F32(&self.planes_f32),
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

/// A pool's per-step outputs that a reset overwrites, borrowed for putting them back.
#[derive(Debug)]
pub struct StepOutputs<'a> {
    pub reward: &'a mut [f32],
    pub cost: &'a mut [f32],
    pub terminated: &'a mut [u8],
    pub truncated: &'a mut [u8],
}

/// The bookkeeping of resetting finished envs by hand.
#[derive(Debug, Clone)]
pub struct Turnover {
    slots: usize,
    /// Seed of each env's current episode.
    seeds: Vec<u64>,
    done_ids: Vec<u32>,
    done_seeds: Vec<u64>,
    /// The finished envs' last rewards and costs (per row) and flags (per env).
    kept: Vec<(f32, f32)>,
    kept_flags: Vec<(u8, u8)>,
    finals: FinalRows,
}

impl Turnover {
    /// For a pool of `num_envs` envs with `slots` host rows each.
    pub fn new(num_envs: usize, slots: usize) -> Turnover {
        Turnover {
            slots,
            seeds: vec![0; num_envs],
            done_ids: Vec::with_capacity(num_envs),
            done_seeds: Vec::with_capacity(num_envs),
            kept: Vec::new(),
            kept_flags: Vec::with_capacity(num_envs),
            finals: FinalRows::default(),
        }
    }

    /// Every env was reset, env `e` with `seeds[e]`.
    pub fn started(&mut self, seeds: &[u64]) {
        self.seeds.copy_from_slice(seeds);
        self.finals.clear();
    }

    /// After a step of every env: note the envs whose episode ended, keep their last outputs
    /// and, where the episode was truncated, the observation it ended on. Returns the envs to
    /// reset and the seeds of their next episodes (both empty when none ended).
    pub fn finish(
        &mut self,
        batch: &Batch<'_>,
        terminated: &[u8],
        truncated: &[u8],
        reward: &[f32],
        cost: &[f32],
    ) -> (&[u32], &[u64]) {
        self.done_ids.clear();
        self.done_seeds.clear();
        self.kept.clear();
        self.kept_flags.clear();
        self.finals.clear();
        let slots = self.slots;
        for env in 0..self.seeds.len() {
            let (term, trunc) = (terminated[env], truncated[env]);
            if term == 0 && trunc == 0 {
                continue;
            }
            self.seeds[env] = mix_seed(self.seeds[env]);
            self.done_ids.push(env as u32);
            self.done_seeds.push(self.seeds[env]);
            self.kept_flags.push((term, trunc));
            for r in env * slots..(env + 1) * slots {
                self.kept.push((reward[r], cost[r]));
                if term == 0 {
                    self.finals.push_row(batch, r, r);
                }
            }
        }
        (&self.done_ids, &self.done_seeds)
    }

    /// After the envs [`Turnover::finish`] returned were reset: put back their last outputs.
    pub fn restore(&self, out: StepOutputs<'_>) {
        let slots = self.slots;
        for (i, &e) in self.done_ids.iter().enumerate() {
            let e = e as usize;
            (out.terminated[e], out.truncated[e]) = self.kept_flags[i];
            for (k, r) in (e * slots..(e + 1) * slots).enumerate() {
                (out.reward[r], out.cost[r]) = self.kept[i * slots + k];
            }
        }
    }

    /// The final observations of the last step's truncated episodes (`None` when there were
    /// none).
    pub fn finals<'a>(&'a self, spec: &'a EnvSpec) -> Option<Finals<'a>> {
        self.finals.get(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bot_host_sdk::spec::{
        ActionLayout, ActionSpec, Dtype, PlanesSpec, PlayerSlot, SlotDriver, VectorSpec,
    };

    fn spec() -> EnvSpec {
        EnvSpec {
            name: "turnover".into(),
            players: vec![PlayerSlot {
                name: "p0".into(),
                driver: SlotDriver::Host,
            }],
            planes: PlanesSpec {
                channels: 1,
                height: 1,
                width: 2,
                dtype: Dtype::F32,
                low: 0.0,
                high: 10.0,
                names: vec!["x".into()],
            },
            vector: VectorSpec {
                names: Vec::new(),
                low: Vec::new(),
                high: Vec::new(),
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![2],
                cells: 1,
                names: Vec::new(),
            },
            max_events_per_step: 0,
            max_episode_steps: None,
            render: None,
        }
    }

    /// Protects the hand-made reset: only truncated envs keep a final observation, every
    /// finished env keeps its last rewards and flags, and seeds follow the auto-reset chain.
    #[test]
    fn truncated_envs_keep_their_final_observation() {
        let spec = spec();
        let mut t = Turnover::new(3, 1);
        t.started(&[10, 20, 30]);
        let planes = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mask = [1u8; 6];
        let batch = Batch {
            spec: &spec,
            planes: PlanesRef::F32(&planes),
            vector: &[],
            mask: &mask,
        };
        let (ids, seeds) = t.finish(&batch, &[1, 0, 0], &[0, 0, 1], &[1.0, 0.0, 0.5], &[0.0; 3]);
        assert_eq!(ids, [0, 2]);
        assert_eq!(seeds, [mix_seed(10), mix_seed(30)]);
        let f = t.finals(&spec).expect("env 2 was truncated");
        assert_eq!(f.rows, [2]);
        let PlanesRef::F32(p) = f.batch.planes else {
            panic!("f32 planes")
        };
        assert_eq!(p, [5.0, 6.0]);
        // The reset zeroes the outputs; restore brings the last step's back.
        let (mut reward, mut cost, mut term, mut trunc) = ([0.0; 3], [0.0; 3], [0u8; 3], [0u8; 3]);
        t.restore(StepOutputs {
            reward: &mut reward,
            cost: &mut cost,
            terminated: &mut term,
            truncated: &mut trunc,
        });
        assert_eq!(
            (reward, term, trunc),
            ([1.0, 0.0, 0.5], [1, 0, 0], [0, 0, 1])
        );
        // A step where nothing ends keeps nothing.
        let (ids, _) = t.finish(&batch, &[0; 3], &[0; 3], &[0.0; 3], &[0.0; 3]);
        assert!(ids.is_empty());
        assert!(t.finals(&spec).is_none());
    }
}
