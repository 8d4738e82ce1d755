//! The sequence replay of the world model (seed Table B.18: buffer 9 000, batches of 48
//! sequences of 48 steps): one ring per row holding, per step, the observation and its legal
//! mask, the action taken, the reward, safety cost and terminal flag of that transition (a real
//! end, what the world model's end head learns; an episode cut by a time limit is not one),
//! whether an episode started at that step, and the cost target with whether it is known yet.
//!
//! Cost targets (seed section 5.4): when a row's episode ends with a positive reward on its
//! last step (a positive terminal state), each of its steps still in the ring is labelled with
//! its distance in steps to that end (1 for the last step) divided by the horizon, capped at 1;
//! an episode that ends otherwise labels its steps 1 (far from any goal). Steps of an episode
//! still running carry no label and are left out of the cost loss.

use std::collections::VecDeque;

use bot_host_nn::obs::{Obs, ObsDims, ObsRows};
use bot_host_sdk::Rng;
use tch::{Device, Kind, Tensor};

/// A sampled batch: `[B, T, ...]` tensors on the device.
#[derive(Debug)]
pub struct SeqBatch {
    /// Observations flattened to `[B * T, ...]`, batch-major (`index = b * T + t`).
    pub obs: Obs,
    /// `[B, T, K]` i64.
    pub actions: Tensor,
    /// `[B, T]` f32 each.
    pub rewards: Tensor,
    pub dones: Tensor,
    pub firsts: Tensor,
    pub cost_target: Tensor,
    pub cost_known: Tensor,
    pub batch: i64,
    pub len: i64,
}

#[derive(Debug)]
struct Ring {
    obs: ObsRows,
    actions: Vec<i32>,
    rewards: Vec<f32>,
    costs: Vec<f32>,
    dones: Vec<f32>,
    firsts: Vec<f32>,
    cost_target: Vec<f32>,
    cost_known: Vec<f32>,
    /// The global step number stored in each slot (to tell an overwritten slot).
    ids: Vec<u64>,
    head: usize,
    len: usize,
    /// `(slot, id)` of the current episode's steps.
    open: VecDeque<(usize, u64)>,
    next_first: bool,
}

/// Per-row rings of steps.
#[derive(Debug)]
pub struct SeqReplay {
    rings: Vec<Ring>,
    cap: usize,
    dims: ObsDims,
    action_len: usize,
    horizon: f32,
    next_id: u64,
}

impl SeqReplay {
    /// `capacity` steps over `rows` rows (at least `min_per_row` per row); distances are
    /// normalised by `horizon` steps.
    pub fn new(
        dims: ObsDims,
        action_len: usize,
        rows: usize,
        capacity: usize,
        min_per_row: usize,
        horizon: u64,
    ) -> SeqReplay {
        let cap = (capacity / rows.max(1)).max(min_per_row).max(1);
        let ring = || {
            let mut obs = ObsRows::new(dims);
            let n = dims.plane_len() * cap;
            if dims.planes_f32 {
                obs.planes_f32 = vec![0.0; n];
            } else {
                obs.planes_u8 = vec![0; n];
            }
            obs.vector = vec![0.0; dims.vector * cap];
            obs.mask = vec![0; dims.mask * cap];
            obs.rows = cap;
            Ring {
                obs,
                actions: vec![0; action_len * cap],
                rewards: vec![0.0; cap],
                costs: vec![0.0; cap],
                dones: vec![0.0; cap],
                firsts: vec![0.0; cap],
                cost_target: vec![0.0; cap],
                cost_known: vec![0.0; cap],
                ids: vec![u64::MAX; cap],
                head: 0,
                len: 0,
                open: VecDeque::new(),
                next_first: true,
            }
        };
        SeqReplay {
            rings: (0..rows).map(|_| ring()).collect(),
            cap,
            dims,
            action_len,
            horizon: horizon.max(1) as f32,
            next_id: 0,
        }
    }

    /// Steps stored over all rows.
    /// Row `row`'s stored steps, oldest first: (observation planes, action), for tests that
    /// check what was recorded.
    #[cfg(test)]
    pub(crate) fn stored(&self, row: usize) -> Vec<(Vec<u8>, Vec<i32>)> {
        let ring = &self.rings[row];
        let (n, a) = (self.dims.plane_len(), self.action_len);
        (0..ring.len)
            .map(|k| {
                let s = (ring.head + self.cap - ring.len + k) % self.cap;
                (
                    ring.obs.planes_u8[s * n..(s + 1) * n].to_vec(),
                    ring.actions[s * a..(s + 1) * a].to_vec(),
                )
            })
            .collect()
    }

