//! Experience replay: a ring of transitions `(obs, action, reward, discount, next_obs)`, sampled
//! uniformly (Mnih et al. 2015) or in proportion to priority (Schaul et al. 2016, proportional
//! variant with a sum tree, stratified sampling and importance weights normalised by the
//! largest, as OpenAI baselines does), and [`NStep`], which folds `n` steps into one transition.
//!
//! `discount` is `gamma^k` for a transition that bootstraps from `next_obs` after `k` steps and
//! 0 when the episode ended, so the Q target is `reward + discount * Q(next_obs)`. The ring
//! grows as it fills, so a short run never allocates the whole capacity.

use bot_host_sdk::Rng;

use crate::obs::{ObsDims, ObsRows};

/// One side (obs or next_obs) of the ring.
#[derive(Debug)]
struct RowStore {
    rows: ObsRows,
}

impl RowStore {
    fn put(&mut self, at: usize, src: &ObsRows, row: usize) {
        let d = self.rows.dims;
        if at == self.rows.rows {
            self.rows.push_row_of(src, row);
            return;
        }
        let (n, v, m) = (d.plane_len(), d.vector, d.mask);
        if d.planes_f32 {
            self.rows.planes_f32[at * n..(at + 1) * n]
                .copy_from_slice(&src.planes_f32[row * n..(row + 1) * n]);
        } else {
            self.rows.planes_u8[at * n..(at + 1) * n]
                .copy_from_slice(&src.planes_u8[row * n..(row + 1) * n]);
        }
        self.rows.vector[at * v..(at + 1) * v].copy_from_slice(&src.vector[row * v..(row + 1) * v]);
        self.rows.mask[at * m..(at + 1) * m].copy_from_slice(&src.mask[row * m..(row + 1) * m]);
    }
}

/// A sampled minibatch.
#[derive(Debug)]
pub struct Sample {
    pub index: Vec<usize>,
    /// Importance-sampling weights (all 1 for uniform replay).
    pub weights: Vec<f32>,
    pub obs: ObsRows,
    pub next_obs: ObsRows,
    pub actions: Vec<i32>,
    pub rewards: Vec<f32>,
    pub discounts: Vec<f32>,
}

#[derive(Debug)]
pub struct Replay {
    capacity: usize,
    next: usize,
    len: usize,
    action_len: usize,
    obs: RowStore,
    next_obs: RowStore,
    actions: Vec<i32>,
    rewards: Vec<f32>,
    discounts: Vec<f32>,
    prio: Option<Priorities>,
}

impl Replay {
    /// Uniform replay of `capacity` transitions.
    pub fn uniform(dims: ObsDims, action_len: usize, capacity: usize) -> Replay {
        Replay::new(dims, action_len, capacity, None)
    }

    /// Proportional prioritised replay with exponent `alpha`.
    pub fn prioritized(dims: ObsDims, action_len: usize, capacity: usize, alpha: f64) -> Replay {
        Replay::new(
            dims,
            action_len,
            capacity,
            Some(Priorities::new(capacity, alpha)),
        )
    }

