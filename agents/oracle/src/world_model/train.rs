//! Training the world model (seed eq. 26, 27, 29, 31; docs/oracle.md "World model"). The sequence
//! loss is `L = L_obs + reward_scale (L_rew + L_done) + kl_scale max(KL, free_nats) +
//! vq_scale L_vq + cost_scale L_cost + L_legal` (the mask head's, ours), the negative ELBO form of `L_obs + gamma L_SSM` with
//! Dreamer v1's free nats on the batch-mean KL. The optimiser around it: AdamW (Adam with
//! decoupled weight decay), unit-wise adaptive gradient clipping plus a clip at a percentile of
//! the history of gradient norms, the global clip at 100, and stochastic weight averaging with
//! a linear cyclical learning rate.

use bot_host_nn::Optimizer;
use tch::{Kind, Tensor, nn};

use super::nets::gauss_nll;
use super::{RssmState, WorldModel};
use crate::hyper::OracleHyper;
use crate::replay::SeqBatch;

/// The loss terms of one batch (host values, for metrics).
#[derive(Debug, Clone, Copy, Default)]
pub struct LossParts {
    pub total: f64,
    pub obs: f64,
    pub reward: f64,
    pub done: f64,
    pub kl: f64,
    pub vq: f64,
    pub cost: f64,
    pub legal: f64,
}

/// The loss of a batch and the posterior states of all its steps (detached, `[B * T]`,
/// batch-major), the imagination's start states.
#[derive(Debug)]
pub struct SeqLoss {
    pub loss: Tensor,
    pub parts: LossParts,
    pub starts: RssmState,
    /// Every step's latent before quantisation `[B * T, stoch]` (detached) and its code `[B * T]`.
    pub z_e: Tensor,
    pub codes: Tensor,
}

fn f(t: &Tensor) -> f64 {
    f64::try_from(t.detach()).unwrap_or(f64::NAN)
}

/// Run the posterior over a sampled batch and compute the joint loss.
pub fn sequence_loss(wm: &WorldModel, b: &SeqBatch, h: &OracleHyper) -> SeqLoss {
    let (bs, tl) = (b.batch, b.len);
    let dev = b.rewards.device();
    let x = wm.encode(&b.obs).view([bs, tl, -1]);
    let mut state = RssmState::zeros(bs, wm.deter, wm.stoch, dev);
    let mut prev = Tensor::zeros([bs, wm.space.logits_len() as i64], (Kind::Float, dev));
    let (mut kls, mut vqs, mut hs, mut cs, mut zs) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut zes, mut codes) = (vec![], vec![]);
    for t in 0..tl {
        let first = b.firsts.select(1, t);
        let keep = first.ones_like().g_sub(&first).unsqueeze(1);
        state = state.masked(&keep);
        prev *= &keep;
        let o = wm.observe(&state, &prev, &x.select(1, t), true);
        kls.push(o.post.kl(&o.prior));
        vqs.push(o.vq);
        zes.push(o.z_e.detach());
        codes.push(o.code.shallow_clone());
        hs.push(o.state.h.shallow_clone());
        cs.push(o.state.c.shallow_clone());
        zs.push(o.state.z.shallow_clone());
        prev = wm.one_hot(&b.actions.select(1, t));
        state = o.state;
    }
    let flat = |v: &[Tensor]| Tensor::stack(v, 1).view([bs * tl, -1]);
    let post = RssmState {
        h: flat(&hs),
        c: flat(&cs),
        z: flat(&zs),
    };
    let feat = WorldModel::features(&post);
    let n = (bs * tl) as f64;

    // Observation: Gaussian NLL of the normalised observation, summed per step.
    let d = wm.dec.forward(&feat);
    let mut obs = Tensor::zeros([], (Kind::Float, dev));
    if let (Some(m), Some(s)) = (&d.planes_mean, &d.planes_logstd) {
        obs += gauss_nll(&wm.norm.planes(&b.obs), m, s).sum(Kind::Float) / n;
    }
    if let (Some(m), Some(s)) = (&d.vector_mean, &d.vector_logstd) {
        obs += gauss_nll(&wm.norm.vector(&b.obs), m, s).sum(Kind::Float) / n;
    }
    // Reward (Gaussian NLL: squared error over the variance, plus log-variance) and end.
    let actions = b.actions.view([bs * tl, -1]);
    let (rm, rv) = wm.reward(&feat, &actions);
    let r = b.rewards.view([-1]);
    let reward = (((&r - &rm).square() / &rv + rv.log()) * 0.5).mean(Kind::Float);
    let done = wm
        .done_logit(&feat, &actions)
        .binary_cross_entropy_with_logits::<Tensor>(
            &b.dones.view([-1]),
            None,
            None,
            tch::Reduction::Mean,
        );
    // Cost: on labelled steps only, features stopped (inside `WorldModel::cost`).
    let (cm, cls) = wm.cost(&feat);
    let known = b.cost_known.view([-1]);
    let cost = (gauss_nll(&b.cost_target.view([-1]), &cm, &cls) * &known).sum(Kind::Float)
        / known.sum(Kind::Float).clamp_min(1.0);
    let legal = wm
        .legal_logits(&feat)
        .binary_cross_entropy_with_logits::<Tensor>(
            &b.obs.mask.to_kind(Kind::Float),
            None,
            None,
            tch::Reduction::Mean,
        );
    let kl = Tensor::stack(&kls, 1).mean(Kind::Float);
    let vq = Tensor::stack(&vqs, 1).mean(Kind::Float);
    let loss = &obs
        + (&reward + &done) * h.reward_scale
        + kl.clamp_min(h.free_nats) * h.kl_scale
        + &vq * h.vq_scale
        + &cost * h.cost_scale
        + &legal;
    let parts = LossParts {
        total: f(&loss),
        obs: f(&obs),
        reward: f(&reward),
        done: f(&done),
        kl: f(&kl),
        vq: f(&vq),
        cost: f(&cost),
        legal: f(&legal),
    };
    SeqLoss {
        loss,
        parts,
        starts: post.detach(),
        z_e: Tensor::cat(&zes, 0),
        codes: Tensor::cat(&codes, 0),
    }
}

