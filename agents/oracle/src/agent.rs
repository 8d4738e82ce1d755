//! Playing from an S-ORACLE checkpoint: [`load_agent`] finds the file (a checkpoint, or a
//! training folder's final.safetensors, else its newest checkpoint), refuses one written by
//! another algorithm or for another spec, rebuilds the world model and the five members from
//! the hyperparameters it stores, and returns an [`Agent`] that decides for a batch of rows in
//! one batched pass: posterior step, Psi, five utilities, the vote.
//!
//! Each row's model state (LSTM state, latent, last action) is kept across its steps and reset
//! when the runner calls [`Agent::reset`] for it (an episode start). The posterior mean is used
//! (no sampling), so play is deterministic unless `play_epsilon` > 0, in which case a row draws
//! a uniformly random legal action with that chance from a stream seeded at its episode start.

use std::path::Path;

use bot_host_learners::agent::ensure_trained_for;
use bot_host_learners::{LearnError, resolve_checkpoint};
use bot_host_nn::checkpoint::Checkpoint;
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_policy::random::sample_legal;
use bot_host_policy::{Agent, Batch};
use bot_host_sdk::{EnvSpec, Rng, rng::mix_seed};
use tch::{Device, Kind, Tensor, nn};

use crate::ensemble::{Belief, Ensemble};
use crate::hyper::OracleHyper;
use crate::learner::world_model;
use crate::world_model::WorldModel;
use crate::{ALGORITHM, to_host};

/// `[world-model updates, SWA snapshots, offline phase done]` of a checkpoint.
pub(crate) fn counters(ckpt: &Checkpoint) -> Result<[i64; 3], LearnError> {
    let bad = |what: &str| LearnError::Run {
        path: ckpt.path.display().to_string(),
        what: what.into(),
    };
    let t = ckpt
        .tensors
        .get("counters")
        .ok_or_else(|| bad("tensor `counters` is missing"))?;
    let v: Vec<i64> = Vec::try_from(t.view([-1]).to_kind(Kind::Int64))
        .map_err(|e| bad(&format!("tensor `counters`: {e}")))?;
    if v.len() != 3 {
        return Err(bad("tensor `counters` must hold 3 values"));
    }
    Ok([v[0], v[1], v[2]])
}

/// An agent acting from an S-ORACLE checkpoint.
pub struct OracleAgent {
    name: String,
    h: OracleHyper,
    _vs: nn::VarStore,
    wm: WorldModel,
    ens: Ensemble,
    belief: Belief,
    device: Device,
    obs: ObsRows,
    rngs: Vec<Rng>,
    nvec: Vec<u32>,
    alen: usize,
}

impl std::fmt::Debug for OracleAgent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OracleAgent")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// Load the S-ORACLE agent of a checkpoint file or training folder for `spec`, on `device`.
pub fn load_agent(
    path: &Path,
    spec: &EnvSpec,
    device: Device,
) -> Result<Box<dyn Agent>, LearnError> {
    Ok(Box::new(OracleAgent::load(path, spec, device)?))
}

impl OracleAgent {
    pub fn load(path: &Path, spec: &EnvSpec, device: Device) -> Result<OracleAgent, LearnError> {
        let file = resolve_checkpoint(path)?;
        OracleAgent::from_checkpoint(&file, &Checkpoint::load(&file)?, spec, device)
    }

