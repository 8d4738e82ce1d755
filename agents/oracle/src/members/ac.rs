//! The policy-gradient members on imagined rollouts: A2C (Mnih et al. 2016: n-step returns,
//! `-A log pi + vf (G - V)^2 - ent H`), PPO (Schulman et al. 2017: GAE, clipped ratio against
//! the imagining policy, `ppo_epochs` passes) and IMPALA (Espeholt et al. 2018: V-trace with
//! rho_bar = c_bar = 1 against a copy of its network refreshed every `impala_lag` updates).
//! Each step's terms are weighted by the imagined chance that the episode still runs.

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::{ActorCritic, NetConfig, NnError, Optimizer, returns, target};
use bot_host_sdk::EnvSpec;
use tch::{Kind, Tensor, nn};

use super::{Member, latent_obs, sample_branches};
use crate::hyper::OracleHyper;
use crate::imagine::Imagined;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AcKind {
    A2c,
    Ppo,
    Impala,
}

#[derive(Debug)]
pub struct AcMember {
    kind: AcKind,
    name: &'static str,
    vs: nn::VarStore,
    net: ActorCritic,
    behaviour: Option<(nn::VarStore, ActorCritic)>,
    opt: Option<Optimizer>,
    updates: u64,
    h: OracleHyper,
}

/// The members' network sizes.
pub fn net_config(h: &OracleHyper) -> NetConfig {
    NetConfig {
        net_channels: vec![],
        net_vector_hidden: h.actor_hidden,
        net_hidden: h.actor_hidden,
        net_max_side: 1,
    }
}

impl AcMember {
    /// `train`: with an optimiser (and IMPALA's behaviour copy); else for play only.
    pub fn new(
        kind: AcKind,
        latent: &EnvSpec,
        h: &OracleHyper,
        device: tch::Device,
        train: bool,
    ) -> Result<AcMember, NnError> {
        let name = match kind {
            AcKind::A2c => "a2c",
            AcKind::Ppo => "ppo",
            AcKind::Impala => "impala",
        };
        let vs = nn::VarStore::new(device);
        let net = ActorCritic::new(&(vs.root() / name), latent, &net_config(h))?;
        let behaviour = if kind == AcKind::Impala && train {
            let mut bvs = nn::VarStore::new(device);
            let b = ActorCritic::new(&(bvs.root() / name), latent, &net_config(h))?;
            target::update(&bvs, &vs, 1.0)?;
            bvs.freeze();
            Some((bvs, b))
        } else {
            None
        };
        let opt = train.then(|| Optimizer::adam(&vs, h.actor_lr, 1e-5));
        Ok(AcMember {
            kind,
            name,
            vs,
            net,
            behaviour,
            opt,
            updates: 0,
            h: h.clone(),
        })
    }

    fn dist(net: &ActorCritic, feat: &Tensor, mask: &Tensor) -> (MaskedCategorical, Tensor) {
        let (logits, v) = net.forward(&latent_obs(feat, mask));
        (MaskedCategorical::new(&logits, mask, &net.space), v)
    }

    /// Log-probs, entropies and values of every imagined step: `[H, N]`, `[H, N]`, `[H+1, N]`.
    fn evaluate(&self, t: &Imagined) -> (Tensor, Tensor, Tensor) {
        let (hz, n) = (t.horizon(), t.rows());
        let feats = t.feats.view([(hz + 1) * n, -1]);
        let mask = t.masks.view([(hz + 1) * n, -1]);
        let (d, v) = Self::dist(&self.net, &feats, &mask);
        let acts = t.actions.view([hz * n, -1]);
        let acts = Tensor::cat(
            &[acts.shallow_clone(), acts.narrow(0, 0, n).zeros_like()],
            0,
        );
        let logp = d.log_prob(&acts);
        let ent = d.entropy();
        (
            logp.view([hz + 1, n]).narrow(0, 0, hz),
            ent.view([hz + 1, n]).narrow(0, 0, hz),
            v.view([hz + 1, n]),
        )
    }
}

impl Member for AcMember {
    fn name(&self) -> &'static str {
        self.name
    }

    fn pi(&self, feat: &Tensor, mask: &Tensor) -> Tensor {
        Self::dist(&self.net, feat, mask).0.probs()
    }

    fn imagine_act(&mut self, feat: &Tensor, mask: &Tensor) -> (Tensor, Tensor) {
        let net = self.behaviour.as_ref().map_or(&self.net, |(_, b)| b);
        let (d, _) = Self::dist(net, feat, mask);
        let a = sample_branches(&d.probs(), &net.space);
        let logp = d.log_prob(&a);
        (a, logp)
    }

    fn train(&mut self, t: &Imagined) -> f64 {
        let h = self.h.clone();
        let w = &t.weights;
        let wmean = |x: Tensor| (x * w).sum(Kind::Float) / w.sum(Kind::Float).clamp_min(1e-6);
        let epochs = if self.kind == AcKind::Ppo {
            h.ppo_epochs
        } else {
            1
        };
        let mut last = f64::NAN;
        let (adv0, ret0) = {
            let _g = tch::no_grad_guard();
            let (_, _, v) = self.evaluate(t);
            let lambda = if self.kind == AcKind::Ppo {
                h.gae_lambda
            } else {
                1.0
            };
            returns::gae_tensors(&t.rewards, &t.discounts, &v, lambda as f32)
        };
        for _ in 0..epochs {
            let (logp, ent, v) = self.evaluate(t);
            let hz = t.horizon();
            let v_now = v.narrow(0, 0, hz);
            let (pg, v_loss) = match self.kind {
                AcKind::A2c => (-(adv0.shallow_clone() * &logp), (&ret0 - &v_now).square()),
                AcKind::Ppo => {
                    let adv = (&adv0 - adv0.mean(Kind::Float)) / (adv0.std(true) + 1e-8);
                    let ratio = (&logp - &t.behaviour_logp).exp();
                    let clipped = ratio.clamp(1.0 - h.ppo_clip, 1.0 + h.ppo_clip);
                    let s = (&ratio * &adv).min_other(&(clipped * &adv));
                    (-s, (&ret0 - &v_now).square())
                }
                AcKind::Impala => {
                    let (vs, pg_adv) = returns::vtrace_tensors(
                        &(logp.detach() - &t.behaviour_logp),
                        &t.discounts,
                        &t.rewards,
                        &v.detach(),
                        1.0,
                        1.0,
                    );
                    (-(pg_adv * &logp), (vs - &v_now).square())
                }
            };
            let loss = wmean(pg + v_loss * h.vf_coef - ent * h.ent_coef);
            if let Some(opt) = &mut self.opt {
                opt.backward_step(&loss, Some(h.actor_grad_clip));
            }
            last = f64::try_from(&loss).unwrap_or(f64::NAN);
        }
        self.updates += 1;
        if let Some((bvs, _)) = &self.behaviour
            && self.updates.is_multiple_of(h.impala_lag)
        {
            let _ = target::update(bvs, &self.vs, 1.0);
        }
        last
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.vs, "");
        if let Some((bvs, _)) = &self.behaviour {
            s.extend(var_tensors(bvs, "behaviour."));
        }
        if let Some(opt) = &self.opt {
            s.extend(opt.state(&format!("optim_{}.", self.name)));
        }
        s
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), NnError> {
        ckpt.load_vars(&self.vs, "")?;
        if let Some((bvs, _)) = &self.behaviour {
            ckpt.load_vars(bvs, "behaviour.")?;
        }
        if let Some(opt) = &mut self.opt {
            opt.load_state(&format!("optim_{}.", self.name), &ckpt.tensors)?;
        }
        Ok(())
    }
}
