//! What the on-policy learners (PPO, A2C) and IMPALA share: their policy network, acting
//! with a masked policy on a batch of rows, bootstrapping past time limits, and collecting a
//! `T`-step rollout from the workers with its GAE advantages.

use bot_host_nn::dist::{MaskedCategorical, sample_row};
use bot_host_nn::obs::{Obs, ObsRows};
use bot_host_nn::{ActionSpace, ActorCritic, NetConfig, returns};
use bot_host_sdk::{EnvSpec, Rng};
use tch::{Device, Kind, Tensor, nn};

use crate::LearnError;
use crate::envs::Workers;
use crate::run::Ctx;

pub(crate) use bot_host_nn::to_host;

/// The policy network `model` of a spec on `device` (also what `load_agent` rebuilds).
pub(crate) fn actor_critic(
    spec: &EnvSpec,
    net: &NetConfig,
    device: Device,
) -> Result<(nn::VarStore, ActorCritic), LearnError> {
    let vs = nn::VarStore::new(device);
    let model = ActorCritic::new(&(vs.root() / "model"), spec, net)?;
    Ok((vs, model))
}

/// One decision for every row of `rows` (already on the device as `obs`).
pub(crate) struct Acted {
    pub actions: Vec<i32>,
    /// `[B, action_len]` i64 on the device.
    pub action_tensor: Tensor,
    pub logp: Vec<f32>,
    pub values: Vec<f32>,
}

/// Sample from the masked policy (host-side, seeded) without building a graph.
pub(crate) fn act(model: &ActorCritic, rows: &ObsRows, obs: &Obs, rng: &mut Rng) -> Acted {
    let _g = tch::no_grad_guard();
    let space: &ActionSpace = &model.space;
    let (logits, value) = model.forward(obs);
    let dist = MaskedCategorical::new(&logits, &obs.mask, space);
    let probs = to_host(&dist.probs());
    let (l, a) = (space.logits_len(), space.action_len());
    let mut actions = vec![0i32; rows.rows * a];
    for r in 0..rows.rows {
        sample_row(
            &probs[r * l..(r + 1) * l],
            rows.mask_row(r),
            space,
            rng,
            &mut actions[r * a..(r + 1) * a],
        );
    }
    let action_tensor = Tensor::from_slice(&actions)
        .to_kind(Kind::Int64)
        .view([rows.rows as i64, a as i64])
        .to_device(obs.mask.device());
    let logp = to_host(&dist.log_prob(&action_tensor));
    Acted {
        actions,
        action_tensor,
        logp,
        values: to_host(&value),
    }
}

/// `gamma * V(final observation)` for each row truncated on the last step (`rows[k]` ended
/// on row `k` of `finals`), or nothing when no row was.
///
/// A truncated episode did not end: its return goes on past the cut. Adding this to the
/// reward of the cut step, while the step still counts as an end for the rollout (nothing is
/// carried across it), gives the target `r + gamma V(s_final)` of Pardo et al. (2018), the
/// same fix as Stable-Baselines3's on-policy collection.
pub(crate) fn truncation_bootstrap(
    model: &ActorCritic,
    rows: &[usize],
    finals: &ObsRows,
    gamma: f32,
    device: tch::Device,
) -> Vec<(usize, f32)> {
    if rows.is_empty() {
        return Vec::new();
    }
    rows.iter()
        .zip(state_values(model, finals, device))
        .map(|(&r, v)| (r, gamma * v))
        .collect()
}

/// The critic's `V` of every row of `rows`, without building a graph.
pub(crate) fn state_values(model: &ActorCritic, rows: &ObsRows, device: tch::Device) -> Vec<f32> {
    let _g = tch::no_grad_guard();
    to_host(&model.forward(&rows.to_tensors(device)).1)
}

/// `T` steps of every row, step-major (`index = t * rows + row`).
pub(crate) struct Rollout {
    pub obs: Vec<Obs>,
    pub actions: Vec<Tensor>,
    pub logp: Vec<f32>,
    pub values: Vec<f32>,
    pub rewards: Vec<f32>,
    pub dones: Vec<f32>,
    /// V of the observation after the last step, for bootstrapping.
    pub last_values: Vec<f32>,
}

