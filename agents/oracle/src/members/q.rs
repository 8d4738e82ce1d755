//! The value-based members on imagined rollouts: DQN (Mnih et al. 2015, double-Q targets of van
//! Hasselt et al. 2016, Huber loss, a target network refreshed every `target_every` updates;
//! epsilon-greedy in imagination) and Rainbow (Hessel et al. 2018 without prioritised replay,
//! which has no meaning on fresh imagined batches: C51 over `atoms` on [v_min, v_max], n-step
//! returns along the imagined rollout, dueling streams, noisy layers, double-Q targets).
//! MultiDiscrete actions get one head per branch (action branching), the loss averaged over
//! branches, as in `bot-host-learners`.

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::dist::{MaskedCategorical, branch_argmax, branch_offsets};
use bot_host_nn::{NnError, Optimizer, QConfig, QNetwork, returns, target};
use bot_host_sdk::EnvSpec;
use tch::{Kind, Tensor, nn};

use super::ac::net_config;
use super::{Member, latent_obs, sample_branches, uniform_legal};
use crate::hyper::OracleHyper;
use crate::imagine::Imagined;

/// The gradient-norm clip of the value members (Kaixhin/Rainbow's 10; the policy members use
/// `actor_grad_clip`).
pub const Q_GRAD_CLIP: f64 = 10.0;

#[derive(Debug)]
pub struct QMember {
    rainbow: bool,
    name: &'static str,
    vs: nn::VarStore,
    net: QNetwork,
    target: Option<(nn::VarStore, QNetwork)>,
    support: Tensor,
    opt: Option<Optimizer>,
    updates: u64,
    h: OracleHyper,
}

impl QMember {
    pub fn new(
        rainbow: bool,
        latent: &EnvSpec,
        h: &OracleHyper,
        device: tch::Device,
        train: bool,
    ) -> Result<QMember, NnError> {
        let name = if rainbow { "rainbow" } else { "dqn" };
        let q = QConfig {
            dueling: rainbow,
            noisy_sigma0: rainbow.then_some(h.noisy_sigma0),
            atoms: if rainbow { h.atoms } else { 1 },
        };
        let cfg = net_config(h);
        let vs = nn::VarStore::new(device);
        let net = QNetwork::new(&(vs.root() / name), latent, &cfg, q)?;
        let target = if train {
            let mut tvs = nn::VarStore::new(device);
            let t = QNetwork::new(&(tvs.root() / name), latent, &cfg, q)?;
            target::update(&tvs, &vs, 1.0)?;
            tvs.freeze();
            Some((tvs, t))
        } else {
            None
        };
        Ok(QMember {
            rainbow,
            name,
            opt: train.then(|| Optimizer::adam(&vs, h.actor_lr, 1e-5)),
            vs,
            net,
            target,
            support: Tensor::linspace(h.v_min, h.v_max, h.atoms, (Kind::Float, device)),
            updates: 0,
            h: h.clone(),
        })
    }

    /// Q values per logit `[B, L]` (expected values for C51).
    fn q_values(&self, net: &QNetwork, feat: &Tensor, mask: &Tensor) -> Tensor {
        let out = net.forward(&latent_obs(feat, mask));
        if self.rainbow {
            (out.softmax(-1, Kind::Float) * &self.support).sum_dim_intlist(-1, false, Kind::Float)
        } else {
            out.squeeze_dim(-1)
        }
    }

    /// n-step rewards, discounts and bootstrap indices along the horizon: `[H, N]`, `[H, N]`,
    /// `[H]` (index into `feats`).
    fn n_step(&self, t: &Imagined, n: usize) -> (Tensor, Tensor, Tensor) {
        let hz = t.horizon();
        let rn = t.rewards.zeros_like();
        let dn = t.rewards.ones_like();
        for i in 0..(n as i64).min(hz) {
            let len = hz - i;
            let add = dn.narrow(0, 0, len) * t.rewards.narrow(0, i, len);
            let _ = rn.narrow(0, 0, len).g_add_(&add);
            let _ = dn.narrow(0, 0, len).g_mul_(&t.discounts.narrow(0, i, len));
        }
        let boot: Vec<i64> = (0..hz).map(|k| (k + n as i64).min(hz)).collect();
        let boot = Tensor::from_slice(&boot).to_device(t.rewards.device());
        (rn, dn, boot)
    }
}

