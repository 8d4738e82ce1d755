//! Imagined rollouts, the "latent leaps" (seed section 5.4 and 5.5, eq. 23 and 28;
//! docs/oracle.md "Signals the actors see"): from real posterior start states the prior is
//! rolled forward `latent_leaps` steps with the acting member's own actions.
//!
//! The reward of an imagined step is the risk-adjusted `R_oracle = R(z,a) - Var(R_hat(z,a)) +
//! (1 - C(z'))` of eq. 28 (`R` sampled from the reward Gaussian when `stochastic_reward`, else
//! its mean; `C` of the state reached, sampled when `stochastic_cost`, clamped to [0, 1]), minus
//! `beta * omega` with `omega = Var(R_hat(z,a))` for the risk-sensitive return of eq. 23; the
//! discount is `gamma (1 - p_end)`, and each step's loss weight is the chance that the episode
//! is still running (Dreamer's weighting). With `cost_term = "potential"` (the default) the
//! `(1 - C(z'))` term becomes `gamma (1 - p_end) (1 - C(z')) - (1 - C(z))` (see
//! [`crate::hyper::CostTerm`]).
//!
//! Legal actions: the imagined state has no mask; the first step uses the real start state's
//! mask, later ones the world model's mask head (`imagine_mask = "model"`, the default) or the
//! start mask again (`"start"`); see [`crate::hyper::ImagineMask`].

use tch::{Kind, Tensor};

use crate::hyper::{CostTerm, ImagineMask, OracleHyper};
use crate::members::Member;
use crate::world_model::{RssmState, WorldModel};

/// One member's imagined batch of `N` rollouts of `H` steps; every tensor is detached.
#[derive(Debug)]
pub struct Imagined {
    /// `[H + 1, N, D]` features of the start state and every state reached.
    pub feats: Tensor,
    /// `[H + 1, N, L]` bool: the real start mask, then each imagined state's mask.
    pub masks: Tensor,
    /// `[H, N, K]` i64.
    pub actions: Tensor,
    /// `[H, N]` each.
    pub behaviour_logp: Tensor,
    pub rewards: Tensor,
    pub discounts: Tensor,
    pub weights: Tensor,
}

impl Imagined {
    pub fn horizon(&self) -> i64 {
        self.actions.size()[0]
    }

    pub fn rows(&self) -> i64 {
        self.masks.size()[1]
    }
}

/// Roll `member` forward from `start` (with real legal masks `start_mask` `[N, L]`) inside `wm`.
pub fn imagine(
    wm: &WorldModel,
    start: &RssmState,
    start_mask: &Tensor,
    member: &mut dyn Member,
    h: &OracleHyper,
) -> Imagined {
    let _g = tch::no_grad_guard();
    let mut state = start.detach();
    let mut feat = WorldModel::features(&state);
    let mut feats = vec![feat.shallow_clone()];
    let (mut acts, mut logps, mut rews, mut discs, mut weights) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut alive = Tensor::ones([feat.size()[0]], (Kind::Float, feat.device()));
    let sample_cost = |f: &Tensor| {
        let (cm, cls) = wm.cost(f);
        if h.stochastic_cost {
            (&cm + cls.exp() * cm.randn_like()).clamp(0.0, 1.0)
        } else {
            cm
        }
    };
    let mut c_now = sample_cost(&feat);
    let mut mask = start_mask.shallow_clone();
    let mut masks = vec![mask.shallow_clone()];
    for _ in 0..h.latent_leaps {
        let (a, logp) = member.imagine_act(&feat, &mask);
        let (rm, rv) = wm.reward(&feat, &a);
        let r = if h.stochastic_reward {
            &rm + rv.sqrt() * rm.randn_like()
        } else {
            rm.shallow_clone()
        };
        let p_end = wm.done_logit(&feat, &a).sigmoid();
        let (next, _) = wm.imagine(&state, &wm.one_hot(&a));
        let next_feat = WorldModel::features(&next);
        let c = sample_cost(&next_feat);
        let cost_term = match h.cost_term {
            CostTerm::Paper => 1.0 - &c,
            CostTerm::Potential => (1.0 - &c) * (1.0 - &p_end) * h.gamma - (1.0 - &c_now),
        };
        rews.push(r - &rv * (h.risk_weight + h.beta) + cost_term);
        c_now = c;
        discs.push((1.0 - &p_end) * h.gamma);
        weights.push(alive.shallow_clone());
        alive *= 1.0 - p_end;
        acts.push(a);
        logps.push(logp);
        feats.push(next_feat.shallow_clone());
        mask = match h.imagine_mask {
            ImagineMask::Model => wm.legal(&next_feat),
            ImagineMask::Start => start_mask.shallow_clone(),
        };
        masks.push(mask.shallow_clone());
        state = next;
        feat = next_feat;
    }
    Imagined {
        feats: Tensor::stack(&feats, 0),
        masks: Tensor::stack(&masks, 0),
        actions: Tensor::stack(&acts, 0),
        behaviour_logp: Tensor::stack(&logps, 0),
        rewards: Tensor::stack(&rews, 0),
        discounts: Tensor::stack(&discs, 0),
        weights: Tensor::stack(&weights, 0),
    }
}
