//! The ensemble as a whole (seed eq. 30, docs/oracle.md "Acting"): the five members built in
//! their fixed order, one decision for a batch of model states (Psi once, every member's
//! utility and choice, the vote: all batched, one forward pass per network), and one training
//! round in imagination (each member imagines its own rollouts from the same real starts).
//!
//! It also owns [`Belief`], the per-row model state of rows acting in real environments: the
//! posterior step of every observation, reset at episode starts.

use bot_host_nn::NnError;
use bot_host_nn::obs::Obs;
use bot_host_sdk::EnvSpec;
use tch::{Device, Kind, Tensor};

use crate::hyper::OracleHyper;
use crate::imagine::imagine;
use crate::members::ac::{AcKind, AcMember};
use crate::members::q::QMember;
use crate::members::{Member, NAMES, latent_spec};
use crate::utility::{choose_all, psi, psi_inputs, utility, vote};
use crate::world_model::{RssmState, WorldModel};

pub struct Ensemble {
    pub members: Vec<Box<dyn Member>>,
}

impl std::fmt::Debug for Ensemble {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = self.members.iter().map(|m| m.name()).collect();
        f.debug_struct("Ensemble").field("members", &names).finish()
    }
}

/// What one decision gave.
#[derive(Debug)]
pub struct Decision {
    /// The vote `[B, K]` i64.
    pub actions: Tensor,
    /// Fraction of (member, branch) choices equal to the vote.
    pub agreement: f64,
}

impl Ensemble {
    /// The five members for `spec` over features of `feat_dim`; `train` adds optimisers and
    /// target or behaviour copies.
    pub fn new(
        spec: &EnvSpec,
        feat_dim: i64,
        h: &OracleHyper,
        device: Device,
        train: bool,
    ) -> Result<Ensemble, NnError> {
        let latent = latent_spec(spec, feat_dim as usize);
        let mut members: Vec<Box<dyn Member>> = Vec::with_capacity(5);
        for name in NAMES {
            members.push(match name {
                "a2c" => Box::new(AcMember::new(AcKind::A2c, &latent, h, device, train)?),
                "dqn" => Box::new(QMember::new(false, &latent, h, device, train)?),
                "rainbow" => Box::new(QMember::new(true, &latent, h, device, train)?),
                "impala" => Box::new(AcMember::new(AcKind::Impala, &latent, h, device, train)?),
                _ => Box::new(AcMember::new(AcKind::Ppo, &latent, h, device, train)?),
            });
        }
        Ok(Ensemble { members })
    }

    /// The ensemble's action for rows in model state `state` with legal masks `mask` `[B, L]`:
    /// every member picks its legal value of highest `U` per branch, then the majority vote.
    pub fn decide(
        &self,
        wm: &WorldModel,
        state: &RssmState,
        mask: &Tensor,
        h: &OracleHyper,
    ) -> Decision {
        let _g = tch::no_grad_guard();
        let feat = WorldModel::features(state);
        let (ent, rew) = psi_inputs(wm, state, &feat, h.psi_exact_max);
        let p = psi(&ent, &rew, mask, &wm.space, h.psi_w, h.psi_reward_floor);
        let pis: Vec<Tensor> = self.members.iter().map(|m| m.pi(&feat, mask)).collect();
        let utilities = utility(&p.unsqueeze(0), &Tensor::stack(&pis, 0), h.rho);
        let choices = choose_all(&utilities, mask, &wm.space);
        let actions = vote(&choices, &utilities, mask, &wm.space);
        let same = choices
            .eq_tensor(&actions.unsqueeze(0))
            .to_kind(Kind::Float);
        let agreement = f64::try_from(same.mean(Kind::Float)).unwrap_or(f64::NAN);
        Decision { actions, agreement }
    }

    /// One update of every member on its own imagined rollouts from `starts` (masks `mask`).
    /// Returns each member's loss and the mean imagined reward.
    pub fn train(
        &mut self,
        wm: &WorldModel,
        starts: &RssmState,
        mask: &Tensor,
        h: &OracleHyper,
    ) -> ([f64; 5], f64) {
        let mut losses = [f64::NAN; 5];
        let mut reward = 0.0;
        for (i, m) in self.members.iter_mut().enumerate() {
            let traj = imagine(wm, starts, mask, m.as_mut(), h);
            reward += f64::try_from(traj.rewards.mean(Kind::Float)).unwrap_or(f64::NAN) / 5.0;
            losses[i] = m.train(&traj);
        }
        (losses, reward)
    }
}

/// The model state of rows acting in real envs, with the action each took last.
#[derive(Debug)]
pub struct Belief {
    pub state: RssmState,
    /// One-hot of the last action `[rows, L]`.
    pub prev: Tensor,
}

impl Belief {
    pub fn new(wm: &WorldModel, rows: i64, device: Device) -> Belief {
        Belief {
            state: RssmState::zeros(rows, wm.deter, wm.stoch, device),
            prev: Tensor::zeros([rows, wm.space.logits_len() as i64], (Kind::Float, device)),
        }
    }

    pub fn rows(&self) -> i64 {
        self.prev.size()[0]
    }

    /// Make room for at least `rows` rows (new rows start afresh).
    pub fn grow(&mut self, wm: &WorldModel, rows: i64) {
        let have = self.rows();
        if rows <= have {
            return;
        }
        let extra = Belief::new(wm, rows - have, self.prev.device());
        self.state = RssmState::cat(&[self.state.detach(), extra.state]);
        self.prev = Tensor::cat(&[&self.prev, &extra.prev], 0);
    }

    /// Rows `index` (i64 `[B]`) observe `obs` (posterior mean, no sampling); returns their new
    /// state (also stored).
    pub fn observe(&mut self, wm: &WorldModel, obs: &Obs, index: &Tensor) -> RssmState {
        let _g = tch::no_grad_guard();
        let state = self.state.select(index);
        let prev = self.prev.index_select(0, index);
        let o = wm.observe(&state, &prev, &wm.encode(obs), false);
        let _ = self.state.h.index_copy_(0, index, &o.state.h);
        let _ = self.state.c.index_copy_(0, index, &o.state.c);
        let _ = self.state.z.index_copy_(0, index, &o.state.z);
        o.state
    }

    /// Record the actions `[B, K]` rows `index` took.
    pub fn acted(&mut self, wm: &WorldModel, actions: &Tensor, index: &Tensor) {
        let _g = tch::no_grad_guard();
        let _ = self.prev.index_copy_(0, index, &wm.one_hot(actions));
    }

    /// Row `row` starts a new episode.
    pub fn reset_row(&mut self, row: i64) {
        let _g = tch::no_grad_guard();
        for t in [&self.state.h, &self.state.c, &self.state.z, &self.prev] {
            let _ = t.get(row).zero_();
        }
    }

    /// Rows start afresh where `done` `[rows]` is 1.
    pub fn reset_done(&mut self, done: &Tensor) {
        let _g = tch::no_grad_guard();
        let keep = done.ones_like().g_sub(done).unsqueeze(1);
        self.state = self.state.masked(&keep);
        self.prev = &self.prev * &keep;
    }
}