impl Member for QMember {
    fn name(&self) -> &'static str {
        self.name
    }

    fn pi(&self, feat: &Tensor, mask: &Tensor) -> Tensor {
        let q = self.q_values(&self.net, feat, mask) / self.h.q_temperature;
        MaskedCategorical::new(&q, mask, &self.net.space).probs()
    }

    fn imagine_act(&mut self, feat: &Tensor, mask: &Tensor) -> (Tensor, Tensor) {
        if self.rainbow {
            self.net.reset_noise();
        }
        let space = &self.net.space;
        let (greedy, _) = branch_argmax(&self.q_values(&self.net, feat, mask), mask, space);
        let b = feat.size()[0];
        let a = if !self.rainbow && self.h.dqn_epsilon > 0.0 {
            let random = sample_branches(&uniform_legal(mask, space), space);
            let explore = Tensor::rand([b, 1], (Kind::Float, feat.device())).lt(self.h.dqn_epsilon);
            random.where_self(&explore, &greedy)
        } else {
            greedy
        };
        (a, Tensor::zeros([b], (Kind::Float, feat.device())))
    }

    fn train(&mut self, t: &Imagined) -> f64 {
        let (hz, n) = (t.horizon(), t.rows());
        let space = self.net.space.clone();
        let off = branch_offsets(&space, t.masks.device());
        let k = off.size()[0];
        let nstep = if self.rainbow { self.h.n_step } else { 1 };
        let (rn, dn, boot) = self.n_step(t, nstep);
        let feats = t.feats.narrow(0, 0, hz).reshape([hz * n, -1]);
        let next = t.feats.index_select(0, &boot).reshape([hz * n, -1]);
        let mask = t.masks.narrow(0, 0, hz).reshape([hz * n, -1]);
        let next_mask = t.masks.index_select(0, &boot).reshape([hz * n, -1]);
        let idx = t.actions.view([hz * n, k]) + &off;
        let (rn, dn) = (rn.view([-1]), dn.view([-1]));
        let w = t.weights.view([-1]);
        if self.rainbow {
            self.net.reset_noise();
        }
        let out = self.net.forward(&latent_obs(&feats, &mask));
        let Some((_, tnet)) = &mut self.target else {
            return f64::NAN;
        };
        let per_row = if self.rainbow {
            let atoms = self.h.atoms;
            let g = |x: &Tensor, i: &Tensor| {
                x.gather(1, &i.unsqueeze(2).expand([hz * n, k, atoms], false), false)
            };
            let log_p = g(&out.log_softmax(-1, Kind::Float), &idx);
            let m = tch::no_grad(|| {
                let qn = (self
                    .net
                    .forward(&latent_obs(&next, &next_mask))
                    .softmax(-1, Kind::Float)
                    * &self.support)
                    .sum_dim_intlist(-1, false, Kind::Float);
                let (_, ni) = branch_argmax(&qn, &next_mask, &space);
                tnet.reset_noise();
                let pt = g(
                    &tnet
                        .forward(&latent_obs(&next, &next_mask))
                        .softmax(-1, Kind::Float),
                    &ni,
                );
                returns::c51_project(&pt, &rn, &dn, self.h.v_min, self.h.v_max)
            });
            -(m * log_p)
                .sum_dim_intlist(-1, false, Kind::Float)
                .mean_dim(1, false, Kind::Float)
        } else {
            let q = out.squeeze_dim(-1).gather(1, &idx, false);
            let y = tch::no_grad(|| {
                let qn = self
                    .net
                    .forward(&latent_obs(&next, &next_mask))
                    .squeeze_dim(-1);
                let (_, ni) = branch_argmax(&qn, &next_mask, &space);
                let qt = tnet
                    .forward(&latent_obs(&next, &next_mask))
                    .squeeze_dim(-1)
                    .gather(1, &ni, false);
                rn.unsqueeze(1) + dn.unsqueeze(1) * qt
            });
            q.huber_loss(&y, tch::Reduction::None, 1.0)
                .mean_dim(1, false, Kind::Float)
        };
        let loss = (per_row * &w).sum(Kind::Float) / w.sum(Kind::Float).clamp_min(1e-6);
        if let Some(opt) = &mut self.opt {
            opt.backward_step(&loss, Some(Q_GRAD_CLIP));
        }
        self.updates += 1;
        if let Some((tvs, _)) = &self.target
            && self.updates.is_multiple_of(self.h.target_every.max(1))
        {
            let _ = target::update(tvs, &self.vs, 1.0);
        }
        f64::try_from(&loss).unwrap_or(f64::NAN)
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.vs, "");
        if let Some((tvs, _)) = &self.target {
            s.extend(var_tensors(tvs, "target."));
        }
        if let Some(opt) = &self.opt {
            s.extend(opt.state(&format!("optim_{}.", self.name)));
        }
        s
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), NnError> {
        ckpt.load_vars(&self.vs, "")?;
        if let Some((tvs, _)) = &self.target {
            ckpt.load_vars(tvs, "target.")?;
        }
        if let Some(opt) = &mut self.opt {
            opt.load_state(&format!("optim_{}.", self.name), &ckpt.tensors)?;
        }
        Ok(())
    }

    fn set_eval(&mut self) {
        self.net.set_noise(false);
    }
}
