//! A training run around any algorithm: the out folder (checkpoints, final.safetensors,
//! metrics.csv, summary.json, all written atomically), resume, progress, evaluation rows and a
//! clean stop that saves first.

use std::path::{Path, PathBuf};
use std::time::Instant;

use bot_host_nn::NnError;
use bot_host_nn::checkpoint::{
    Checkpoint, CheckpointMeta, SpecFingerprint, remove_stale_temporaries, write_atomic,
};
use bot_host_policy::{Agent, EpisodeRow, VecEnv};
use bot_host_sdk::{Rng, rng::mix_seed};
use serde::Serialize;
use serde_json::{Map, Value, json};
use tch::{Device, Tensor};

use crate::algorithm::{Algorithm, Setup};
use crate::energy::EnergyMeter;
use crate::metrics::Metrics;
use crate::stats::EpisodeStats;
use crate::{LearnError, envs};

/// How to run a training job. `hyper` overrides the algorithm's defaults by name
/// ([`Algorithm::default_hyper`] lists them); unknown keys are refused.
#[derive(Debug, Clone)]
pub struct TrainConfig {
    /// Environment steps (rows x vector steps) to train for, in total over resumes.
    pub steps: u64,
    pub seed: u64,
    pub device: Device,
    pub hyper: Map<String, Value>,
    /// Write `checkpoint-<env_steps>.safetensors` every this many env steps (0: never).
    pub checkpoint_every: u64,
    /// Add a metrics.csv row every this many env steps (0: only the last one).
    pub eval_every: u64,
    /// Continue from the newest checkpoint in the out folder (start afresh if it has none).
    pub resume: bool,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            steps: 1_000_000,
            seed: 1,
            device: Device::Cpu,
            hyper: Map::new(),
            checkpoint_every: 100_000,
            eval_every: 10_000,
            resume: false,
        }
    }
}

/// Where a run stands. Means cover the last [`crate::stats::WINDOW`] finished episodes and are
/// NaN before the first one ends.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Progress {
    pub env_steps: u64,
    pub total_steps: u64,
    /// Wall time of the whole run, resumed parts included.
    pub wall_s: f64,
    /// Env steps per second of this process's part of the run.
    pub steps_per_s: f64,
    pub mean_return: f64,
    pub win_rate: f64,
    pub mean_cost: f64,
    pub cumulative_cost: f64,
    /// Safety Gym's cost rate: the cumulative cost per env step of the whole run.
    pub cost_rate: f64,
    /// The seed paper's safety violations: the absolute negative episode returns of the whole
    /// run per 10 000 env steps.
    pub safety_violations_per_10k: f64,
    pub updates: u64,
    pub episodes: u64,
    /// CPU seconds of the process (all threads), resumed parts included.
    pub cpu_s: f64,
    /// Energy used so far and its carbon footprint (see [`crate::energy`]).
    pub kwh: f64,
    pub kg_co2eq: f64,
}

/// What the caller hears while a run goes on.
pub trait TrainHooks {
    /// About twice a second, at every metrics row and at the end.
    fn on_progress(&mut self, p: &Progress);
    /// Checked between iterations; `true` saves a checkpoint and final.safetensors and stops.
    fn should_stop(&self) -> bool;
    /// Once, before training, on a resumed run: the checkpoint it starts from (`None`: none
    /// in the folder validates, so it starts over) and the damaged newer ones it skipped.
    fn on_resume(&mut self, from: Option<&Checkpoint>, damaged: &[NnError]) {
        let _ = (from, damaged);
    }
}

/// Hooks that print nothing and never stop.
#[derive(Debug, Default)]
pub struct NoHooks;

impl TrainHooks for NoHooks {
    fn on_progress(&mut self, _: &Progress) {}
    fn should_stop(&self) -> bool {
        false
    }
}

/// The outcome of a run (also written as summary.json).
#[derive(Debug, Clone, Serialize)]
pub struct TrainSummary {
    pub algorithm: String,
    #[serde(flatten)]
    pub last: Progress,
    pub interrupted: bool,
    pub resumed_from: Option<u64>,
    pub final_checkpoint: PathBuf,
    /// How `kwh` was obtained (e.g. `rapl`, `cpu-time estimate (12 W per core)`).
    pub energy_method: String,
    /// kg CO2eq per kWh used for `kg_co2eq`.
    pub carbon_intensity: f64,
    pub seed: u64,
    pub device: String,
    pub spec: SpecFingerprint,
    pub hyperparameters: Value,
}

