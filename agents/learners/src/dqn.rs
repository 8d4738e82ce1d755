//! DQN (Mnih et al. 2015, "Human-level control through deep reinforcement learning") with the
//! double-Q target (van Hasselt et al. 2016): the online network picks the next action, the
//! target network values it. CleanRL `dqn_atari.py` structure: epsilon-greedy acting with a
//! linear schedule, a replay buffer, one gradient step every `train_frequency` env steps after
//! `learning_starts`, a target network refreshed every `target_network_frequency` env steps.
//! The TD loss is Huber (the paper's error clipping). Exploration and every max over actions
//! are restricted to legal actions. A MultiDiscrete action gets one Q head per branch and the
//! branches share the mean target (action branching, Tavakoli et al. 2018); with one component
//! this is plain DQN.

use bot_host_nn::checkpoint::Checkpoint;
use bot_host_nn::dist::{branch_argmax, branch_offsets};
use bot_host_nn::{ActionSpace, NetConfig, QConfig, QNetwork};
use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use tch::{Kind, Reduction, Tensor, nn};

use crate::LearnError;
use crate::algorithm::{ModelFree, Play, Setup};
use crate::envs::Workers;
use crate::hyper::Hyper;
use crate::nets::{Learn, Nets, plumbing};
use crate::offpolicy::{Experience, Minibatch, Schedule, act_on_q, linear, q_networks};
use crate::onpolicy::to_host;
use crate::run::Ctx;

/// DQN in the registry; its agent plays epsilon-greedy with the paper's evaluation 0.05.
pub static DQN: ModelFree = ModelFree {
    name: "dqn",
    defaults: DqnHyper::defaults,
    build: |s| Ok(Box::new(Dqn::new(s)?)),
    play: Play::Q {
        network,
        epsilon: 0.05,
    },
};

/// Defaults: CleanRL `dqn_atari.py`, except `buffer_size` (1e6 there; observations here are
/// stored whole, without frame-stack sharing, so 1e5 keeps memory in bounds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DqnHyper {
    /// Replay capacity in transitions (1e5).
    pub buffer_size: usize,
    /// Adam learning rate (1e-4) and epsilon (1e-8, PyTorch's default).
    pub learning_rate: f64,
    pub adam_eps: f64,
    /// Discount (0.99).
    pub gamma: f64,
    /// Target update rate: 1.0 is a hard copy (1.0).
    pub tau: f64,
    /// Env steps between target updates (1000).
    pub target_network_frequency: u64,
    /// Minibatch size (32).
    pub batch_size: usize,
    /// Epsilon from `start_e` (1.0) to `end_e` (0.01) over `exploration_fraction` (0.1) of the run.
    pub start_e: f64,
    pub end_e: f64,
    pub exploration_fraction: f64,
    /// Transitions in replay before learning starts (80000).
    pub learning_starts: u64,
    /// Env steps per gradient step (4).
    pub train_frequency: f64,
    /// Double-Q target (true).
    pub double: bool,
    /// Optional global gradient-norm clip (off, as in CleanRL).
    pub max_grad_norm: Option<f64>,
    #[serde(flatten)]
    pub net: NetConfig,
}

impl Default for DqnHyper {
    fn default() -> Self {
        DqnHyper {
            buffer_size: 100_000,
            learning_rate: 1e-4,
            adam_eps: 1e-8,
            gamma: 0.99,
            tau: 1.0,
            target_network_frequency: 1000,
            batch_size: 32,
            start_e: 1.0,
            end_e: 0.01,
            exploration_fraction: 0.1,
            learning_starts: 80_000,
            train_frequency: 4.0,
            double: true,
            max_grad_norm: None,
            net: NetConfig::default(),
        }
    }
}

impl Hyper for DqnHyper {
    const ALGORITHM: &'static str = "dqn";

    fn checks(&self) -> Vec<(bool, &'static str)> {
        vec![
            (
                self.batch_size > 0 && self.buffer_size > 0,
                "batch_size and buffer_size must be at least 1",
            ),
            (
                self.train_frequency > 0.0,
                "train_frequency must be positive",
            ),
            ((0.0..=1.0).contains(&self.tau), "tau must be in [0, 1]"),
        ]
    }
}

