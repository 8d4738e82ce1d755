//! The S-ORACLE learner (seed section 5.6 and 6, docs/oracle.md "Training schemes") behind
//! `bot_host_learners::Learner`, so it runs through `train_with` like every other algorithm.
//!
//! Scheme 1: every iteration collects `collect_steps` vector steps with the ensemble's vote
//! (a uniformly drawn legal action with the annealed exploration chance), stores them in the
//! sequence replay, then runs `wm_updates` world-model updates and `actor_updates` ensemble
//! rounds in imagination from the posterior states of the last model batch.
//! Scheme 2: phases by env step count: until `expert_steps` the expert agent acts and only the
//! world model learns; then one iteration of `offline_updates` ensemble rounds inside the model
//! (no env steps); then live play and learning as in scheme 1.

use bot_host_learners::envs::Workers;
use bot_host_learners::{Ctx, LearnError, Learner};
use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_policy::random::sample_legal;
use bot_host_policy::{Agent, Batch, PlanesRef, VecEnv};
use bot_host_sdk::EnvSpec;
use serde_json::{Map, Value};
use tch::{Device, Kind, Tensor, nn};

use crate::ensemble::{Belief, Ensemble};
use crate::hyper::OracleHyper;
use crate::replay::SeqReplay;
use crate::world_model::train::{LossParts, ModelTrainer, sequence_loss};
use crate::world_model::{RssmState, WorldModel};
use crate::{Mode, to_host};

const DIAG: [&str; 18] = [
    "wm_loss",
    "obs_nll",
    "reward_nll",
    "done_bce",
    "kl",
    "vq_loss",
    "cost_nll",
    "wm_grad_norm",
    "imagined_reward",
    "loss_a2c",
    "loss_dqn",
    "loss_rainbow",
    "loss_impala",
    "loss_ppo",
    "vote_agreement",
    "explore_epsilon",
    "swa_models",
    "phase",
];

/// The world model (online and SWA), the ensemble, the replay and the envs of one run.
pub struct Oracle {
    h: OracleHyper,
    spec: EnvSpec,
    scheme: Mode,
    wm_vs: nn::VarStore,
    wm: WorldModel,
    swa_vs: nn::VarStore,
    swa: WorldModel,
    trainer: ModelTrainer,
    ens: Ensemble,
    replay: SeqReplay,
    workers: Workers,
    belief: Belief,
    expert: Option<Box<dyn Agent + Send>>,
    offline_done: bool,
    rows: Tensor,
    prev_obs: ObsRows,
    prev_done: Vec<bool>,
    /// The last step's terminal flags (its ends, less the truncations).
    terminals: Vec<f32>,
    diag: [f64; 18],
}

/// The world model of a spec under `vs` (scope `wm`); also what `load_agent` rebuilds.
pub(crate) fn world_model(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    h: &OracleHyper,
) -> Result<WorldModel, LearnError> {
    Ok(WorldModel::new(&(vs.root() / "wm"), spec, h)?)
}

impl std::fmt::Debug for Oracle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Oracle")
            .field("scheme", &self.scheme)
            .field("ensemble", &self.ens)
            .finish_non_exhaustive()
    }
}

/// The model the ensemble imagines in and acts through: the SWA average when `swa_use` and
/// one exists, else the online model.
pub(crate) fn acting<'a>(
    h: &OracleHyper,
    swa_n: u64,
    wm: &'a WorldModel,
    swa: &'a WorldModel,
) -> &'a WorldModel {
    if h.swa_use && swa_n > 0 { swa } else { wm }
}

impl Oracle {
    pub fn new(
        envs: Vec<Box<dyn VecEnv + Send>>,
        spec: &EnvSpec,
        overrides: &Map<String, Value>,
        seed: u64,
        device: Device,
        scheme: Mode,
        expert: Option<Box<dyn Agent + Send>>,
    ) -> Result<Oracle, LearnError> {
        let h = OracleHyper::from_overrides(overrides)?;
        if scheme == Mode::Expert && expert.is_none() {
            return Err(LearnError::Env(
                "scheme 2 needs an expert agent to record traces from".into(),
            ));
        }
        let wm_vs = nn::VarStore::new(device);
        let wm = world_model(&wm_vs, spec, &h)?;
        let mut swa_vs = nn::VarStore::new(device);
        let swa = world_model(&swa_vs, spec, &h)?;
        bot_host_nn::target::update(&swa_vs, &wm_vs, 1.0)?;
        swa_vs.freeze();
        let trainer = ModelTrainer::new(&wm_vs, &h);
        let ens = Ensemble::new(spec, wm.feat_dim(), &h, device, true)?;
        let workers = Workers::start(envs, spec, seed)?;
        let rows = workers.rows;
        let horizon = match (h.cost_horizon, spec.max_episode_steps) {
            (0, Some(m)) => m,
            (0, None) => 1000,
            (c, _) => c,
        };
        let dims = ObsDims::new(spec);
        let replay = SeqReplay::new(
            dims,
            spec.action.len(),
            rows,
            h.buffer_size,
            h.seq_len + 1,
            horizon,
        );
        let belief = Belief::new(&wm, rows as i64, device);
        Ok(Oracle {
            rows: Tensor::arange(rows as i64, (Kind::Int64, device)),
            prev_obs: ObsRows::new(dims),
            prev_done: vec![true; rows],
            terminals: vec![0.0; rows],
            h,
            spec: spec.clone(),
            scheme,
            wm_vs,
            wm,
            swa_vs,
            swa,
            trainer,
            ens,
            replay,
            workers,
            belief,
            expert,
            offline_done: false,
            diag: [f64::NAN; 18],
        })
    }