    fn new(dims: ObsDims, action_len: usize, capacity: usize, prio: Option<Priorities>) -> Replay {
        Replay {
            capacity: capacity.max(1),
            next: 0,
            len: 0,
            action_len,
            obs: RowStore {
                rows: ObsRows::new(dims),
            },
            next_obs: RowStore {
                rows: ObsRows::new(dims),
            },
            actions: Vec::new(),
            rewards: Vec::new(),
            discounts: Vec::new(),
            prio,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Store one transition (row `row` of `obs`, row `next_row` of `next`).
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        obs: &ObsRows,
        row: usize,
        action: &[i32],
        reward: f32,
        discount: f32,
        next: &ObsRows,
        next_row: usize,
    ) {
        let at = self.next;
        self.obs.put(at, obs, row);
        self.next_obs.put(at, next, next_row);
        if at == self.rewards.len() {
            self.actions.extend_from_slice(action);
            self.rewards.push(reward);
            self.discounts.push(discount);
        } else {
            let a = self.action_len;
            self.actions[at * a..(at + 1) * a].copy_from_slice(action);
            self.rewards[at] = reward;
            self.discounts[at] = discount;
        }
        if let Some(p) = &mut self.prio {
            p.insert(at);
        }
        self.next = (at + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// Draw `batch` transitions (uniformly with replacement, or by priority with importance
    /// weights `(N P(i))^-beta / max_j (N P(j))^-beta`).
    pub fn sample(&self, batch: usize, beta: f64, rng: &mut Rng) -> Sample {
        let (index, weights) = match &self.prio {
            None => (
                (0..batch).map(|_| rng.below(self.len)).collect(),
                vec![1.0; batch],
            ),
            Some(p) => p.sample(batch, self.len, beta, rng),
        };
        let dims = self.obs.rows.dims;
        let mut s = Sample {
            obs: ObsRows::new(dims),
            next_obs: ObsRows::new(dims),
            actions: Vec::with_capacity(batch * self.action_len),
            rewards: Vec::with_capacity(batch),
            discounts: Vec::with_capacity(batch),
            index,
            weights,
        };
        let a = self.action_len;
        for &i in &s.index {
            s.obs.push_row_of(&self.obs.rows, i);
            s.next_obs.push_row_of(&self.next_obs.rows, i);
            s.actions
                .extend_from_slice(&self.actions[i * a..(i + 1) * a]);
            s.rewards.push(self.rewards[i]);
            s.discounts.push(self.discounts[i]);
        }
        s
    }

    /// Set new priorities (e.g. |TD error| + eps, or the C51 loss) of sampled transitions.
    pub fn update_priorities(&mut self, index: &[usize], priorities: &[f32]) {
        if let Some(p) = &mut self.prio {
            for (&i, &q) in index.iter().zip(priorities) {
                p.update(i, f64::from(q));
            }
        }
    }
}

/// Sum and min segment trees over `p_i^alpha`.
#[derive(Debug)]
struct Priorities {
    cap: usize,
    alpha: f64,
    sum: Vec<f64>,
    min: Vec<f64>,
    max_priority: f64,
}

impl Priorities {
    fn new(capacity: usize, alpha: f64) -> Priorities {
        let cap = capacity.max(1).next_power_of_two();
        Priorities {
            cap,
            alpha,
            sum: vec![0.0; 2 * cap],
            min: vec![f64::INFINITY; 2 * cap],
            max_priority: 1.0,
        }
    }

    fn set(&mut self, i: usize, v: f64) {
        let mut k = i + self.cap;
        self.sum[k] = v;
        self.min[k] = v;
        while k > 1 {
            k /= 2;
            self.sum[k] = self.sum[2 * k] + self.sum[2 * k + 1];
            self.min[k] = self.min[2 * k].min(self.min[2 * k + 1]);
        }
    }

    fn insert(&mut self, i: usize) {
        self.set(i, self.max_priority.powf(self.alpha));
    }

    fn update(&mut self, i: usize, priority: f64) {
        let p = if priority.is_finite() {
            priority.max(1e-12)
        } else {
            self.max_priority
        };
        self.max_priority = self.max_priority.max(p);
        self.set(i, p.powf(self.alpha));
    }

    /// The leaf where the prefix sum passes `mass`.
    fn find(&self, mut mass: f64) -> usize {
        let mut k = 1;
        while k < self.cap {
            if self.sum[2 * k] > mass {
                k *= 2;
            } else {
                mass -= self.sum[2 * k];
                k = 2 * k + 1;
            }
        }
        k - self.cap
    }

    fn sample(&self, batch: usize, len: usize, beta: f64, rng: &mut Rng) -> (Vec<usize>, Vec<f32>) {
        let total = self.sum[1];
        let seg = total / batch as f64;
        let max_w = (len as f64 * self.min[1] / total).powf(-beta);
        (0..batch)
            .map(|j| {
                let i = self.find((j as f64 + rng.unit()) * seg).min(len - 1);
                let p = self.sum[i + self.cap] / total;
                (i, ((len as f64 * p).powf(-beta) / max_w) as f32)
            })
            .unzip()
    }
}

/// Per-row n-step accumulation (Sutton 1988; Rainbow's multi-step targets): each row's last
/// `n` steps wait here until they can be folded into `R = sum_k gamma^k r_k` with discount
/// `gamma^n`, or until the episode ends (discount 0).
#[derive(Debug)]
pub struct NStep {
    n: usize,
    gamma: f32,
    rows: Vec<Pending>,
}

#[derive(Debug)]
struct Pending {
    obs: ObsRows,
    actions: Vec<i32>,
    rewards: Vec<f32>,
}

impl NStep {
    pub fn new(n: usize, gamma: f32, rows: usize, dims: ObsDims) -> NStep {
        let pending = (0..rows)
            .map(|_| Pending {
                obs: ObsRows::new(dims),
                actions: Vec::new(),
                rewards: Vec::new(),
            })
            .collect();
        NStep {
            n: n.max(1),
            gamma,
            rows: pending,
        }
    }

    /// Record row `row`'s step (its observation, action, reward, how it ended the episode and
    /// the observation after it: row `next.1` of `next.0`) and move every transition that is
    /// complete into `replay`. After a truncation `next` is the observation the episode ended
    /// on, and the pending transitions bootstrap from it (discount `gamma^k` for `k` steps
    /// folded) instead of ending with discount 0.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        row: usize,
        obs: &ObsRows,
        action: &[i32],
        reward: f32,
        end: StepEnd,
        next: (&ObsRows, usize),
        replay: &mut Replay,
    ) {
        let (n, gamma) = (self.n, self.gamma);
        let p = &mut self.rows[row];
        p.obs.push_row_of(obs, row);
        p.actions.extend_from_slice(action);
        p.rewards.push(reward);
        let a = action.len();
        let emit = |p: &Pending, k: usize, discount: f32, replay: &mut Replay| {
            let ret = p.rewards[k..]
                .iter()
                .rev()
                .fold(0.0f32, |acc, &r| r + gamma * acc);
            replay.push(
                &p.obs,
                k,
                &p.actions[k * a..(k + 1) * a],
                ret,
                discount,
                next.0,
                next.1,
            );
        };
        if end != StepEnd::Continues {
            let len = p.rewards.len();
            for k in 0..len {
                let discount = match end {
                    StepEnd::Truncated => gamma.powi((len - k) as i32),
                    _ => 0.0,
                };
                emit(p, k, discount, replay);
            }
            p.obs.clear();
            p.actions.clear();
            p.rewards.clear();
        } else if p.rewards.len() == n {
            emit(p, 0, gamma.powi(n as i32), replay);
            p.obs.drop_first();
            p.actions.drain(..a);
            p.rewards.remove(0);
        }
    }
}

/// How a row's step left its episode, for [`NStep::push`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepEnd {
    /// The episode goes on.
    Continues,
    /// A real end: nothing follows, the target does not bootstrap.
    Terminated,
    /// Cut by a time limit: the target bootstraps from the final observation.
    Truncated,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dims() -> ObsDims {
        ObsDims {
            planes: [0, 0, 0],
            planes_f32: false,
            vector: 1,
            mask: 1,
        }
    }

    fn row(v: f32) -> ObsRows {
        let mut o = ObsRows::new(dims());
        o.vector.push(v);
        o.mask.push(1);
        o.rows = 1;
        o
    }

    /// Protects n-step folding: rewards are discounted and summed, the discount is gamma^n while
    /// the episode goes on and 0 at its end, and every step of a finished episode is kept.
    #[test]
    fn n_step_transitions_fold_rewards_and_flush_at_the_end() {
        let mut replay = Replay::uniform(dims(), 1, 16);
        let mut ns = NStep::new(2, 0.5, 1, dims());
        // `push` reads row `row` (here 0) of the batch-wide obs and next obs.
        let wide = row;
        ns.push(
            0,
            &wide(0.0),
            &[0],
            1.0,
            StepEnd::Continues,
            (&wide(1.0), 0),
            &mut replay,
        );
        assert_eq!(replay.len(), 0);
        ns.push(
            0,
            &wide(1.0),
            &[1],
            2.0,
            StepEnd::Continues,
            (&wide(2.0), 0),
            &mut replay,
        );
        assert_eq!(replay.len(), 1);
        ns.push(
            0,
            &wide(2.0),
            &[2],
            4.0,
            StepEnd::Terminated,
            (&wide(9.0), 0),
            &mut replay,
        );
        assert_eq!(replay.len(), 3);
        assert_eq!(replay.rewards, vec![1.0 + 0.5 * 2.0, 2.0 + 0.5 * 4.0, 4.0]);
        assert_eq!(replay.discounts, vec![0.25, 0.0, 0.0]);
        assert_eq!(replay.obs.rows.vector, vec![0.0, 1.0, 2.0]);
        assert_eq!(replay.next_obs.rows.vector[0], 2.0);
    }

    /// Protects bootstrapping past a time limit: a truncated episode flushes its window like
    /// an end, but each transition keeps `gamma^k` for its `k` folded steps and bootstraps
    /// from the final observation it was given, not from the next episode's first.
    #[test]
    fn a_truncated_window_bootstraps_from_the_final_observation() {
        let mut replay = Replay::uniform(dims(), 1, 16);
        let mut ns = NStep::new(3, 0.5, 1, dims());
        ns.push(
            0,
            &row(0.0),
            &[0],
            1.0,
            StepEnd::Continues,
            (&row(1.0), 0),
            &mut replay,
        );
        ns.push(
            0,
            &row(1.0),
            &[1],
            2.0,
            StepEnd::Truncated,
            (&row(7.0), 0),
            &mut replay,
        );
        assert_eq!(replay.len(), 2);
        assert_eq!(replay.rewards, vec![1.0 + 0.5 * 2.0, 2.0]);
        assert_eq!(replay.discounts, vec![0.25, 0.5]);
        assert_eq!(replay.next_obs.rows.vector, vec![7.0, 7.0]);
        // The window starts afresh: the next step folds nothing from before the cut.
        ns.push(
            0,
            &row(20.0),
            &[0],
            8.0,
            StepEnd::Terminated,
            (&row(21.0), 0),
            &mut replay,
        );
        assert_eq!(replay.rewards[2], 8.0);
        assert_eq!(replay.discounts[2], 0.0);
    }

    /// Protects n-step returns at episode boundaries with several rows: one row's episode end
    /// flushes only that row (each pending step keeps the rewards up to the end, discount 0),
    /// the other row's window is untouched, and the row that ended starts a fresh window, so
    /// no transition ever folds rewards or a next observation from two episodes.
    #[test]
    fn n_step_windows_never_cross_an_episode_end() {
        let two = |a: f32, b: f32| {
            let mut o = ObsRows::new(dims());
            o.vector.extend([a, b]);
            o.mask.extend([1, 1]);
            o.rows = 2;
            o
        };
        let mut replay = Replay::uniform(dims(), 1, 16);
        let mut ns = NStep::new(3, 0.5, 2, dims());
        let step = |ns: &mut NStep,
                    replay: &mut Replay,
                    obs: &ObsRows,
                    r: [f32; 2],
                    done: [bool; 2],
                    next: &ObsRows| {
            for row in 0..2 {
                let end = if done[row] {
                    StepEnd::Terminated
                } else {
                    StepEnd::Continues
                };
                ns.push(row, obs, &[row as i32], r[row], end, (next, row), replay);
            }
        };
        // Row 0 plays 0 -> 1 and ends (reward 4); row 1 plays 10 -> 11 -> 12 -> 13.
        step(
            &mut ns,
            &mut replay,
            &two(0.0, 10.0),
            [1.0, 1.0],
            [false, false],
            &two(1.0, 11.0),
        );
        step(
            &mut ns,
            &mut replay,
            &two(1.0, 11.0),
            [4.0, 1.0],
            [true, false],
            &two(50.0, 12.0),
        );
        assert_eq!(
            replay.len(),
            2,
            "row 0 flushed its two steps, row 1 still waits"
        );
        assert_eq!(replay.rewards, vec![1.0 + 0.5 * 4.0, 4.0]);
        assert_eq!(replay.discounts, vec![0.0, 0.0]);
        assert_eq!(replay.obs.rows.vector, vec![0.0, 1.0]);
        // Row 0's new episode starts from the reset observation 50.
        step(
            &mut ns,
            &mut replay,
            &two(50.0, 12.0),
            [2.0, 1.0],
            [false, false],
            &two(51.0, 13.0),
        );
        assert_eq!(replay.len(), 3, "row 1's first window of 3 is complete");
        assert_eq!(replay.obs.rows.vector[2], 10.0);
        assert_eq!(replay.rewards[2], 1.0 + 0.5 + 0.25);
        assert_eq!(replay.discounts[2], 0.125);
        assert_eq!(replay.next_obs.rows.vector[2], 13.0);
        step(
            &mut ns,
            &mut replay,
            &two(51.0, 13.0),
            [0.0, 0.0],
            [false, false],
            &two(52.0, 14.0),
        );
        step(
            &mut ns,
            &mut replay,
            &two(52.0, 14.0),
            [0.0, 0.0],
            [false, false],
            &two(53.0, 15.0),
        );
        // Row 0's first window after the reset begins at 50, not at a pre-reset observation.
        let i = (0..replay.len())
            .find(|&i| replay.actions[i] == 0 && replay.obs.rows.vector[i] >= 50.0)
            .expect("row 0's post-reset window");
        assert_eq!(replay.obs.rows.vector[i], 50.0);
        assert_eq!(replay.rewards[i], 2.0);
        assert_eq!(replay.next_obs.rows.vector[i], 53.0);
    }

    /// Protects prioritised sampling: draws follow priority^alpha, the ring overwrites the
    /// oldest entry, and importance weights are at most 1 with the rarest item at 1.
    #[test]
    fn prioritised_sampling_follows_priorities() {
        let mut replay = Replay::prioritized(dims(), 1, 4, 1.0);
        for i in 0..5 {
            replay.push(&row(i as f32), 0, &[i], 0.0, 0.0, &row(0.0), 0);
        }
        assert_eq!(replay.len(), 4);
        assert_eq!(
            replay.obs.rows.vector,
            vec![4.0, 1.0, 2.0, 3.0],
            "slot 0 overwritten"
        );
        replay.update_priorities(&[0, 1, 2, 3], &[1.0, 1.0, 1.0, 7.0]);
        let mut rng = Rng::seed(5);
        let s = replay.sample(1000, 1.0, &mut rng);
        let heavy = s.index.iter().filter(|&&i| i == 3).count();
        assert!((heavy as f64 / 1000.0 - 0.7).abs() < 0.05, "{heavy}");
        let w3 = s.weights[s.index.iter().position(|&i| i == 3).unwrap()];
        let w0 = s.weights[s.index.iter().position(|&i| i != 3).unwrap()];
        assert!(
            (w0 - 1.0).abs() < 1e-6 && (w3 - 1.0 / 7.0).abs() < 1e-5,
            "{w0} {w3}"
        );
    }
}
