//! Playing from a checkpoint: [`load_agent`] finds the file (a checkpoint, or a training
//! folder's final.safetensors, else its newest checkpoint), refuses one trained for another
//! spec or damaged, rebuilds the network from the hyperparameters it stores, and returns an
//! [`Agent`] that acts on a batch of rows in one forward pass on the chosen device.
//!
//! Policy-gradient agents sample from their masked policy with a per-row RNG seeded at every
//! episode start (so play is reproducible on any device and batch size) unless `greedy`;
//! Q-learning agents take the legal action of highest (expected) value, noise off, except
//! with probability epsilon a uniformly drawn legal one: the papers' evaluation protocols
//! (0.05 for DQN, Mnih et al. 2015; 0.001 for Rainbow, Hessel et al. 2018), which also keep
//! a deterministic greedy policy from looping forever in a deterministic game.

use std::path::{Path, PathBuf};

use bot_host_nn::checkpoint::{Checkpoint, SpecFingerprint};
use bot_host_nn::dist::{MaskedCategorical, argmax_row, sample_row};
use bot_host_nn::obs::{Obs, ObsDims, ObsRows};
use bot_host_nn::{ActionSpace, ActorCritic, QNetwork};
use bot_host_policy::random::sample_legal;
use bot_host_policy::{Agent, Batch};
use bot_host_sdk::{EnvSpec, Rng, rng::mix_seed};
use tch::{Device, Kind, Tensor, nn};

use crate::LearnError;
use crate::algorithm::{ALGORITHMS, ModelFree, Play, load_agent_from};
use crate::onpolicy::to_host;
use crate::run::checkpoints;

/// How a loaded agent acts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AgentOptions {
    /// Policy-gradient agents: take the most likely legal action instead of sampling.
    pub greedy: bool,
    /// Q-learning agents: the chance of a uniformly drawn legal action instead of the greedy
    /// one (`None`: the algorithm's evaluation epsilon, 0.05 for DQN and 0.001 for Rainbow).
    pub epsilon: Option<f64>,
}

/// The network of a checkpoint.
#[derive(Debug)]
pub(crate) enum Policy {
    ActorCritic(Box<ActorCritic>),
    /// Q values, or C51 logits with their support `[atoms]`.
    Q(Box<QNetwork>, Option<Tensor>),
}

/// The checkpoint file `path` names: itself, or in a folder final.safetensors, else the
/// newest `checkpoint-<n>.safetensors`.
pub fn resolve_checkpoint(path: &Path) -> Result<PathBuf, LearnError> {
    if !path.is_dir() {
        if path.exists() {
            return Ok(path.to_owned());
        }
        return Err(LearnError::run(
            path,
            "no such checkpoint file or training folder",
        ));
    }
    let fin = path.join("final.safetensors");
    if fin.is_file() {
        return Ok(fin);
    }
    checkpoints(path).pop().map(|(_, p)| p).ok_or_else(|| {
        LearnError::run(
            path,
            "holds neither final.safetensors nor checkpoint-<step>.safetensors",
        )
    })
}

/// Load the agent of a checkpoint file or training folder for `spec`, on `device`, by the
/// algorithm (of [`ALGORITHMS`]) its metadata names.
pub fn load_agent(
    path: &Path,
    spec: &EnvSpec,
    device: Device,
) -> Result<Box<dyn Agent>, LearnError> {
    load_agent_with(path, spec, device, AgentOptions::default())
}

pub fn load_agent_with(
    path: &Path,
    spec: &EnvSpec,
    device: Device,
    opts: AgentOptions,
) -> Result<Box<dyn Agent>, LearnError> {
    Ok(load_agent_from(&ALGORITHMS, path, spec, device, opts)?)
}

/// An agent acting from a checkpoint.
#[derive(Debug)]
pub struct LearnedAgent {
    name: String,
    policy: Policy,
    _vs: nn::VarStore,
    device: Device,
    space: ActionSpace,
    obs: ObsRows,
    rngs: Vec<Rng>,
    greedy: bool,
    epsilon: f64,
    nvec: Vec<u32>,
}

/// Refuses a checkpoint (read from `file`) whose EnvSpec fingerprint is not `spec`'s.
pub fn ensure_trained_for(
    ckpt: &Checkpoint,
    file: &Path,
    spec: &EnvSpec,
) -> Result<(), LearnError> {
    let fp = SpecFingerprint::of(spec);
    if ckpt.meta.spec.hash != fp.hash {
        return Err(LearnError::SpecMismatch {
            path: file.display().to_string(),
            trained: ckpt.meta.spec.to_string(),
            env: fp.to_string(),
        });
    }
    Ok(())
}

impl LearnedAgent {
    /// The agent of `algo` playing from `ckpt` (read from `file`).
    pub(crate) fn from_checkpoint(
        algo: &ModelFree,
        file: &Path,
        ckpt: &Checkpoint,
        spec: &EnvSpec,
        device: Device,
        opts: AgentOptions,
    ) -> Result<LearnedAgent, LearnError> {
        ensure_trained_for(ckpt, file, spec)?;
        let vs = nn::VarStore::new(device);
        let hyper = &ckpt.meta.hyper;
        let (policy, epsilon) = match &algo.play {
            Play::Policy => {
                let net = net_of(file, hyper)?;
                let model = ActorCritic::new(&(vs.root() / "model"), spec, &net)?;
                (Policy::ActorCritic(Box::new(model)), 0.0)
            }
            Play::Q { network, epsilon } => {
                let (mut q, support) = network(&vs, spec, hyper)?;
                q.set_noise(false);
                (
                    Policy::Q(Box::new(q), support),
                    opts.epsilon.unwrap_or(*epsilon),
                )
            }
        };
        ckpt.load_vars(&vs, "")?;
        Ok(LearnedAgent {
            name: format!("{}:{}", algo.name, file.display()),
            policy,
            _vs: vs,
            device,
            space: ActionSpace::new(spec)?,
            nvec: spec.action.nvec.clone(),
            obs: ObsRows::new(ObsDims::new(spec)),
            rngs: Vec::new(),
            greedy: opts.greedy,
            epsilon,
        })
    }