/// The TD target of a minibatch, `[B]`: `r + discount * Q_target(s', a*)`, where `a*` is, per
/// branch, the legal value of highest `next_online` score (double Q; van Hasselt et al. 2016)
/// or, without `next_online`, of highest `next_target` score (the 2015 max). Legality is the
/// NEXT state's mask. The branches of a MultiDiscrete action share the mean of their values
/// (Tavakoli et al. 2018). `next_online`, `next_target` and `next_mask` are `[B, L]`; a row
/// whose episode ended has `discount = 0`, so its target is its reward whatever `s'` holds.
pub(crate) fn td_target(
    next_online: Option<&Tensor>,
    next_target: &Tensor,
    next_mask: &Tensor,
    rewards: &Tensor,
    discounts: &Tensor,
    space: &ActionSpace,
) -> Tensor {
    let (_, idx) = branch_argmax(next_online.unwrap_or(next_target), next_mask, space);
    let next_q = next_target
        .gather(1, &idx, false)
        .mean_dim(1, false, Kind::Float);
    rewards + discounts * next_q
}

const Q: QConfig = QConfig {
    dueling: false,
    noisy_sigma0: None,
    atoms: 1,
};

/// The Q network for a spec from stored hyperparameters (what `load_agent` rebuilds).
fn network(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    stored: &Value,
) -> Result<(QNetwork, Option<Tensor>), LearnError> {
    let h = DqnHyper::from_overrides(&stored.as_object().cloned().unwrap_or_default())?;
    Ok((
        QNetwork::new(&(vs.root() / "model"), spec, &h.net, Q)?,
        None,
    ))
}

struct Dqn {
    h: DqnHyper,
    nets: Nets,
    q: QNetwork,
    target: QNetwork,
    workers: Workers,
    exp: Experience,
    diag: [f64; 3],
}

impl Dqn {
    fn new(s: Setup<'_>) -> Result<Dqn, LearnError> {
        let h = DqnHyper::from_overrides(s.hyper)?;
        let (nets, q, target) =
            q_networks(s.spec, &h.net, Q, (h.learning_rate, h.adam_eps), s.device)?;
        let workers = Workers::start(s.envs, s.spec, s.seed)?;
        let schedule = Schedule::new(h.learning_starts, h.buffer_size, h.batch_size);
        let (rows, gamma) = (workers.rows, h.gamma as f32);
        let exp = Experience::new(s.spec, rows, h.buffer_size, None, 1, gamma, schedule);
        Ok(Dqn {
            h,
            nets,
            q,
            target,
            workers,
            exp,
            diag: [f64::NAN; 3],
        })
    }

    fn train_step(&mut self, ctx: &mut Ctx) {
        let h = &self.h;
        let space = &self.q.space;
        let s = self.exp.replay.sample(h.batch_size, 0.0, &mut ctx.rng);
        let mb = Minibatch::new(&s, space.action_len(), ctx.device);
        let td_target = tch::no_grad(|| {
            let next_t = self.target.forward(&mb.next_obs).squeeze_dim(-1);
            let next_online = h
                .double
                .then(|| self.q.forward(&mb.next_obs).squeeze_dim(-1));
            td_target(
                next_online.as_ref(),
                &next_t,
                &mb.next_obs.mask,
                &mb.rewards,
                &mb.discounts,
                space,
            )
        });
        let idx = &mb.actions + branch_offsets(space, ctx.device);
        let q_taken = self
            .q
            .forward(&mb.obs)
            .squeeze_dim(-1)
            .gather(1, &idx, false);
        let td_target = td_target.unsqueeze(1).expand_as(&q_taken);
        let loss = q_taken.smooth_l1_loss(&td_target, Reduction::Mean, 1.0);
        self.nets.opt.backward_step(&loss, h.max_grad_norm);
        ctx.updates += 1;
        self.diag[0] = f64::try_from(&loss).unwrap_or(f64::NAN);
        self.diag[1] = f64::try_from(q_taken.mean(Kind::Float)).unwrap_or(f64::NAN);
    }
}

