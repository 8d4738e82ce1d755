//! A2C: the synchronous advantage actor-critic (Mnih et al. 2016, "Asynchronous Methods for Deep
//! Reinforcement Learning", in the synchronous form of OpenAI baselines' `a2c`, which named it):
//! `num_steps`-step rollouts over every env, n-step returns bootstrapped from V (GAE with
//! lambda 1), one gradient step per rollout on `-A log pi + vf_coef (R - V)^2 - ent_coef H`,
//! RMSprop (alpha 0.99, eps 1e-5), a linearly annealed learning rate and gradient-norm
//! clipping. Actions follow the masked categorical policy.

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::{ActorCritic, NetConfig, Optimizer, returns};
use bot_host_policy::VecEnv;
use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use tch::{Device, Kind, Tensor, nn};

use crate::envs::Workers;
use crate::hyper::{check, merge};
use crate::onpolicy::{collect, explained_variance};
use crate::run::{Ctx, Learner};
use crate::{Algo, LearnError};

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

/// The policy network for a spec (also what `load_agent` rebuilds).
pub(crate) fn network(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    net: &NetConfig,
) -> Result<ActorCritic, LearnError> {
    Ok(ActorCritic::new(&(vs.root() / "model"), spec, net)?)
}

pub(crate) struct A2c {
    h: A2cHyper,
    vs: nn::VarStore,
    model: ActorCritic,
    opt: Optimizer,
    workers: Workers,
    diag: [f64; 5],
}

impl A2c {
    pub(crate) fn new(
        envs: Vec<Box<dyn VecEnv + Send>>,
        spec: &EnvSpec,
        overrides: &Map<String, Value>,
        seed: u64,
        device: Device,
    ) -> Result<A2c, LearnError> {
        let h: A2cHyper = merge(Algo::A2c, &A2cHyper::default(), overrides)?;
        check(Algo::A2c, h.num_steps > 0, "num_steps must be at least 1")?;
        check(
            Algo::A2c,
            (0.0..=1.0).contains(&h.gamma),
            "gamma must be in [0, 1]",
        )?;
        let vs = nn::VarStore::new(device);
        let model = network(&vs, spec, &h.net)?;
        let opt = Optimizer::rmsprop(&vs, h.learning_rate, h.rms_alpha, h.rms_eps);
        let workers = Workers::start(envs, spec, seed)?;
        Ok(A2c {
            h,
            vs,
            model,
            opt,
            workers,
            diag: [f64::NAN; 5],
        })
    }
}

impl Learner for A2c {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        if h.anneal_lr {
            self.opt.lr = ctx.remaining() * h.learning_rate;
        }
        // Rollout and n-step returns.
        let ro = collect(
            &self.model,
            &mut self.workers,
            h.num_steps,
            h.gamma as f32,
            ctx,
        )?;
        let (adv, ret) = returns::gae(
            &ro.rewards,
            &ro.values,
            &ro.dones,
            &ro.last_values,
            h.gamma as f32,
            h.gae_lambda as f32,
        );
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
        self.opt.backward_step(&loss, Some(h.max_grad_norm));
        ctx.updates += 1;
        let f = |t: &Tensor| f64::try_from(t).unwrap_or(f64::NAN);
        self.diag = [
            f(&pg_loss),
            f(&v_loss),
            f(&entropy),
            explained_variance(&ro.values, &ret),
            self.opt.lr,
        ];
        Ok(())
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.vs, "");
        s.extend(self.opt.state("optim."));
        s
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError> {
        ckpt.load_vars(&self.vs, "")?;
        self.opt.load_state("optim.", &ckpt.tensors)?;
        Ok(())
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        let names = [
            "policy_loss",
            "value_loss",
            "entropy",
            "explained_variance",
            "learning_rate",
        ];
        names.into_iter().zip(self.diag).collect()
    }

    fn hyper(&self) -> Value {
        serde_json::to_value(&self.h).unwrap_or(Value::Null)
    }

    #[cfg(test)]
    fn greedy(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<i32> {
        let scores = crate::agent::policy_probs(&self.model, &rows.to_tensors(device));
        crate::agent::greedy(&scores, rows, &self.model.space)
    }

    #[cfg(test)]
    fn value(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<f32> {
        crate::onpolicy::state_values(&self.model, rows, device)
    }
}