    /// The agent of `ckpt` (read from `file`).
    pub fn from_checkpoint(
        file: &Path,
        ckpt: &Checkpoint,
        spec: &EnvSpec,
        device: Device,
    ) -> Result<OracleAgent, LearnError> {
        if ckpt.meta.algorithm != ALGORITHM {
            return Err(LearnError::Run {
                path: file.display().to_string(),
                what: format!(
                    "was trained with `{}`, not `{ALGORITHM}` (load it with bot_host_learners::load_agent)",
                    ckpt.meta.algorithm
                ),
            });
        }
        ensure_trained_for(ckpt, file, spec)?;
        let stored = ckpt.meta.hyper.as_object().cloned().unwrap_or_default();
        let h = OracleHyper::from_overrides(&stored).map_err(|e| LearnError::Run {
            path: file.display().to_string(),
            what: format!("corrupt hyperparameters in its metadata: {e}"),
        })?;
        let vs = nn::VarStore::new(device);
        let wm = world_model(&vs, spec, &h)?;
        let [_, swa_n, _] = counters(ckpt)?;
        let prefix = if h.swa_use && swa_n > 0 { "swa." } else { "" };
        ckpt.load_vars(&vs, prefix)?;
        let mut ens = Ensemble::new(spec, wm.feat_dim(), &h, device, false)?;
        for m in &mut ens.members {
            m.restore(ckpt)?;
            m.set_eval();
        }
        Ok(OracleAgent {
            name: format!("{ALGORITHM}:{}", file.display()),
            belief: Belief::new(&wm, 0, device),
            obs: ObsRows::new(ObsDims::new(spec)),
            rngs: Vec::new(),
            nvec: spec.action.nvec.clone(),
            alen: spec.action.len(),
            h,
            _vs: vs,
            wm,
            ens,
            device,
        })
    }

    /// An agent with freshly initialised weights (for benchmarks and tests of the decision
    /// path; it plays no better than chance).
    pub fn untrained(
        spec: &EnvSpec,
        h: &OracleHyper,
        device: Device,
    ) -> Result<OracleAgent, LearnError> {
        h.validate()?;
        let vs = nn::VarStore::new(device);
        let wm = world_model(&vs, spec, h)?;
        let mut ens = Ensemble::new(spec, wm.feat_dim(), h, device, false)?;
        ens.members.iter_mut().for_each(|m| m.set_eval());
        Ok(OracleAgent {
            name: format!("{ALGORITHM}:untrained"),
            belief: Belief::new(&wm, 0, device),
            obs: ObsRows::new(ObsDims::new(spec)),
            rngs: Vec::new(),
            nvec: spec.action.nvec.clone(),
            alen: spec.action.len(),
            h: h.clone(),
            _vs: vs,
            wm,
            ens,
            device,
        })
    }

    fn ensure_rows(&mut self, rows: usize) {
        self.belief.grow(&self.wm, rows as i64);
        while self.rngs.len() < rows {
            let seed = mix_seed(0x4F52_4143_4C45 ^ self.rngs.len() as u64);
            self.rngs.push(Rng::seed(seed));
        }
    }
}

impl Agent for OracleAgent {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self, row: usize, seed: u64) {
        self.ensure_rows(row + 1);
        self.belief.reset_row(row as i64);
        self.rngs[row] = Rng::seed(mix_seed(seed ^ 0x4F52_4143_4C45));
    }

    fn act(&mut self, batch: &Batch<'_>, rows: &[usize], actions: &mut [i32]) {
        let Some(&max) = rows.iter().max() else {
            return;
        };
        self.ensure_rows(max + 1);
        self.obs.clear();
        rows.iter().for_each(|&r| self.obs.push_batch_row(batch, r));
        let _g = tch::no_grad_guard();
        let obs = self.obs.to_tensors(self.device);
        let idx: Vec<i64> = rows.iter().map(|&r| r as i64).collect();
        let idx = Tensor::from_slice(&idx).to_device(self.device);
        let state = self.belief.observe(&self.wm, &obs, &idx);
        let d = self.ens.decide(&self.wm, &state, &obs.mask, &self.h);
        let chosen = to_host(&d.actions);
        let a = self.alen;
        for (i, &r) in rows.iter().enumerate() {
            let out = &mut actions[r * a..(r + 1) * a];
            let rng = &mut self.rngs[r];
            if self.h.play_epsilon > 0.0 && rng.unit() < self.h.play_epsilon {
                sample_legal(&self.nvec, batch.mask_row(r), rng, out);
            } else {
                for (o, &v) in out.iter_mut().zip(&chosen[i * a..(i + 1) * a]) {
                    *o = v as i32;
                }
            }
        }
        let taken: Vec<i64> = rows
            .iter()
            .flat_map(|&r| actions[r * a..(r + 1) * a].iter().map(|&v| i64::from(v)))
            .collect();
        let taken = Tensor::from_slice(&taken)
            .view([rows.len() as i64, a as i64])
            .to_device(self.device);
        self.belief.acted(&self.wm, &taken, &idx);
    }
}
