//! PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"), following CleanRL's
//! `ppo_atari.py` and "The 37 Implementation Details of PPO" (Huang et al., ICLR blog 2022):
//! vectorised rollouts of `num_steps`, GAE, advantages normalised per minibatch, the clipped
//! surrogate objective, a clipped value loss, an entropy bonus, `update_epochs` passes over
//! `num_minibatches` shuffled minibatches, Adam (eps 1e-5) with a linearly annealed learning
//! rate, global gradient-norm clipping and an optional target-KL early stop. Actions follow an
//! invalid-action-masked categorical per branch (Huang & Ontañón 2020).

use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::obs::Obs;
use bot_host_nn::{ActorCritic, NetConfig, Optimizer};
use bot_host_sdk::{EnvSpec, Rng};
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor, nn};

use crate::LearnError;
use crate::algorithm::{ModelFree, Play, Setup};
use crate::envs::Workers;
use crate::hyper::Hyper;
use crate::nets::{Learn, Nets, plumbing};
use crate::onpolicy::{actor_critic, collect_with_gae, explained_variance, permutation};
use crate::run::Ctx;

/// PPO in the registry; its agent samples from its policy.
pub static PPO: ModelFree = ModelFree {
    name: "ppo",
    defaults: PpoHyper::defaults,
    build: |s| Ok(Box::new(Ppo::new(s)?)),
    play: Play::Policy,
};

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

impl Hyper for PpoHyper {
    const ALGORITHM: &'static str = "ppo";

    fn checks(&self) -> Vec<(bool, &'static str)> {
        vec![
            (self.num_steps > 0, "num_steps must be at least 1"),
            (
                self.num_minibatches > 0,
                "num_minibatches must be at least 1",
            ),
            ((0.0..=1.0).contains(&self.gamma), "gamma must be in [0, 1]"),
            (
                (0.0..=1.0).contains(&self.gae_lambda),
                "gae_lambda must be in [0, 1]",
            ),
            (self.learning_rate > 0.0, "learning_rate must be positive"),
        ]
    }
}

/// The policy network for a spec (also what `load_agent` rebuilds; public for the PyTorch
/// comparison bench).
pub fn network(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    net: &NetConfig,
) -> Result<ActorCritic, LearnError> {
    Ok(ActorCritic::new(&(vs.root() / "model"), spec, net)?)
}

struct Ppo {
    h: PpoHyper,
    nets: Nets,
    model: ActorCritic,
    workers: Workers,
    diag: [f64; 7],
}

impl Ppo {
    fn new(s: Setup<'_>) -> Result<Ppo, LearnError> {
        let h = PpoHyper::from_overrides(s.hyper)?;
        let (vs, model) = actor_critic(s.spec, &h.net, s.device)?;
        let opt = Optimizer::adam(&vs, h.learning_rate, h.adam_eps);
        Ok(Ppo {
            nets: Nets::new(vs, None, opt)?,
            model,
            workers: Workers::start(s.envs, s.spec, s.seed)?,
            h,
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

impl Learn for Ppo {
    type Hyper = PpoHyper;
    const DIAGNOSTICS: &'static [&'static str] = &[
        "policy_loss",
        "value_loss",
        "entropy",
        "approx_kl",
        "clipfrac",
        "explained_variance",
        "learning_rate",
    ];
    plumbing!(policy: model);

    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        self.nets
            .anneal(h.anneal_lr, h.learning_rate, ctx.remaining());
        // Rollout and GAE.
        let (steps, gae) = (h.num_steps, (h.gamma, h.gae_lambda));
        let (ro, adv, ret) = collect_with_gae(&self.model, &mut self.workers, steps, gae, ctx)?;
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
        let st = update(&self.model, &mut self.nets.opt, h, &batch, &mut ctx.rng);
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
            self.nets.opt.lr,
        ];
        Ok(())
    }
}