impl Learn for Dqn {
    type Hyper = DqnHyper;
    const DIAGNOSTICS: &'static [&'static str] = &["td_loss", "q_values", "epsilon"];
    plumbing!();

    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        let eps = linear(
            h.start_e,
            h.end_e,
            h.exploration_fraction * ctx.total_steps as f64,
            ctx.env_steps as f64,
        );
        // Act epsilon-greedily among legal actions.
        let q = tch::no_grad(|| to_host(&self.q.forward(&self.workers.obs.to_tensors(ctx.device))));
        let obs = &self.workers.obs;
        let actions = act_on_q(&q, obs, &self.q.space, &mut ctx.rng, |rng| rng.unit() < eps);
        // Store the step, then learn.
        let every = (h.train_frequency, h.target_network_frequency);
        let due = self.exp.step(&mut self.workers, &actions, ctx, every)?;
        for _ in 0..due.steps {
            self.train_step(ctx);
        }
        if due.target {
            self.nets.update_target(self.h.tau)?;
        }
        self.diag[2] = eps;
        Ok(())
    }

    fn resumed(&mut self, ckpt: &Checkpoint) {
        self.exp.schedule.resume(ckpt.meta.env_steps);
    }

    #[cfg(test)]
    fn net(&mut self) -> crate::agent::Net<'_> {
        crate::agent::Net::Q(&mut self.q, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space(nvec: &[i64]) -> ActionSpace {
        let offsets = nvec
            .iter()
            .scan(0, |acc, &n| {
                *acc += n;
                Some(*acc - n)
            })
            .collect();
        ActionSpace {
            nvec: nvec.to_vec(),
            cells: 1,
            per_cell: false,
            offsets,
        }
    }

    fn t2(v: &[f32], cols: i64) -> Tensor {
        Tensor::from_slice(v).view([-1, cols])
    }

    fn mask(v: &[u8], cols: i64) -> Tensor {
        Tensor::from_slice(v).view([-1, cols]).to_kind(Kind::Bool)
    }

    /// Protects the double-Q target: the online net picks a* among the NEXT state's legal
    /// actions (never the masked best), the target net values it, an ended episode's row is its
    /// reward alone, and without double Q the target net's own legal max is used.
    #[test]
    fn double_q_target_on_a_hand_made_batch() {
        let sp = space(&[3]);
        let online = t2(&[1., 5., 2., 0., 0., 9., 7., 1., 1.], 3);
        let target = t2(&[40., 20., 30., 5., 6., 7., 100., -50., 100.], 3);
        let m = mask(&[1, 0, 1, 1, 1, 1, 0, 1, 0], 3);
        let r = Tensor::from_slice(&[0.5f32, 0.0, -1.0]);
        let d = Tensor::from_slice(&[0.9f32, 0.99, 0.0]);
        let got = Vec::<f32>::try_from(td_target(Some(&online), &target, &m, &r, &d, &sp)).unwrap();
        // Row 0: online's legal best is action 2 (the masked action 1 scores higher), valued 30
        // by the target net. Row 1: action 2, valued 7. Row 2: ended, so the reward only.
        let want = [0.5 + 0.9 * 30.0, 0.99 * 7.0, -1.0];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-5, "double Q: got {got:?}, want {want:?}");
        }
        let plain = Vec::<f32>::try_from(td_target(None, &target, &m, &r, &d, &sp)).unwrap();
        let want = [0.5 + 0.9 * 40.0, 0.99 * 7.0, -1.0];
        for (g, w) in plain.iter().zip(want) {
            assert!((g - w).abs() < 1e-5, "max Q: got {plain:?}, want {want:?}");
        }
    }

    /// Protects action branching: each branch takes its own legal argmax and the target is the
    /// mean of the branch values.
    #[test]
    fn branches_share_the_mean_of_their_next_values() {
        let sp = space(&[2, 2]);
        let online = t2(&[1., 2., 3., 0.], 4);
        let target = t2(&[10., 20., 30., 40.], 4);
        let m = mask(&[1, 1, 1, 1], 4);
        let r = Tensor::from_slice(&[1.0f32]);
        let d = Tensor::from_slice(&[0.5f32]);
        let got = f64::try_from(td_target(Some(&online), &target, &m, &r, &d, &sp)).unwrap();
        assert!(
            (got - (1.0 + 0.5 * (20.0 + 30.0) / 2.0)).abs() < 1e-5,
            "{got}"
        );
    }
}
