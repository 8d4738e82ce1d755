//! PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"), following CleanRL's
//! `ppo_atari.py` and "The 37 Implementation Details of PPO" (Huang et al., ICLR blog 2022):
//! vectorised rollouts of `num_steps`, GAE, advantages normalised per minibatch, the clipped
//! surrogate objective, a clipped value loss, an entropy bonus, `update_epochs` passes over
//! `num_minibatches` shuffled minibatches, Adam (eps 1e-5) with a linearly annealed learning
//! rate, global gradient-norm clipping and an optional target-KL early stop. Actions follow an
//! invalid-action-masked categorical per branch (Huang & Ontañón 2020).

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::obs::Obs;
use bot_host_nn::{ActorCritic, NetConfig, Optimizer, returns};
use bot_host_policy::VecEnv;
use bot_host_sdk::{EnvSpec, Rng};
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
pub fn network(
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

/// A rollout flattened for the update: `B` rows, step-major.
#[derive(Debug)]
pub struct UpdateBatch {
    pub obs: Obs,
    /// `[B, action_len]` i64.
    pub actions: Tensor,
    /// `[B]` f32 each: the rollout's log-probabilities and values, GAE advantages and returns.
    pub old_logp: Tensor,
    pub old_v: Tensor,
    pub adv: Tensor,
    pub ret: Tensor,
}

/// Sums over an update's gradient steps (divide by `steps` for means), and the last KL.
#[derive(Debug, Clone, Copy, Default)]
pub struct UpdateStats {
    pub steps: u64,
    pub pg_loss: f64,
    pub v_loss: f64,
    pub entropy: f64,
    pub clipfrac: f64,
    pub approx_kl: f64,
}

/// One PPO update: `update_epochs` passes over `num_minibatches` shuffled minibatches of
/// `batch`, each a clipped-surrogate, clipped-value and entropy loss and one Adam step with
/// gradient-norm clipping (public for the PyTorch comparison bench).
pub fn update(
    model: &ActorCritic,
    opt: &mut Optimizer,
    h: &PpoHyper,
    batch: &UpdateBatch,
    rng: &mut Rng,
) -> UpdateStats {
    let dev = batch.adv.device();
    let rows = batch.adv.size()[0] as usize;
    let mb = (rows / h.num_minibatches).max(1);
    let mut st = UpdateStats::default();
    for _ in 0..h.update_epochs {
        let perm = Tensor::from_slice(&permutation(rows, rng)).to_device(dev);
        for start in (0..rows + 1 - mb).step_by(mb) {
            let idx = perm.narrow(0, start as i64, mb as i64);
            let o = batch.obs.select(&idx);
            let (logits, newv) = model.forward(&o);
            let dist = MaskedCategorical::new(&logits, &o.mask, &model.space);
            let newlogp = dist.log_prob(&batch.actions.index_select(0, &idx));
            let entropy = dist.entropy().mean(Kind::Float);
            let logratio = &newlogp - batch.old_logp.index_select(0, &idx);
            let ratio = logratio.exp();
            tch::no_grad(|| {
                st.approx_kl = f64::try_from(((&ratio - 1.0) - &logratio).mean(Kind::Float))
                    .unwrap_or(f64::NAN);
                st.clipfrac += f64::try_from(
                    (&ratio - 1.0)
                        .abs()
                        .gt(h.clip_coef)
                        .to_kind(Kind::Float)
                        .mean(Kind::Float),
                )
                .unwrap_or(f64::NAN);
            });
            let mut mb_adv = batch.adv.index_select(0, &idx);
            if h.norm_adv {
                mb_adv = (&mb_adv - mb_adv.mean(Kind::Float)) / (mb_adv.std(true) + 1e-8);
            }
            let pg1 = -&mb_adv * &ratio;
            let pg2 = -&mb_adv * ratio.clamp(1.0 - h.clip_coef, 1.0 + h.clip_coef);
            let pg_loss = pg1.maximum(&pg2).mean(Kind::Float);
            let mb_ret = batch.ret.index_select(0, &idx);
            let v_loss = if h.clip_vloss {
                let mb_oldv = batch.old_v.index_select(0, &idx);
                let unclipped = (&newv - &mb_ret).square();
                let clipped = &mb_oldv + (&newv - &mb_oldv).clamp(-h.clip_coef, h.clip_coef);
                0.5 * unclipped
                    .maximum(&(clipped - &mb_ret).square())
                    .mean(Kind::Float)
            } else {
                0.5 * (&newv - &mb_ret).square().mean(Kind::Float)
            };
            let loss = &pg_loss - h.ent_coef * &entropy + h.vf_coef * &v_loss;
            opt.backward_step(&loss, Some(h.max_grad_norm));
            st.steps += 1;
            st.pg_loss += f64::try_from(&pg_loss).unwrap_or(f64::NAN);
            st.v_loss += f64::try_from(&v_loss).unwrap_or(f64::NAN);
            st.entropy += f64::try_from(&entropy).unwrap_or(f64::NAN);
        }
        if h.target_kl.is_some_and(|t| st.approx_kl > t) {
            break;
        }
    }
    st
}

impl Learner for Ppo {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        if h.anneal_lr {
            self.opt.lr = ctx.remaining() * h.learning_rate;
        }
        // Rollout.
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
        let batch = UpdateBatch {
            obs,
            actions,
            old_logp: Tensor::from_slice(&ro.logp).to_device(dev),
            old_v: Tensor::from_slice(&ro.values).to_device(dev),
            adv: Tensor::from_slice(&adv).to_device(dev),
            ret: Tensor::from_slice(&ret).to_device(dev),
        };
        let st = update(&self.model, &mut self.opt, h, &batch, &mut ctx.rng);
        ctx.updates += st.steps;
        let n = st.steps.max(1) as f64;
        let (pg_sum, v_sum, ent_sum, kl, clipfracs) =
            (st.pg_loss, st.v_loss, st.entropy, st.approx_kl, st.clipfrac);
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

    #[cfg(test)]
    fn value(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<f32> {
        crate::onpolicy::state_values(&self.model, rows, device)
    }
}