    fn rng(&mut self, row: usize) -> &mut Rng {
        while self.rngs.len() <= row {
            let seed = mix_seed(0x4147_454E_5400 ^ self.rngs.len() as u64);
            self.rngs.push(Rng::seed(seed));
        }
        &mut self.rngs[row]
    }
}

/// Masked policy probabilities `[B * L]` on the host.
pub(crate) fn policy_probs(m: &ActorCritic, obs: &Obs) -> Vec<f32> {
    let _g = tch::no_grad_guard();
    let (logits, _) = m.forward(obs);
    to_host(&MaskedCategorical::new(&logits, &obs.mask, &m.space).probs())
}

/// Q values `[B * L]` on the host (expected values over `support` for C51 heads).
pub(crate) fn q_values(q: &QNetwork, support: Option<&Tensor>, obs: &Obs) -> Vec<f32> {
    let _g = tch::no_grad_guard();
    let out = q.forward(obs);
    let values = match support {
        Some(z) => (out.softmax(-1, Kind::Float) * z).sum_dim_intlist(-1, false, Kind::Float),
        None => out.squeeze_dim(-1),
    };
    to_host(&values)
}

/// A learner's network as this crate's tests probe it.
#[cfg(test)]
#[derive(Debug)]
pub enum Net<'a> {
    Policy(&'a ActorCritic),
    /// With its C51 support, if any; noise is off while probed.
    Q(&'a mut QNetwork, Option<&'a Tensor>),
}

#[cfg(test)]
impl Net<'_> {
    fn scores(&mut self, rows: &ObsRows, device: Device) -> (Vec<f32>, ActionSpace) {
        let obs = rows.to_tensors(device);
        match self {
            Net::Policy(m) => (policy_probs(m, &obs), m.space.clone()),
            Net::Q(q, support) => {
                q.set_noise(false);
                let s = q_values(q, *support, &obs);
                q.set_noise(true);
                (s, q.space.clone())
            }
        }
    }

    /// Its greedy actions for `rows`.
    pub fn greedy(mut self, rows: &ObsRows, device: Device) -> Vec<i32> {
        let (scores, space) = self.scores(rows, device);
        greedy(&scores, rows, &space)
    }

    /// Its value of each of `rows` (Q networks: the highest Q of the row).
    pub fn value(mut self, rows: &ObsRows, device: Device) -> Vec<f32> {
        match self {
            Net::Policy(m) => crate::onpolicy::state_values(m, rows, device),
            Net::Q(..) => row_max(&self.scores(rows, device).0, rows.rows),
        }
    }
}

/// The legal value of highest score of every branch of every row.
#[cfg(test)]
pub(crate) fn greedy(scores: &[f32], rows: &ObsRows, space: &ActionSpace) -> Vec<i32> {
    let (l, a) = (space.logits_len(), space.action_len());
    let mut out = vec![0i32; rows.rows * a];
    for r in 0..rows.rows {
        argmax_row(
            &scores[r * l..(r + 1) * l],
            rows.mask_row(r),
            space,
            &mut out[r * a..(r + 1) * a],
        );
    }
    out
}

/// The highest score of each of `rows` rows.
#[cfg(test)]
pub(crate) fn row_max(scores: &[f32], rows: usize) -> Vec<f32> {
    let l = scores.len() / rows.max(1);
    scores
        .chunks(l.max(1))
        .map(|c| c.iter().copied().fold(f32::NEG_INFINITY, f32::max))
        .collect()
}

fn net_of(file: &Path, hyper: &serde_json::Value) -> Result<bot_host_nn::NetConfig, LearnError> {
    serde_json::from_value(hyper.clone()).map_err(|e| {
        LearnError::run(
            file,
            format!("corrupt hyperparameters in its metadata: {e}"),
        )
    })
}

impl Agent for LearnedAgent {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self, row: usize, seed: u64) {
        *self.rng(row) = Rng::seed(mix_seed(seed ^ 0x004C_4541_524E_4544));
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        if rows.is_empty() {
            return;
        }
        self.obs.clear();
        rows.iter().for_each(|&r| self.obs.push_batch_row(batch, r));
        let _g = tch::no_grad_guard();
        let obs = self.obs.to_tensors(self.device);
        let (l, a) = (self.space.logits_len(), self.space.action_len());
        let (scores, sample) = match &self.policy {
            Policy::ActorCritic(m) => (policy_probs(m, &obs), !self.greedy),
            Policy::Q(q, support) => (q_values(q, support.as_ref(), &obs), false),
        };
        for (i, &r) in rows.iter().enumerate() {
            let s = &scores[i * l..(i + 1) * l];
            let mask = &batch.mask_row(r)[..l];
            let out = &mut actions[r * a..(r + 1) * a];
            self.rng(r);
            let rng = &mut self.rngs[r];
            if sample {
                sample_row(s, mask, &self.space, rng, out);
            } else if self.epsilon > 0.0 && rng.unit() < self.epsilon {
                sample_legal(&self.nvec, mask, rng, out);
            } else {
                argmax_row(s, mask, &self.space, out);
            }
        }
    }
}
