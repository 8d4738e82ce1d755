//! What the replay-based learners (DQN, Rainbow) share: their online and target networks,
//! acting on Q values, storing every row's step in replay through n-step accumulation, when
//! to learn and refresh the target ([`Schedule`]), turning a sampled minibatch into tensors,
//! and CleanRL's linear schedule.

use bot_host_nn::dist::argmax_row;
use bot_host_nn::obs::{Obs, ObsDims, ObsRows};
use bot_host_nn::replay::{NStep, Replay, Sample, StepEnd};
use bot_host_nn::{ActionSpace, NetConfig, Optimizer, QConfig, QNetwork};
use bot_host_policy::random::sample_legal;
use bot_host_sdk::{EnvSpec, Rng};
use tch::{Device, Kind, Tensor, nn};

use crate::nets::Nets;

use crate::LearnError;
use crate::envs::Workers;
use crate::run::Ctx;

/// The online Q network `model` (trained by Adam with `lr` and `eps`) and its target copy.
pub(crate) fn q_networks(
    spec: &EnvSpec,
    net: &NetConfig,
    q: QConfig,
    lr_eps: (f64, f64),
    device: Device,
) -> Result<(Nets, QNetwork, QNetwork), LearnError> {
    let vs = nn::VarStore::new(device);
    let online = QNetwork::new(&(vs.root() / "model"), spec, net, q)?;
    let target_vs = nn::VarStore::new(device);
    let target = QNetwork::new(&(target_vs.root() / "model"), spec, net, q)?;
    let opt = Optimizer::adam(&vs, lr_eps.0, lr_eps.1);
    Ok((Nets::new(vs, Some(target_vs), opt)?, online, target))
}

/// One action per row: a uniformly drawn legal one where `explore` says so (it may draw from
/// the stream it is given), else the legal one of highest score in `q` (`[rows * L]`).
pub(crate) fn act_on_q(
    q: &[f32],
    obs: &ObsRows,
    space: &ActionSpace,
    rng: &mut Rng,
    mut explore: impl FnMut(&mut Rng) -> bool,
) -> Vec<i32> {
    let (l, a) = (space.logits_len(), space.action_len());
    let nvec: Vec<u32> = space.nvec.iter().map(|&n| n as u32).collect();
    let mut actions = vec![0i32; obs.rows * a];
    for r in 0..obs.rows {
        let (mask, out) = (obs.mask_row(r), &mut actions[r * a..(r + 1) * a]);
        if explore(rng) {
            sample_legal(&nvec, mask, rng, out);
        } else {
            argmax_row(&q[r * l..(r + 1) * l], mask, space, out);
        }
    }
    actions
}

/// When a replay learner learns: once replay holds `learning_starts` transitions (at most its
/// capacity, at least a minibatch), one gradient step per `train_frequency` env steps
/// (fractions carry over), and a target update every `target_network_frequency` env steps.
pub(crate) struct Schedule {
    warm: usize,
    due: f64,
    last_target: u64,
}

/// What is due after a vector step.
pub(crate) struct Due {
    /// Replay is warm.
    pub learning: bool,
    pub steps: usize,
    pub target: bool,
}

impl Schedule {
    pub fn new(learning_starts: u64, buffer_size: usize, batch_size: usize) -> Schedule {
        Schedule {
            warm: (learning_starts.min(buffer_size as u64) as usize).max(batch_size),
            due: 0.0,
            last_target: 0,
        }
    }

    /// Whether replay of `len` transitions is still too small to learn from.
    pub fn warming(&self, len: usize) -> bool {
        len < self.warm
    }

    /// Due after a vector step of `rows` rows that brought the run to `env_steps` and replay
    /// to `len` transitions.
    pub fn due(
        &mut self,
        len: usize,
        rows: usize,
        env_steps: u64,
        train_frequency: f64,
        target_frequency: u64,
    ) -> Due {
        if self.warming(len) {
            return Due {
                learning: false,
                steps: 0,
                target: false,
            };
        }
        let steps = steps_due(&mut self.due, rows, train_frequency);
        let f = target_frequency.max(1);
        let target = env_steps / f > self.last_target / f;
        if target {
            self.last_target = env_steps;
        }
        Due {
            learning: true,
            steps,
            target,
        }
    }

    /// Resume at `env_steps` (the target was last refreshed before them).
    pub fn resume(&mut self, env_steps: u64) {
        self.last_target = env_steps;
    }
}

/// Replay with its n-step front end and its [`Schedule`].
pub(crate) struct Experience {
    pub replay: Replay,
    pub schedule: Schedule,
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
        schedule: Schedule,
    ) -> Experience {
        let dims = ObsDims::new(spec);
        let a = spec.action.len();
        let replay = match per_alpha {
            Some(alpha) => Replay::prioritized(dims, a, capacity, alpha),
            None => Replay::uniform(dims, a, capacity),
        };
        Experience {
            replay,
            schedule,
            nstep: NStep::new(n, gamma, rows, dims),
            prev: ObsRows::new(dims),
            action_len: a,
        }
    }

    /// Whether replay is still too small to learn from.
    pub fn warming(&self) -> bool {
        self.schedule.warming(self.replay.len())
    }

    /// Step the workers with `actions`, store every row's transition, and say what learning
    /// is due (at one gradient step per `train_frequency` env steps, a target update every
    /// `target_frequency`). A row whose episode was truncated bootstraps from the observation
    /// it ended on (the workers' final observations), not from the next episode's first.
    pub fn step(
        &mut self,
        workers: &mut Workers,
        actions: &[i32],
        ctx: &mut Ctx,
        (train_frequency, target_frequency): (f64, u64),
    ) -> Result<Due, LearnError> {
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
        let (len, rows) = (self.replay.len(), workers.rows);
        let due = self
            .schedule
            .due(len, rows, ctx.env_steps, train_frequency, target_frequency);
        Ok(due)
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
fn steps_due(due: &mut f64, rows: usize, train_frequency: f64) -> usize {
    *due += rows as f64 / train_frequency.max(1e-9);
    let n = due.floor();
    *due -= n;
    n as usize
}
