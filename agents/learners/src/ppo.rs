//! PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"), following CleanRL's
//! `ppo_atari.py` and "The 37 Implementation Details of PPO" (Huang et al., ICLR blog 2022):
//! vectorised rollouts of `num_steps`, GAE, advantages normalised per minibatch, the clipped
//! surrogate objective, a clipped value loss, an entropy bonus, `update_epochs` passes over
//! `num_minibatches` shuffled minibatches, Adam (eps 1e-5) with a linearly annealed learning
//! rate, global gradient-norm clipping and an optional target-KL early stop. Actions follow an
//! invalid-action-masked categorical per branch (Huang & Ontañón 2020).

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
use crate::onpolicy::{collect, explained_variance, permutation};
use crate::run::{Ctx, Learner};
use crate::{Algo, LearnError};

/// Defaults: CleanRL `ppo_atari.py` (which follows the paper's Atari settings).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PpoHyper {
    /// Steps per env per rollout (CleanRL 128).
    pub num_steps: usize,
    /// Adam learning rate (2.5e-4), linearly annealed to 0 over the run if `anneal_lr`.
    pub learning_rate: f64,
    pub anneal_lr: bool,
    /// Discount (0.99) and GAE lambda (0.95).
    pub gamma: f64,
    pub gae_lambda: f64,
    /// Minibatches per epoch (4) and epochs per rollout (4).
    pub num_minibatches: usize,
    pub update_epochs: usize,
    /// Normalise advantages per minibatch (true).
    pub norm_adv: bool,
    /// Surrogate clipping coefficient (0.1 for Atari).
    pub clip_coef: f64,
    /// Clip the value loss around the old values with `clip_coef` (true).
    pub clip_vloss: bool,
    /// Entropy (0.01) and value-loss (0.5) coefficients.
    pub ent_coef: f64,
    pub vf_coef: f64,
    /// Global gradient-norm clip (0.5).
    pub max_grad_norm: f64,
    /// Stop an update's epochs once the approximate KL passes this (off).
    pub target_kl: Option<f64>,
    /// Adam epsilon (1e-5, detail 3 of the 37).
    pub adam_eps: f64,
    #[serde(flatten)]
    pub net: NetConfig,
}

impl Default for PpoHyper {
    fn default() -> Self {
        PpoHyper {
            num_steps: 128,
            learning_rate: 2.5e-4,
            anneal_lr: true,
            gamma: 0.99,
            gae_lambda: 0.95,
            num_minibatches: 4,
            update_epochs: 4,
            norm_adv: true,
            clip_coef: 0.1,
            clip_vloss: true,
            ent_coef: 0.01,
            vf_coef: 0.5,
            max_grad_norm: 0.5,
            target_kl: None,
            adam_eps: 1e-5,
            net: NetConfig::default(),
        }
    }
}