impl Rollout {
    /// Observations `[T * rows, ...]` and actions `[T * rows, action_len]`, step-major.
    pub fn flat(&self) -> (Obs, Tensor) {
        (Obs::cat(&self.obs), Tensor::cat(&self.actions, 0))
    }
}

/// Run the policy for `steps` vector steps on every worker, counting them in `ctx`. The
/// rewards of steps that truncated an episode include [`truncation_bootstrap`].
fn collect(
    model: &ActorCritic,
    workers: &mut Workers,
    steps: usize,
    gamma: f32,
    ctx: &mut Ctx,
) -> Result<Rollout, LearnError> {
    let n = workers.rows;
    let mut ro = Rollout {
        obs: Vec::with_capacity(steps),
        actions: Vec::with_capacity(steps),
        logp: Vec::with_capacity(steps * n),
        values: Vec::with_capacity(steps * n),
        rewards: Vec::with_capacity(steps * n),
        dones: Vec::with_capacity(steps * n),
        last_values: Vec::new(),
    };
    for _ in 0..steps {
        let obs = workers.obs.to_tensors(ctx.device);
        let a = act(model, &workers.obs, &obs, &mut ctx.rng);
        workers.step(&a.actions)?;
        ctx.record(&workers.costs, &workers.episodes);
        ro.obs.push(obs);
        ro.actions.push(a.action_tensor);
        ro.logp.extend_from_slice(&a.logp);
        ro.values.extend_from_slice(&a.values);
        let at = ro.rewards.len();
        ro.rewards.extend_from_slice(&workers.rewards);
        let boot = truncation_bootstrap(
            model,
            &workers.truncated_rows,
            &workers.final_obs,
            gamma,
            ctx.device,
        );
        for (r, b) in boot {
            ro.rewards[at + r] += b;
        }
        ro.dones.extend_from_slice(&workers.dones);
    }
    ro.last_values = state_values(model, &workers.obs, ctx.device);
    Ok(ro)
}

/// [`collect`] `steps` steps, then GAE (`gamma`, `lambda`) over them: the rollout, its
/// advantages and its returns.
pub(crate) fn collect_with_gae(
    model: &ActorCritic,
    workers: &mut Workers,
    steps: usize,
    (gamma, lambda): (f64, f64),
    ctx: &mut Ctx,
) -> Result<(Rollout, Vec<f32>, Vec<f32>), LearnError> {
    let ro = collect(model, workers, steps, gamma as f32, ctx)?;
    let (adv, ret) = returns::gae(
        &ro.rewards,
        &ro.values,
        &ro.dones,
        &ro.last_values,
        gamma as f32,
        lambda as f32,
    );
    Ok((ro, adv, ret))
}

/// The explained variance of `values` as predictors of `returns` (CleanRL's diagnostic).
pub(crate) fn explained_variance(values: &[f32], returns: &[f32]) -> f64 {
    let n = returns.len().max(1) as f64;
    let mean = |x: &mut dyn Iterator<Item = f64>| x.sum::<f64>() / n;
    let my = mean(&mut returns.iter().map(|&y| f64::from(y)));
    let vy = mean(&mut returns.iter().map(|&y| (f64::from(y) - my).powi(2)));
    let md = mean(&mut returns.iter().zip(values).map(|(&y, &v)| f64::from(y - v)));
    let vd = mean(
        &mut returns
            .iter()
            .zip(values)
            .map(|(&y, &v)| (f64::from(y - v) - md).powi(2)),
    );
    if vy == 0.0 { f64::NAN } else { 1.0 - vd / vy }
}

/// A shuffled `0..n` from the learner's stream (Fisher-Yates), for minibatches.
pub(crate) fn permutation(n: usize, rng: &mut Rng) -> Vec<i64> {
    let mut p: Vec<i64> = (0..n as i64).collect();
    for i in (1..n).rev() {
        p.swap(i, rng.below(i + 1));
    }
    p
}