    /// 0: expert traces, 1: offline training in the model, 2: live.
    fn phase(&self, env_steps: u64) -> u8 {
        match self.scheme {
            Mode::Concurrent => 2,
            Mode::Expert if env_steps < self.h.expert_steps => 0,
            Mode::Expert if !self.offline_done => 1,
            Mode::Expert => 2,
        }
    }

    fn epsilon(&self, ctx: &Ctx) -> f64 {
        let start = if self.scheme == Mode::Expert {
            self.h.expert_steps
        } else {
            0
        };
        let span = self.h.explore_fraction * ctx.total_steps.saturating_sub(start) as f64;
        let frac = (ctx.env_steps.saturating_sub(start) as f64 / span.max(1.0)).min(1.0);
        self.h.explore_start + (self.h.explore_end - self.h.explore_start) * frac
    }

    /// One vector step by the expert (phase 0) or the ensemble, stored in the replay.
    fn collect_step(&mut self, ctx: &mut Ctx, phase: u8) -> Result<(), LearnError> {
        let rows = self.workers.rows;
        let alen = self.spec.action.len();
        let mut actions = vec![0i32; rows * alen];
        let obs = &self.workers.obs;
        if phase == 0 {
            let expert = self
                .expert
                .as_mut()
                .ok_or_else(|| LearnError::Env("scheme 2: the expert agent is missing".into()))?;
            for (r, d) in self.prev_done.iter().enumerate() {
                if *d {
                    expert.reset(r, ctx.rng.next_u64());
                }
            }
            let planes = if obs.dims.planes_f32 {
                PlanesRef::F32(&obs.planes_f32)
            } else {
                PlanesRef::U8(&obs.planes_u8)
            };
            let batch = Batch {
                spec: &self.spec,
                planes,
                vector: &obs.vector,
                mask: &obs.mask,
            };
            let all: Vec<usize> = (0..rows).collect();
            expert.act(&batch, &all, &mut actions);
        } else {
            let t = obs.to_tensors(ctx.device);
            let wm = acting(&self.h, self.trainer.swa_n, &self.wm, &self.swa);
            let state = self.belief.observe(wm, &t, &self.rows);
            let d = self.ens.decide(wm, &state, &t.mask, &self.h);
            actions = to_host(&d.actions).iter().map(|&a| a as i32).collect();
            self.diag[14] = d.agreement;
            let eps = self.epsilon(ctx);
            self.diag[15] = eps;
            for r in 0..rows {
                if ctx.rng.unit() < eps {
                    let out = &mut actions[r * alen..(r + 1) * alen];
                    sample_legal(&self.spec.action.nvec, obs.mask_row(r), &mut ctx.rng, out);
                }
            }
            let at = Tensor::from_slice(&actions)
                .to_kind(Kind::Int64)
                .view([rows as i64, alen as i64])
                .to_device(ctx.device);
            let wm = acting(&self.h, self.trainer.swa_n, &self.wm, &self.swa);
            self.belief.acted(wm, &at, &self.rows);
        }
        self.prev_obs.copy_from(&self.workers.obs);
        self.workers.step(&actions)?;
        ctx.record(&self.workers.costs, &self.workers.episodes);
        let w = &self.workers;
        // A truncated episode ended, but not in a terminal state: the end head must not learn it.
        self.terminals.clone_from(&w.dones);
        for &r in &w.truncated_rows {
            self.terminals[r] = 0.0;
        }
        // The expert's traces are what was played: a bridge bot standing in for the slot
        // (`Delegate`) sent only a marker, and `taken` says what the bot chose.
        if phase == 0 {
            actions.copy_from_slice(&w.taken);
        }
        self.replay.push(
            &self.prev_obs,
            &actions,
            &w.rewards,
            &w.costs,
            &w.dones,
            &self.terminals,
        );
        for (p, &d) in self.prev_done.iter_mut().zip(&w.dones) {
            *p = d > 0.0;
        }
        let done = Tensor::from_slice(&w.dones).to_device(ctx.device);
        self.belief.reset_done(&done);
        Ok(())
    }

