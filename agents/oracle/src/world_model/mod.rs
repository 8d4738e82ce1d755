//! The S-ORACLE world model (seed section 5.2 to 5.4, docs/oracle.md "World model"): an LSTM
//! recurrent state-space model with Gaussian prior and posterior, a VQ codebook over the
//! latent, a Gaussian observation decoder, a Gaussian reward head whose variance is the risk
//! signal, a cost head (normalised steps to the positive terminal state, trained on stopped
//! features) and a termination head (ours: imagination needs to know when an episode ends).
//!
//! One step: `h_t = LSTM(concat(z_{t-1}, onehot(a_{t-1})), (h, c))`; prior `N(mu, sigma) = NN(h_t)`;
//! posterior `N(mu, sigma) = NN(concat(h_t, x_t))`; the sampled latent is snapped to its nearest
//! codebook entry (straight-through), and the model state is `(h_t, z_t)`.
//!
//! Reward and termination depend on the state and the action taken in it (the transition's
//! reward, which an auto-resetting env reports even when the terminal observation is never
//! seen). A mask head (ours) predicts the legal mask of a state for imagination. They are
//! predicted per logit and summed over the action's branches (an additive model
//! over MultiDiscrete components, exact for one Discrete component), so that the expected
//! reward of every action value, which Psi needs, costs one forward pass.

pub mod nets;
pub mod train;

use bot_host_nn::ActionSpace;
use bot_host_nn::dist::branch_offsets;
use bot_host_nn::obs::Obs;
use bot_host_sdk::EnvSpec;
use tch::nn::Module;
use tch::{Kind, Tensor, nn};

use crate::hyper::OracleHyper;
use nets::{Codebook, LstmCell, ObsDecoder, ObsEncoder, mlp};

/// The recurrent state of a batch of rows: `h`, `c` `[B, deter]` and the quantised `z` `[B, stoch]`.
#[derive(Debug)]
pub struct RssmState {
    pub h: Tensor,
    pub c: Tensor,
    pub z: Tensor,
}

impl RssmState {
    pub fn zeros(rows: i64, deter: i64, stoch: i64, device: tch::Device) -> RssmState {
        let z = |n| Tensor::zeros([rows, n], (Kind::Float, device));
        RssmState {
            h: z(deter),
            c: z(deter),
            z: z(stoch),
        }
    }

    /// Rows where `keep` `[B, 1]` is 0 start afresh (episode starts).
    pub fn masked(&self, keep: &Tensor) -> RssmState {
        RssmState {
            h: &self.h * keep,
            c: &self.c * keep,
            z: &self.z * keep,
        }
    }

    pub fn detach(&self) -> RssmState {
        RssmState {
            h: self.h.detach(),
            c: self.c.detach(),
            z: self.z.detach(),
        }
    }

    pub fn select(&self, idx: &Tensor) -> RssmState {
        RssmState {
            h: self.h.index_select(0, idx),
            c: self.c.index_select(0, idx),
            z: self.z.index_select(0, idx),
        }
    }

    pub fn cat(parts: &[RssmState]) -> RssmState {
        let f =
            |g: fn(&RssmState) -> &Tensor| Tensor::cat(&parts.iter().map(g).collect::<Vec<_>>(), 0);
        RssmState {
            h: f(|s| &s.h),
            c: f(|s| &s.c),
            z: f(|s| &s.z),
        }
    }
}

/// A diagonal Gaussian `[B, D]`.
#[derive(Debug)]
pub struct Gaussian {
    pub mean: Tensor,
    pub std: Tensor,
}

impl Gaussian {
    fn from_raw(raw: &Tensor, min_std: f64) -> Gaussian {
        let parts = raw.chunk(2, 1);
        Gaussian {
            mean: parts[0].shallow_clone(),
            std: parts[1].softplus() + min_std,
        }
    }

    pub fn rsample(&self) -> Tensor {
        &self.mean + &self.std * self.mean.randn_like()
    }