    pub fn len(&self) -> usize {
        self.rings.iter().map(|r| r.len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether a batch of sequences of `len` steps can be drawn.
    pub fn can_sample(&self, len: usize) -> bool {
        self.rings.iter().any(|r| r.len >= len)
    }

    /// Store one vector step: `obs` (the observations acted on, one per row), the actions
    /// taken, and each row's reward, safety cost, whether its episode ended (`dones`:
    /// terminated or truncated, the next step starts a sequence afresh) and whether that end
    /// was terminal (`terminals`, the end head's target).
    pub fn push(
        &mut self,
        obs: &ObsRows,
        actions: &[i32],
        rewards: &[f32],
        costs: &[f32],
        dones: &[f32],
        terminals: &[f32],
    ) {
        let (d, a, cap) = (self.dims, self.action_len, self.cap);
        let n = d.plane_len();
        for (row, ring) in self.rings.iter_mut().enumerate() {
            let s = ring.head;
            let id = self.next_id;
            self.next_id += 1;
            if d.planes_f32 {
                ring.obs.planes_f32[s * n..(s + 1) * n]
                    .copy_from_slice(&obs.planes_f32[row * n..(row + 1) * n]);
            } else {
                ring.obs.planes_u8[s * n..(s + 1) * n]
                    .copy_from_slice(&obs.planes_u8[row * n..(row + 1) * n]);
            }
            let v = d.vector;
            ring.obs.vector[s * v..(s + 1) * v]
                .copy_from_slice(&obs.vector[row * v..(row + 1) * v]);
            ring.obs.mask[s * d.mask..(s + 1) * d.mask].copy_from_slice(obs.mask_row(row));
            ring.actions[s * a..(s + 1) * a].copy_from_slice(&actions[row * a..(row + 1) * a]);
            ring.rewards[s] = rewards[row];
            ring.costs[s] = costs[row];
            ring.dones[s] = terminals[row];
            ring.firsts[s] = f32::from(u8::from(ring.next_first));
            ring.cost_target[s] = 0.0;
            ring.cost_known[s] = 0.0;
            ring.ids[s] = id;
            if ring.open.len() >= cap {
                ring.open.pop_front();
            }
            ring.open.push_back((s, id));
            ring.head = (s + 1) % cap;
            ring.len = (ring.len + 1).min(cap);
            ring.next_first = dones[row] > 0.0;
            if dones[row] > 0.0 {
                let positive = rewards[row] > 0.0;
                let steps = ring.open.len();
                for (k, &(slot, sid)) in ring.open.iter().enumerate() {
                    if ring.ids[slot] != sid {
                        continue;
                    }
                    let dist = (steps - k) as f32;
                    ring.cost_target[slot] = if positive {
                        (dist / self.horizon).min(1.0)
                    } else {
                        1.0
                    };
                    ring.cost_known[slot] = 1.0;
                }
                ring.open.clear();
            }
        }
    }

    /// `batch` sequences of `len` consecutive steps of one row each, uniformly over the rows
    /// that hold at least `len` steps and the start positions in them. The first step of
    /// every sequence counts as an episode start (the model state starts at zero there).
    /// Call it only when [`SeqReplay::can_sample`] holds for `len` (it panics otherwise).
    pub fn sample(&self, batch: usize, len: usize, rng: &mut Rng, device: Device) -> SeqBatch {
        let ready: Vec<usize> = (0..self.rings.len())
            .filter(|&r| self.rings[r].len >= len)
            .collect();
        let mut obs = ObsRows::new(self.dims);
        let mut actions = Vec::with_capacity(batch * len * self.action_len);
        let mut f = [(); 5].map(|_| Vec::with_capacity(batch * len));
        for _ in 0..batch {
            let ring = &self.rings[ready[rng.below(ready.len())]];
            let start = rng.below(ring.len - len + 1);
            let oldest = (ring.head + self.cap - ring.len) % self.cap;
            for t in 0..len {
                let s = (oldest + start + t) % self.cap;
                obs.push_row_of(&ring.obs, s);
                let a = self.action_len;
                actions.extend_from_slice(&ring.actions[s * a..(s + 1) * a]);
                f[0].push(ring.rewards[s]);
                f[1].push(ring.dones[s]);
                f[2].push(if t == 0 { 1.0 } else { ring.firsts[s] });
                f[3].push(ring.cost_target[s]);
                f[4].push(ring.cost_known[s]);
            }
        }
        let (b, t) = (batch as i64, len as i64);
        let bt = |v: &[f32]| Tensor::from_slice(v).view([b, t]).to_device(device);
        SeqBatch {
            obs: obs.to_tensors(device),
            actions: Tensor::from_slice(&actions)
                .to_kind(Kind::Int64)
                .view([b, t, self.action_len as i64])
                .to_device(device),
            rewards: bt(&f[0]),
            dones: bt(&f[1]),
            firsts: bt(&f[2]),
            cost_target: bt(&f[3]),
            cost_known: bt(&f[4]),
            batch: b,
            len: t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dims() -> ObsDims {
        ObsDims {
            planes: [0, 0, 0],
            planes_f32: false,
            vector: 1,
            mask: 2,
        }
    }

    fn step(v: f32) -> ObsRows {
        let mut o = ObsRows::new(dims());
        o.vector = vec![v];
        o.mask = vec![1, 1];
        o.rows = 1;
        o
    }

    /// Protects the cost labels: steps of an episode that reached a positive end get their
    /// normalised distance to it, steps of one that did not get 1, running steps no label;
    /// and a sampled sequence keeps its steps in order.
    #[test]
    fn cost_targets_and_order() {
        let mut r = SeqReplay::new(dims(), 1, 1, 16, 4, 10);
        // Episode 1: 3 steps, positive end. Episode 2: 2 steps, no reward. Then 1 open step.
        let script = [
            (0.0, 0.0),
            (0.0, 0.0),
            (1.0, 1.0),
            (0.0, 0.0),
            (0.0, 1.0),
            (0.0, 0.0),
        ];
        for (i, &(rew, done)) in script.iter().enumerate() {
            r.push(&step(i as f32), &[1], &[rew], &[0.0], &[done], &[done]);
        }
        let ring = &r.rings[0];
        assert_eq!(&ring.cost_target[..6], &[0.3, 0.2, 0.1, 1.0, 1.0, 0.0]);
        assert_eq!(&ring.cost_known[..6], &[1.0, 1.0, 1.0, 1.0, 1.0, 0.0]);
        assert_eq!(&ring.firsts[..6], &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0]);
        let b = r.sample(4, 6, &mut Rng::seed(1), Device::Cpu);
        let v: Vec<f32> = Vec::try_from(b.obs.vector.view([-1])).unwrap();
        assert_eq!(v, [0., 1., 2., 3., 4., 5.].repeat(4));
    }
}