impl PpoHyper {
    pub(crate) fn from_overrides(o: &Map<String, Value>) -> Result<PpoHyper, LearnError> {
        let h: PpoHyper = merge(Algo::Ppo, &PpoHyper::default(), o)?;
        let a = Algo::Ppo;
        check(a, h.num_steps > 0, "num_steps must be at least 1")?;
        check(
            a,
            h.num_minibatches > 0,
            "num_minibatches must be at least 1",
        )?;
        check(a, (0.0..=1.0).contains(&h.gamma), "gamma must be in [0, 1]")?;
        check(
            a,
            (0.0..=1.0).contains(&h.gae_lambda),
            "gae_lambda must be in [0, 1]",
        )?;
        check(a, h.learning_rate > 0.0, "learning_rate must be positive")?;
        Ok(h)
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

pub(crate) struct Ppo {
    h: PpoHyper,
    vs: nn::VarStore,
    model: ActorCritic,
    opt: Optimizer,
    workers: Workers,
    diag: [f64; 7],
}

impl Ppo {
    pub(crate) fn new(
        envs: Vec<Box<dyn VecEnv + Send>>,
        spec: &EnvSpec,
        overrides: &Map<String, Value>,
        seed: u64,
        device: Device,
    ) -> Result<Ppo, LearnError> {
        let h = PpoHyper::from_overrides(overrides)?;
        let vs = nn::VarStore::new(device);
        let model = network(&vs, spec, &h.net)?;
        let opt = Optimizer::adam(&vs, h.learning_rate, h.adam_eps);
        let workers = Workers::start(envs, spec, seed)?;
        Ok(Ppo {
            h,
            vs,
            model,
            opt,
            workers,
            diag: [f64::NAN; 7],
        })
    }
}

impl Learner for Ppo {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        if h.anneal_lr {
            self.opt.lr = ctx.remaining() * h.learning_rate;
        }
        // Rollout.
        let ro = collect(&self.model, &mut self.workers, h.num_steps, ctx)?;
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
        let old_logp = Tensor::from_slice(&ro.logp).to_device(dev);
        let old_v = Tensor::from_slice(&ro.values).to_device(dev);
        let adv_t = Tensor::from_slice(&adv).to_device(dev);
        let ret_t = Tensor::from_slice(&ret).to_device(dev);

        // Update: epochs of shuffled minibatches.
        let batch = ro.rewards.len();
        let mb = (batch / h.num_minibatches).max(1);
        let (mut pg_sum, mut v_sum, mut ent_sum, mut kl, mut clipfracs, mut n) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        'epochs: for _ in 0..h.update_epochs {
            let perm = Tensor::from_slice(&permutation(batch, &mut ctx.rng)).to_device(dev);
            for start in (0..batch + 1 - mb).step_by(mb) {
                let idx = perm.narrow(0, start as i64, mb as i64);
                let o = obs.select(&idx);
                let (logits, newv) = self.model.forward(&o);
                let dist = MaskedCategorical::new(&logits, &o.mask, &self.model.space);
                let newlogp = dist.log_prob(&actions.index_select(0, &idx));
                let entropy = dist.entropy().mean(Kind::Float);
                let logratio = &newlogp - old_logp.index_select(0, &idx);
                let ratio = logratio.exp();
                tch::no_grad(|| {
                    kl = f64::try_from(((&ratio - 1.0) - &logratio).mean(Kind::Float))
                        .unwrap_or(f64::NAN);
                    clipfracs += f64::try_from(
                        (&ratio - 1.0)
                            .abs()
                            .gt(h.clip_coef)
                            .to_kind(Kind::Float)
                            .mean(Kind::Float),
                    )
                    .unwrap_or(f64::NAN);
                });
                let mut mb_adv = adv_t.index_select(0, &idx);
                if h.norm_adv {
                    mb_adv = (&mb_adv - mb_adv.mean(Kind::Float)) / (mb_adv.std(true) + 1e-8);
                }
                let pg1 = -&mb_adv * &ratio;
                let pg2 = -&mb_adv * ratio.clamp(1.0 - h.clip_coef, 1.0 + h.clip_coef);
                let pg_loss = pg1.maximum(&pg2).mean(Kind::Float);
                let mb_ret = ret_t.index_select(0, &idx);
                let v_loss = if h.clip_vloss {
                    let mb_oldv = old_v.index_select(0, &idx);
                    let unclipped = (&newv - &mb_ret).square();
                    let clipped = &mb_oldv + (&newv - &mb_oldv).clamp(-h.clip_coef, h.clip_coef);
                    0.5 * unclipped
                        .maximum(&(clipped - &mb_ret).square())
                        .mean(Kind::Float)
                } else {
                    0.5 * (&newv - &mb_ret).square().mean(Kind::Float)
                };
                let loss = &pg_loss - h.ent_coef * &entropy + h.vf_coef * &v_loss;
                self.opt.backward_step(&loss, Some(h.max_grad_norm));
                ctx.updates += 1;
                pg_sum += f64::try_from(&pg_loss).unwrap_or(f64::NAN);
                v_sum += f64::try_from(&v_loss).unwrap_or(f64::NAN);
                ent_sum += f64::try_from(&entropy).unwrap_or(f64::NAN);
                n += 1.0;
            }
            if h.target_kl.is_some_and(|t| kl > t) {
                break 'epochs;
            }
        }
        let ev = explained_variance(&ro.values, &ret);
        self.diag = [
            pg_sum / n,
            v_sum / n,
            ent_sum / n,
            kl,
            clipfracs / n,
            ev,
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
            "approx_kl",
            "clipfrac",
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
}