/// Unit-wise adaptive gradient clipping (Brock et al. 2021): every output unit's gradient is
/// scaled down to at most `clip * max(||W_i||, 1e-3)`; vectors count as one unit.
pub fn agc(vs: &nn::VarStore, clip: f64) {
    let _g = tch::no_grad_guard();
    for p in vs.trainable_variables() {
        let mut g = p.grad();
        if !g.defined() {
            continue;
        }
        let dims: Vec<i64> = (1..p.dim() as i64).collect();
        let norm = |t: &Tensor| {
            if dims.is_empty() {
                t.square().sum(Kind::Float).sqrt()
            } else {
                t.square()
                    .sum_dim_intlist(dims.as_slice(), true, Kind::Float)
                    .sqrt()
            }
        };
        let max = norm(&p).clamp_min(1e-3) * clip;
        let gn = norm(&g).clamp_min(1e-6);
        let scale = (&max / &gn).clamp_max(1.0);
        let _ = g.g_mul_(&scale);
    }
}

/// The world model's optimiser and schedules.
#[derive(Debug)]
pub struct ModelTrainer {
    pub opt: Optimizer,
    history: Vec<f64>,
    pub updates: u64,
    /// Weight snapshots averaged into the SWA model so far.
    pub swa_n: u64,
    pub last_norm: f64,
    /// Updates since each codebook entry was last chosen (see `Codebook::upkeep`).
    code_age: Vec<u64>,
}

const HISTORY: usize = 1000;

impl ModelTrainer {
    pub fn new(vs: &nn::VarStore, h: &OracleHyper) -> ModelTrainer {
        ModelTrainer {
            opt: Optimizer::adam(vs, h.wm_lr, 1e-8),
            history: Vec::new(),
            updates: 0,
            swa_n: 0,
            last_norm: f64::NAN,
            code_age: Vec::new(),
        }
    }

    /// The learning rate of update `u`: `wm_lr` until `swa_start`, then falling linearly to
    /// `swa_lr_min` over each cycle of `swa_cycle` updates.
    pub fn lr(h: &OracleHyper, u: u64) -> f64 {
        if u < h.swa_start {
            return h.wm_lr;
        }
        let phase = ((u - h.swa_start) % h.swa_cycle) as f64 / h.swa_cycle as f64;
        h.wm_lr - (h.wm_lr - h.swa_lr_min) * phase
    }

    /// One update of `vs` (the online model) from `loss`; at the end of each SWA cycle, the
    /// weights are averaged into `swa`.
    pub fn step(&mut self, vs: &nn::VarStore, swa: &nn::VarStore, loss: &Tensor, h: &OracleHyper) {
        let lr = Self::lr(h, self.updates);
        self.opt.lr = lr;
        self.opt.zero_grad();
        loss.backward();
        let mut limit = h.grad_clip;
        if h.agc {
            agc(vs, h.agc_clip);
            if self.history.len() >= 10 {
                let mut s = self.history.clone();
                s.sort_by(f64::total_cmp);
                let k = ((h.autoclip_percentile / 100.0) * (s.len() - 1) as f64).round() as usize;
                limit = limit.min(s[k]);
            }
        }
        let norm = self.opt.clip_grad_norm(limit);
        if norm.is_finite() {
            if self.history.len() == HISTORY {
                self.history.remove(0);
            }
            self.history.push(norm);
        }
        self.last_norm = norm;
        {
            let _g = tch::no_grad_guard();
            for mut p in vs.trainable_variables() {
                let _ = p.g_mul_scalar_(1.0 - lr * h.wm_weight_decay);
            }
        }
        self.opt.step();
        self.updates += 1;
        let u = self.updates;
        if u > h.swa_start && (u - h.swa_start).is_multiple_of(h.swa_cycle) {
            self.average(vs, swa);
        }
    }

    /// Codebook upkeep after an update on a batch whose latents and codes `sl` holds.
    pub fn upkeep(&mut self, wm: &WorldModel, sl: &SeqLoss, h: &OracleHyper) {
        wm.codebook
            .upkeep(&sl.z_e, &sl.codes, &mut self.code_age, h.vq_restart_after);
    }

    /// `swa = swa * n/(n+1) + w/(n+1)`, by variable name.
    pub fn average(&mut self, vs: &nn::VarStore, swa: &nn::VarStore) {
        let _g = tch::no_grad_guard();
        let src = vs.variables();
        let n = self.swa_n as f64;
        for (name, mut dst) in swa.variables() {
            if let Some(s) = src.get(&name) {
                let _ = dst.lerp_(s, 1.0 / (n + 1.0));
            }
        }
        self.swa_n += 1;
    }
}