    /// One world-model update; returns the posterior start states and their masks.
    fn train_model(&mut self, ctx: &mut Ctx) -> (RssmState, Tensor) {
        let h = self.h.clone();
        let h = &h;
        let b = self
            .replay
            .sample(h.batch_size, h.seq_len, &mut ctx.rng, ctx.device);
        let sl = sequence_loss(&self.wm, &b, h);
        self.trainer.step(&self.wm_vs, &self.swa_vs, &sl.loss, h);
        self.trainer.upkeep(&self.wm, &sl, h);
        self.record_parts(&sl.parts);
        let starts = if h.swa_use && self.trainer.swa_n > 0 {
            tch::no_grad(|| sequence_loss(&self.swa, &b, h).starts)
        } else {
            sl.starts
        };
        (starts, b.obs.mask)
    }

    fn record_parts(&mut self, p: &LossParts) {
        let v = [p.total, p.obs, p.reward, p.done, p.kl, p.vq, p.cost];
        self.diag[..7].copy_from_slice(&v);
        self.diag[7] = self.trainer.last_norm;
        self.diag[16] = self.trainer.swa_n as f64;
    }

    /// One ensemble round in imagination from a random subset of `starts`.
    fn train_actors(&mut self, starts: &RssmState, mask: &Tensor, ctx: &mut Ctx) {
        let n = starts.h.size()[0] as usize;
        let k = self.h.imagine_starts.min(n);
        let idx: Vec<i64> = (0..k).map(|_| ctx.rng.below(n) as i64).collect();
        let idx = Tensor::from_slice(&idx).to_device(ctx.device);
        let s = starts.select(&idx);
        let m = mask.index_select(0, &idx);
        let wm = acting(&self.h, self.trainer.swa_n, &self.wm, &self.swa);
        let (losses, reward) = self.ens.train(wm, &s, &m, &self.h);
        self.diag[8] = reward;
        self.diag[9..14].copy_from_slice(&losses);
    }

    /// The vote (no exploration) for every row of `obs`, advancing `belief` as play does
    /// (tests compare it with a loaded agent).
    #[cfg(test)]
    pub(crate) fn play(&self, belief: &mut Belief, obs: &ObsRows, device: Device) -> Vec<i32> {
        let wm = acting(&self.h, self.trainer.swa_n, &self.wm, &self.swa);
        let t = obs.to_tensors(device);
        let idx = Tensor::arange(obs.rows as i64, (Kind::Int64, device));
        let state = belief.observe(wm, &t, &idx);
        let d = self.ens.decide(wm, &state, &t.mask, &self.h);
        belief.acted(wm, &d.actions, &idx);
        to_host(&d.actions).iter().map(|&a| a as i32).collect()
    }

    #[cfg(test)]
    pub(crate) fn replay_for_tests(&self) -> &SeqReplay {
        &self.replay
    }

    #[cfg(test)]
    pub(crate) fn model(&self) -> &WorldModel {
        &self.wm
    }

    fn ready(&self, ctx: &Ctx) -> bool {
        ctx.env_steps >= self.h.learning_starts && self.replay.can_sample(self.h.seq_len)
    }
}

impl Learner for Oracle {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let phase = self.phase(ctx.env_steps);
        self.diag[17] = f64::from(phase);
        if phase == 1 {
            if !self.replay.can_sample(self.h.seq_len) {
                return Err(LearnError::Env(format!(
                    "scheme 2: {} expert steps gave no sequence of seq_len {} to learn from",
                    self.h.expert_steps, self.h.seq_len
                )));
            }
            for _ in 0..self.h.offline_updates {
                let (starts, mask) = self.train_model(ctx);
                self.train_actors(&starts, &mask, ctx);
                ctx.updates += 1;
            }
            self.offline_done = true;
            return Ok(());
        }
        for _ in 0..self.h.collect_steps {
            self.collect_step(ctx, phase)?;
        }
        if self.ready(ctx) {
            let mut last = None;
            for _ in 0..self.h.wm_updates {
                last = Some(self.train_model(ctx));
            }
            if let Some((starts, mask)) = last.filter(|_| phase == 2) {
                for _ in 0..self.h.actor_updates {
                    self.train_actors(&starts, &mask, ctx);
                }
            }
            ctx.updates += 1;
        }
        Ok(())
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.wm_vs, "");
        s.extend(var_tensors(&self.swa_vs, "swa."));
        s.extend(self.trainer.opt.state("optim_wm."));
        for m in &self.ens.members {
            s.extend(m.state());
        }
        let counters = [
            self.trainer.updates as i64,
            self.trainer.swa_n as i64,
            i64::from(self.offline_done),
        ];
        s.push(("counters".into(), Tensor::from_slice(&counters)));
        s
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError> {
        ckpt.load_vars(&self.wm_vs, "")?;
        ckpt.load_vars(&self.swa_vs, "swa.")?;
        self.trainer.opt.load_state("optim_wm.", &ckpt.tensors)?;
        for m in &mut self.ens.members {
            m.restore(ckpt)?;
        }
        let c = crate::agent::counters(ckpt)?;
        self.trainer.updates = c[0] as u64;
        self.trainer.swa_n = c[1] as u64;
        self.offline_done = c[2] != 0;
        Ok(())
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        DIAG.into_iter().zip(self.diag).collect()
    }

    fn hyper(&self) -> Value {
        serde_json::to_value(&self.h).unwrap_or(Value::Null)
    }
}