/// What the run asks of an algorithm's learner (built by [`Algorithm::build`]). The five
/// learners of this crate implement it, and so does a learner of another crate (S-ORACLE in
/// `bot-host-oracle`), so every algorithm gets the same folder, metrics, checkpoints and resume.
pub trait Learner {
    /// Collect experience and update; advance `ctx` (env steps, updates, episodes).
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError>;
    /// Named tensors to checkpoint: `model.` (what [`crate::load_agent`] reads), then any
    /// `target.`/`optim.` state.
    fn state(&self) -> Vec<(String, Tensor)>;
    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError>;
    /// Algorithm-specific metrics.csv columns (the same names every call).
    fn diagnostics(&self) -> Vec<(&'static str, f64)>;
    /// The hyperparameters in force.
    fn hyper(&self) -> Value;
    /// Stop any threads of the learner's own.
    fn finish(&mut self) {}
    /// The network being trained (this crate's tests compare loaded agents to it and read
    /// learned values from it).
    #[cfg(test)]
    fn net(&mut self) -> crate::agent::Net<'_>;
    /// Greedy actions of the current network for `rows`.
    #[cfg(test)]
    fn greedy(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<i32> {
        self.net().greedy(rows, device)
    }
    /// The network's value of each of `rows` (Q learners: the highest Q of the row).
    #[cfg(test)]
    fn value(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<f32> {
        self.net().value(rows, device)
    }
}

/// Run-wide counters and the learner's random stream.
#[derive(Debug)]
pub struct Ctx {
    pub env_steps: u64,
    pub updates: u64,
    pub total_steps: u64,
    pub stats: EpisodeStats,
    pub rng: Rng,
    pub device: Device,
}

impl Ctx {
    /// Count one vector step of `costs.len()` rows and the episodes it ended.
    pub fn record(&mut self, costs: &[f32], episodes: &[EpisodeRow]) {
        self.env_steps += costs.len() as u64;
        self.stats.add_costs(costs);
        episodes.iter().for_each(|e| self.stats.record(e));
    }

    /// Fraction of the run still ahead (for linear annealing), in (0, 1].
    pub fn remaining(&self) -> f64 {
        (1.0 - self.env_steps as f64 / self.total_steps.max(1) as f64).clamp(1e-8, 1.0)
    }
}

/// Write `learner`'s state and the run's counters to `path` (atomically).
pub(crate) fn save_checkpoint(
    path: &Path,
    algo: &str,
    fp: &SpecFingerprint,
    learner: &dyn Learner,
    ctx: &Ctx,
    p: &Progress,
    seed: u64,
) -> Result<(), bot_host_nn::NnError> {
    let meta = CheckpointMeta {
        algorithm: algo.into(),
        spec: fp.clone(),
        env_steps: ctx.env_steps,
        updates: ctx.updates,
        wall_s: p.wall_s,
        hyper: learner.hyper(),
        extra: json!({
            "episodes": ctx.stats.episodes,
            "cumulative_cost": ctx.stats.cumulative_cost,
            "negative_return": ctx.stats.negative_return,
            "cpu_s": p.cpu_s,
            "kwh": p.kwh,
            "seed": seed,
        }),
    };
    Checkpoint::save(path, &meta, &learner.state())
}

/// `checkpoint-<n>.safetensors` files of `dir`, oldest first.
pub fn checkpoints(dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut v: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let n = name
                .strip_prefix("checkpoint-")?
                .strip_suffix(".safetensors")?
                .parse()
                .ok()?;
            Some((n, e.path()))
        })
        .collect();
    v.sort();
    v
}

/// The checkpoint a `--resume` of `dir` starts from: the newest `checkpoint-<n>` that loads
/// and validates. Newer ones that do not (damaged by something else: every write here is
/// atomic) come back with their errors, for the caller to report; they are left in place.
pub fn resume_point(dir: &Path) -> (Option<Checkpoint>, Vec<NnError>) {
    let mut damaged = Vec::new();
    for (_, path) in checkpoints(dir).into_iter().rev() {
        match Checkpoint::load(&path) {
            Ok(c) => return (Some(c), damaged),
            Err(e) => damaged.push(e),
        }
    }
    (None, damaged)
}

/// Train `algo` on `envs` (one VecEnv per worker thread, all with the same spec) into
/// `out_dir`. See the crate docs for the folder's contents.
///
/// On CPU the result is a function of `cfg.seed` (IMPALA excepted), provided no other thread
/// of the process draws from libtorch's process-wide RNG during the run.
pub fn train(
    algo: &dyn Algorithm,
    envs: Vec<Box<dyn VecEnv + Send>>,
    cfg: &TrainConfig,
    out_dir: &Path,
    hooks: &mut dyn TrainHooks,
) -> Result<TrainSummary, LearnError> {
    train_with_expert(algo, envs, cfg, None, out_dir, hooks)
}

/// [`train`] with an expert whose play `algorithm` learns from first (refused unless it
/// [`learns_from_expert`](Algorithm::learns_from_expert)). Its checkpoints carry its name; a
/// resumed checkpoint must carry the same one.
pub fn train_with_expert(
    algorithm: &dyn Algorithm,
    envs: Vec<Box<dyn VecEnv + Send>>,
    cfg: &TrainConfig,
    expert: Option<Box<dyn Agent + Send>>,
    out_dir: &Path,
    hooks: &mut dyn TrainHooks,
) -> Result<TrainSummary, LearnError> {
    let algo = algorithm.name();
    if expert.is_some() && !algorithm.learns_from_expert() {
        return Err(LearnError::run(
            out_dir,
            format!("{} does not learn from an expert", algorithm.title()),
        ));
    }
    if cfg.steps == 0 {
        return Err(LearnError::run(out_dir, "steps must be at least 1"));
    }
    let spec = envs::common_spec(&envs)?;
    let fp = SpecFingerprint::of(&spec);
    std::fs::create_dir_all(out_dir)
        .map_err(|e| LearnError::run(out_dir, format!("cannot create: {e}")))?;
    remove_stale_temporaries(out_dir);
    let existing = checkpoints(out_dir);
    let final_path = out_dir.join("final.safetensors");
    if !cfg.resume && (!existing.is_empty() || final_path.exists()) {
        return Err(LearnError::run(
            out_dir,
            "already holds a training run (checkpoints or final.safetensors); resume it, or train into another folder",
        ));
    }
    let resume = if cfg.resume {
        let (from, damaged) = resume_point(out_dir);
        hooks.on_resume(from.as_ref(), &damaged);
        from
    } else {
        None
    };
    let mut overrides = Map::new();
    if let Some(c) = &resume {
        if c.meta.algorithm != algo {
            return Err(LearnError::run(
                &c.path,
                format!("was trained with {}, not {algo}", c.meta.algorithm),
            ));
        }
        if c.meta.spec.hash != fp.hash {
            return Err(LearnError::SpecMismatch {
                path: c.path.display().to_string(),
                trained: c.meta.spec.to_string(),
                env: fp.to_string(),
            });
        }
        if let Value::Object(h) = &c.meta.hyper {
            overrides.extend(h.clone());
        }
    }
    overrides.extend(cfg.hyper.clone());
    let start_steps = resume.as_ref().map_or(0, |c| c.meta.env_steps);
    if let Some(c) = &resume
        && start_steps >= cfg.steps
    {
        // Nothing to train: say so, and leave metrics.csv and the checkpoints as they are.
        return Err(LearnError::run(
            &c.path,
            format!(
                "already trained for {start_steps} env steps, and --steps asks for {}: \
                 nothing left to do (give a larger --steps to train on)",
                cfg.steps
            ),
        ));
    }
    let run_seed = if start_steps == 0 {
        cfg.seed
    } else {
        mix_seed(cfg.seed ^ start_steps)
    };
    tch::manual_seed(run_seed as i64);
    if let Device::Cuda(_) = cfg.device {
        tch::Cuda::manual_seed_all(run_seed);
    }
    let mut learner = algorithm.build(Setup {
        envs,
        spec: &spec,
        hyper: &overrides,
        seed: run_seed,
        device: cfg.device,
        expert,
    })?;
    let mut ctx = Ctx {
        env_steps: start_steps,
        updates: 0,
        total_steps: cfg.steps,
        stats: EpisodeStats::default(),
        rng: Rng::seed(mix_seed(run_seed ^ 0x4C45_4152)),
        device: cfg.device,
    };
    let mut wall0 = 0.0;
    let mut meter = EnergyMeter::start(matches!(cfg.device, Device::Cuda(_)));
    if let Some(c) = &resume {
        learner.restore(c)?;
        ctx.updates = c.meta.updates;
        wall0 = c.meta.wall_s;
        let extra = |k: &str| c.meta.extra[k].as_f64().unwrap_or(0.0);
        ctx.stats.episodes = c.meta.extra["episodes"].as_u64().unwrap_or(0);
        ctx.stats.cumulative_cost = extra("cumulative_cost");
        ctx.stats.negative_return = extra("negative_return");
        meter.carried_kwh = extra("kwh");
        meter.carried_cpu_s = extra("cpu_s");
    }
    let diag_names: Vec<&str> = learner.diagnostics().iter().map(|d| d.0).collect();
    let mut metrics = Metrics::open(out_dir, &diag_names, resume.as_ref().map(|_| start_steps))?;
    let t0 = Instant::now();
    let progress = |ctx: &Ctx, meter: &mut EnergyMeter| {
        let el = t0.elapsed().as_secs_f64();
        let energy = meter.read();
        let per_step = |x: f64| x / (ctx.env_steps.max(1)) as f64;
        Progress {
            env_steps: ctx.env_steps,
            total_steps: cfg.steps,
            wall_s: wall0 + el,
            steps_per_s: (ctx.env_steps - start_steps) as f64 / el.max(1e-9),
            mean_return: ctx.stats.mean_return(),
            win_rate: ctx.stats.win_rate(),
            mean_cost: ctx.stats.mean_cost(),
            cumulative_cost: ctx.stats.cumulative_cost,
            cost_rate: per_step(ctx.stats.cumulative_cost),
            safety_violations_per_10k: 1e4 * per_step(ctx.stats.negative_return),
            updates: ctx.updates,
            episodes: ctx.stats.episodes,
            cpu_s: energy.cpu_s,
            kwh: energy.kwh,
            kg_co2eq: energy.kg_co2eq,
        }
    };
    let save = |learner: &dyn Learner, ctx: &Ctx, p: &Progress, path: &Path| {
        save_checkpoint(path, algo, &fp, learner, ctx, p, cfg.seed)
    };
    let next = |every: u64, at: u64| at.checked_div(every).map_or(u64::MAX, |k| (k + 1) * every);
    let (mut next_eval, mut next_ckpt) = (
        next(cfg.eval_every, start_steps),
        next(cfg.checkpoint_every, start_steps),
    );
    let mut last_report = Instant::now();
    let mut last_row = None;
    let mut interrupted = false;
    while ctx.env_steps < cfg.steps {
        if hooks.should_stop() {
            interrupted = true;
            break;
        }
        if let Err(e) = learner.iterate(&mut ctx) {
            // Keep what was learned so far, then report the failure.
            let p = progress(&ctx, &mut meter);
            let _ = save(
                &*learner,
                &ctx,
                &p,
                &out_dir.join(format!("checkpoint-{}.safetensors", ctx.env_steps)),
            );
            learner.finish();
            return Err(e);
        }
        let mut report = last_report.elapsed().as_secs_f64() >= 0.5;
        if ctx.env_steps >= next_eval {
            let p = progress(&ctx, &mut meter);
            metrics.push(&p, &learner.diagnostics())?;
            last_row = Some(ctx.env_steps);
            next_eval = next(cfg.eval_every, ctx.env_steps);
            report = true;
        }
        if ctx.env_steps >= next_ckpt {
            let p = progress(&ctx, &mut meter);
            save(
                &*learner,
                &ctx,
                &p,
                &out_dir.join(format!("checkpoint-{}.safetensors", ctx.env_steps)),
            )?;
            next_ckpt = next(cfg.checkpoint_every, ctx.env_steps);
        }
        if report {
            hooks.on_progress(&progress(&ctx, &mut meter));
            last_report = Instant::now();
        }
    }
    learner.finish();
    let p = progress(&ctx, &mut meter);
    if last_row != Some(ctx.env_steps) {
        metrics.push(&p, &learner.diagnostics())?;
    }
    let ckpt = out_dir.join(format!("checkpoint-{}.safetensors", ctx.env_steps));
    if !ckpt.exists() {
        save(&*learner, &ctx, &p, &ckpt)?;
    }
    save(&*learner, &ctx, &p, &final_path)?;
    hooks.on_progress(&p);
    let summary = TrainSummary {
        algorithm: algo.into(),
        last: p,
        interrupted,
        resumed_from: resume.as_ref().map(|c| c.meta.env_steps),
        final_checkpoint: final_path,
        energy_method: meter.method(),
        carbon_intensity: meter.intensity(),
        seed: cfg.seed,
        device: format!("{:?}", cfg.device).to_lowercase(),
        spec: fp.clone(),
        hyperparameters: learner.hyper(),
    };
    let text =
        serde_json::to_vec_pretty(&summary).map_err(|e| LearnError::run(out_dir, e.to_string()))?;
    write_atomic(&out_dir.join("summary.json"), &text)?;
    Ok(summary)
}