    /// Differential entropy `[B]`: `sum log sigma + D/2 log(2 pi e)`.
    pub fn entropy(&self) -> Tensor {
        let d = self.mean.size()[1] as f64;
        self.std.log().sum_dim_intlist(1, false, Kind::Float)
            + 0.5 * d * (2.0 * std::f64::consts::PI * std::f64::consts::E).ln()
    }

    /// `KL(self || other)` `[B]`, summed over dimensions.
    pub fn kl(&self, other: &Gaussian) -> Tensor {
        let vr = (&self.std / &other.std).square();
        let t = (&self.mean - &other.mean) / &other.std;
        ((vr + t.square() - 1.0) * 0.5 - self.std.log() + other.std.log()).sum_dim_intlist(
            1,
            false,
            Kind::Float,
        )
    }
}

/// What one observed step produced.
#[derive(Debug)]
pub struct Observed {
    pub state: RssmState,
    pub prior: Gaussian,
    pub post: Gaussian,
    /// VQ loss per row `[B]`.
    pub vq: Tensor,
    /// The latent before quantisation `[B, stoch]` and its codebook index `[B]`.
    pub z_e: Tensor,
    pub code: Tensor,
}

#[derive(Debug)]
pub struct WorldModel {
    pub norm: nets::Normaliser,
    pub enc: ObsEncoder,
    lstm: LstmCell,
    prior: nn::Sequential,
    post: nn::Sequential,
    pub codebook: Codebook,
    pub dec: ObsDecoder,
    reward: nn::Sequential,
    done: nn::Sequential,
    cost: nn::Sequential,
    legal: nn::Sequential,
    pub space: ActionSpace,
    offsets: Tensor,
    pub deter: i64,
    pub stoch: i64,
    min_std: f64,
    beta_vq: f64,
}

impl WorldModel {
    pub fn new(
        p: &nn::Path<'_>,
        spec: &EnvSpec,
        h: &OracleHyper,
    ) -> Result<WorldModel, bot_host_nn::NnError> {
        let space = ActionSpace::new(spec)?;
        if spec.planes.is_empty() && spec.vector.is_empty() {
            return Err(bot_host_nn::NnError::Spec(format!(
                "env `{}` has neither planes nor a vector to observe",
                spec.name
            )));
        }
        let w = h.wm_width;
        let l = space.logits_len() as i64;
        let feat = h.deter + h.stoch;
        let c0 = h.wm_channels[0];
        Ok(WorldModel {
            norm: nets::Normaliser::new(spec, p.device()),
            enc: ObsEncoder::new(&(p / "enc"), spec, &h.wm_channels, w),
            lstm: LstmCell::new(&(p / "rssm"), h.stoch + l, h.deter),
            prior: mlp(p / "prior", h.deter, w, 2 * h.stoch),
            post: mlp(p / "post", h.deter + w, w, 2 * h.stoch),
            codebook: Codebook::new(&(p / "vq"), h.codebook, h.stoch),
            dec: ObsDecoder::new(&(p / "dec"), spec, feat, w, c0, h.obs_min_std),
            reward: mlp(p / "reward", feat, w, 2 * l),
            done: mlp(p / "done", feat, w, l),
            cost: mlp(p / "cost", feat, w, 2),
            legal: mlp(p / "legal", feat, w, l),
            offsets: branch_offsets(&space, p.device()),
            space,
            deter: h.deter,
            stoch: h.stoch,
            min_std: h.min_std,
            beta_vq: h.beta_vq,
        })
    }

    pub fn feat_dim(&self) -> i64 {
        self.deter + self.stoch
    }

    /// `x_t` `[B, width]` of a batch of observations.
    pub fn encode(&self, obs: &Obs) -> Tensor {
        self.enc
            .forward(&self.norm.planes(obs), &self.norm.vector(obs))
    }

    /// The one-hot `[B, L]` of action rows `[B, K]` (i64 values).
    pub fn one_hot(&self, actions: &Tensor) -> Tensor {
        let b = actions.size()[0];
        let idx = actions + &self.offsets;
        Tensor::zeros(
            [b, self.space.logits_len() as i64],
            (Kind::Float, actions.device()),
        )
        .scatter_value(1, &idx, 1.0)
    }

