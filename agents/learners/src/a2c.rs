//! A2C: the synchronous advantage actor-critic (Mnih et al. 2016, "Asynchronous Methods for Deep
//! Reinforcement Learning", in the synchronous form of OpenAI baselines' `a2c`, which named it):
//! `num_steps`-step rollouts over every env, n-step returns bootstrapped from V (GAE with
//! lambda 1), one gradient step per rollout on `-A log pi + vf_coef (R - V)^2 - ent_coef H`,
//! RMSprop (alpha 0.99, eps 1e-5), a linearly annealed learning rate and gradient-norm
//! clipping. Actions follow the masked categorical policy.

use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::{ActorCritic, NetConfig, Optimizer};
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

use crate::LearnError;
use crate::algorithm::{ModelFree, Play, Setup};
use crate::envs::Workers;
use crate::hyper::Hyper;
use crate::nets::{Learn, Nets, plumbing};
use crate::onpolicy::{actor_critic, collect_with_gae, explained_variance};
use crate::run::Ctx;

/// A2C in the registry; its agent samples from its policy.
pub static A2C: ModelFree = ModelFree {
    name: "a2c",
    defaults: A2cHyper::defaults,
    build: |s| Ok(Box::new(A2c::new(s)?)),
    play: Play::Policy,
};

/// Defaults: OpenAI baselines `a2c.learn` (Mnih et al.'s Atari settings, synchronous).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct A2cHyper {
    /// Steps per env per update (5).
    pub num_steps: usize,
    /// RMSprop learning rate (7e-4), linearly annealed to 0 if `anneal_lr` (baselines' 'linear').
    pub learning_rate: f64,
    pub anneal_lr: bool,
    /// Discount (0.99); `gae_lambda` 1.0 gives the paper's n-step returns.
    pub gamma: f64,
    pub gae_lambda: f64,
    /// Entropy (0.01) and value-loss (0.5) coefficients.
    pub ent_coef: f64,
    pub vf_coef: f64,
    /// Global gradient-norm clip (0.5).
    pub max_grad_norm: f64,
    /// RMSprop decay (0.99) and epsilon (1e-5).
    pub rms_alpha: f64,
    pub rms_eps: f64,
    /// Normalise advantages over the batch (off, as in the paper).
    pub norm_adv: bool,
    #[serde(flatten)]
    pub net: NetConfig,
}

impl Default for A2cHyper {
    fn default() -> Self {
        A2cHyper {
            num_steps: 5,
            learning_rate: 7e-4,
            anneal_lr: true,
            gamma: 0.99,
            gae_lambda: 1.0,
            ent_coef: 0.01,
            vf_coef: 0.5,
            max_grad_norm: 0.5,
            rms_alpha: 0.99,
            rms_eps: 1e-5,
            norm_adv: false,
            net: NetConfig::default(),
        }
    }
}

impl Hyper for A2cHyper {
    const ALGORITHM: &'static str = "a2c";

    fn checks(&self) -> Vec<(bool, &'static str)> {
        vec![
            (self.num_steps > 0, "num_steps must be at least 1"),
            ((0.0..=1.0).contains(&self.gamma), "gamma must be in [0, 1]"),
        ]
    }
}

struct A2c {
    h: A2cHyper,
    nets: Nets,
    model: ActorCritic,
    workers: Workers,
    diag: [f64; 5],
}

impl A2c {
    fn new(s: Setup<'_>) -> Result<A2c, LearnError> {
        let h = A2cHyper::from_overrides(s.hyper)?;
        let (vs, model) = actor_critic(s.spec, &h.net, s.device)?;
        let opt = Optimizer::rmsprop(&vs, h.learning_rate, h.rms_alpha, h.rms_eps);
        Ok(A2c {
            nets: Nets::new(vs, None, opt)?,
            model,
            workers: Workers::start(s.envs, s.spec, s.seed)?,
            h,
            diag: [f64::NAN; 5],
        })
    }
}

impl Learn for A2c {
    type Hyper = A2cHyper;
    const DIAGNOSTICS: &'static [&'static str] = &[
        "policy_loss",
        "value_loss",
        "entropy",
        "explained_variance",
        "learning_rate",
    ];
    plumbing!(policy: model);

    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        self.nets
            .anneal(h.anneal_lr, h.learning_rate, ctx.remaining());
        // Rollout and n-step returns.
        let (steps, gae) = (h.num_steps, (h.gamma, h.gae_lambda));
        let (ro, adv, ret) = collect_with_gae(&self.model, &mut self.workers, steps, gae, ctx)?;
        let dev = ctx.device;
        let (obs, actions) = ro.flat();
        let mut adv_t = Tensor::from_slice(&adv).to_device(dev);
        if h.norm_adv {
            adv_t = (&adv_t - adv_t.mean(Kind::Float)) / (adv_t.std(true) + 1e-8);
        }
        let ret_t = Tensor::from_slice(&ret).to_device(dev);

        // Loss and one update.
        let (logits, v) = self.model.forward(&obs);
        let dist = MaskedCategorical::new(&logits, &obs.mask, &self.model.space);
        let logp = dist.log_prob(&actions);
        let entropy = dist.entropy().mean(Kind::Float);
        let pg_loss = -(adv_t * &logp).mean(Kind::Float);
        let v_loss = (&ret_t - &v).square().mean(Kind::Float);
        let loss = &pg_loss - h.ent_coef * &entropy + h.vf_coef * &v_loss;
        self.nets.opt.backward_step(&loss, Some(h.max_grad_norm));
        ctx.updates += 1;
        let f = |t: &Tensor| f64::try_from(t).unwrap_or(f64::NAN);
        self.diag = [
            f(&pg_loss),
            f(&v_loss),
            f(&entropy),
            explained_variance(&ro.values, &ret),
            self.nets.opt.lr,
        ];
        Ok(())
    }
}
