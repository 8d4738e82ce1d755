//! What the replay-based learners (DQN, Rainbow) share: storing every row's step in replay
//! through n-step accumulation, turning a sampled minibatch into tensors, and CleanRL's linear
//! schedule.

use bot_host_nn::obs::{Obs, ObsDims, ObsRows};
use bot_host_nn::replay::{NStep, Replay, Sample, StepEnd};
use bot_host_sdk::EnvSpec;
use tch::{Device, Kind, Tensor};

use crate::LearnError;
use crate::envs::Workers;
use crate::run::Ctx;

/// Replay with its n-step front end.
pub(crate) struct Experience {
    pub replay: Replay,
    nstep: NStep,
    prev: ObsRows,
    action_len: usize,
}

impl Experience {
    pub fn new(
        spec: &EnvSpec,
        rows: usize,
        capacity: usize,
        per_alpha: Option<f64>,
        n: usize,
        gamma: f32,
    ) -> Experience {
        let dims = ObsDims::new(spec);
        let a = spec.action.len();
        let replay = match per_alpha {
            Some(alpha) => Replay::prioritized(dims, a, capacity, alpha),
            None => Replay::uniform(dims, a, capacity),
        };
        Experience {
            replay,
            nstep: NStep::new(n, gamma, rows, dims),
            prev: ObsRows::new(dims),
            action_len: a,
        }
    }

    /// Step the workers with `actions` and store every row's transition. A row whose episode
    /// was truncated bootstraps from the observation it ended on (the workers' final
    /// observations), not from the next episode's first.
    pub fn step(
        &mut self,
        workers: &mut Workers,
        actions: &[i32],
        ctx: &mut Ctx,
    ) -> Result<(), LearnError> {
        self.prev.copy_from(&workers.obs);
        workers.step(actions)?;
        ctx.record(&workers.costs, &workers.episodes);
        let a = self.action_len;
        let mut truncated = workers.truncated_rows.iter().enumerate().peekable();
        for r in 0..workers.rows {
            let (end, next) = match truncated.next_if(|&(_, &t)| t == r) {
                Some((k, _)) => (StepEnd::Truncated, (&workers.final_obs, k)),
                None if workers.dones[r] > 0.0 => (StepEnd::Terminated, (&workers.obs, r)),
                None => (StepEnd::Continues, (&workers.obs, r)),
            };
            let act = &actions[r * a..(r + 1) * a];
            self.nstep.push(
                r,
                &self.prev,
                act,
                workers.rewards[r],
                end,
                next,
                &mut self.replay,
            );
        }
        Ok(())
    }
}

/// A sampled minibatch on the device.
pub(crate) struct Minibatch {
    pub obs: Obs,
    pub next_obs: Obs,
    /// `[B, K]` i64 branch values.
    pub actions: Tensor,
    pub rewards: Tensor,
    pub discounts: Tensor,
    pub weights: Tensor,
}

impl Minibatch {
    pub fn new(s: &Sample, action_len: usize, device: Device) -> Minibatch {
        let b = s.rewards.len() as i64;
        let t = |v: &[f32]| Tensor::from_slice(v).to_device(device);
        Minibatch {
            obs: s.obs.to_tensors(device),
            next_obs: s.next_obs.to_tensors(device),
            actions: Tensor::from_slice(&s.actions)
                .to_kind(Kind::Int64)
                .view([b, action_len as i64])
                .to_device(device),
            rewards: t(&s.rewards),
            discounts: t(&s.discounts),
            weights: t(&s.weights),
        }
    }
}

/// CleanRL's `linear_schedule`: from `start` to `end` over `duration` steps, then `end`.
pub(crate) fn linear(start: f64, end: f64, duration: f64, t: f64) -> f64 {
    let slope = (end - start) / duration.max(1.0);
    (slope * t + start).max(end.min(start)).min(end.max(start))
}

/// Gradient steps due after a vector step of `rows` rows at one step per `train_frequency`
/// env steps (fractions carry over in `due`).
pub(crate) fn steps_due(due: &mut f64, rows: usize, train_frequency: f64) -> usize {
    *due += rows as f64 / train_frequency.max(1e-9);
    let n = due.floor();
    *due -= n;
    n as usize
}