    /// The deterministic transition and the prior: `(h_t, c_t, prior)`.
    pub fn transition(&self, state: &RssmState, action: &Tensor) -> (Tensor, Tensor, Gaussian) {
        let input = Tensor::cat(&[&state.z, action], 1);
        let (h, c) = self.lstm.step(&input, &state.h, &state.c);
        let prior = Gaussian::from_raw(&self.prior.forward(&h), self.min_std);
        (h, c, prior)
    }

    /// One observed step from `state` after `action` (one-hot `[B, L]`) with encoded `x`;
    /// the posterior is sampled when `sample`, else its mean is used.
    pub fn observe(
        &self,
        state: &RssmState,
        action: &Tensor,
        x: &Tensor,
        sample: bool,
    ) -> Observed {
        let (h, c, prior) = self.transition(state, action);
        let post = Gaussian::from_raw(&self.post.forward(&Tensor::cat(&[&h, x], 1)), self.min_std);
        let z_e = if sample {
            post.rsample()
        } else {
            post.mean.shallow_clone()
        };
        let (z, vq, code) = self.codebook.quantize(&z_e, self.beta_vq);
        Observed {
            state: RssmState { h, c, z },
            prior,
            post,
            vq,
            z_e,
            code,
        }
    }

    /// One imagined step (prior sample, quantised): the next state and the prior.
    pub fn imagine(&self, state: &RssmState, action: &Tensor) -> (RssmState, Gaussian) {
        let (h, c, prior) = self.transition(state, action);
        let (z, _, _) = self.codebook.quantize(&prior.rsample(), self.beta_vq);
        (RssmState { h, c, z }, prior)
    }

    /// The model features `concat(h, z)` `[B, deter + stoch]` the actors see.
    pub fn features(state: &RssmState) -> Tensor {
        Tensor::cat(&[&state.h, &state.z], 1)
    }

    /// Per-logit reward mean and variance `[B, L]` each.
    pub fn reward_logits(&self, feat: &Tensor) -> (Tensor, Tensor) {
        let parts = self.reward.forward(feat).chunk(2, 1);
        let var = parts[1].clamp(-8.0, 6.0).exp();
        (parts[0].shallow_clone(), var)
    }

    /// Sum over the branches of action rows `[B, K]` of per-logit values `[B, L]`: `[B]`.
    pub fn of_action(&self, per_logit: &Tensor, actions: &Tensor) -> Tensor {
        per_logit
            .gather(1, &(actions + &self.offsets), false)
            .sum_dim_intlist(1, false, Kind::Float)
    }

    /// The reward of taking `actions` in `feat`: mean and variance `[B]`.
    pub fn reward(&self, feat: &Tensor, actions: &Tensor) -> (Tensor, Tensor) {
        let (m, v) = self.reward_logits(feat);
        (self.of_action(&m, actions), self.of_action(&v, actions))
    }

    /// The termination logit of taking `actions` in `feat` `[B]`.
    pub fn done_logit(&self, feat: &Tensor, actions: &Tensor) -> Tensor {
        self.of_action(&self.done.forward(feat), actions)
    }

    /// Legality logits per logit `[B, L]` (ours: the mask head imagination uses), trained on
    /// the real masks with the gradient stopped into the model.
    pub fn legal_logits(&self, feat: &Tensor) -> Tensor {
        self.legal.forward(&feat.detach())
    }

    /// The predicted legal mask `[B, L]` bool.
    pub fn legal(&self, feat: &Tensor) -> Tensor {
        self.legal_logits(feat).gt(0.0)
    }

    /// The cost `C(z)`: normalised distance to the positive terminal state, mean in `(0, 1)`
    /// and log-std `[B]`, from features with the gradient stopped (the cost head never
    /// shapes the model).
    pub fn cost(&self, feat: &Tensor) -> (Tensor, Tensor) {
        let parts = self.cost.forward(&feat.detach()).chunk(2, 1);
        (
            parts[0].squeeze_dim(1).sigmoid(),
            parts[1].squeeze_dim(1).clamp(-5.0, 1.0),
        )
    }
}
