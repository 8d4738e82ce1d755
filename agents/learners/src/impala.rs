//! IMPALA (Espeholt et al. 2018, "IMPALA: Scalable Distributed Deep-RL with Importance Weighted
//! Actor-Learner Architectures"), after torchbeast's `monobeast.py`: one actor thread per env
//! runs its own CPU copy of the policy for `unroll_length` steps and queues the trajectory with
//! its behaviour log-probabilities; the learner (the calling thread, on the run's device)
//! batches at least `batch_size` trajectories, computes V-trace targets (rho_bar = c_bar = 1),
//! and minimises the summed policy-gradient, 0.5 x baseline and entropy losses with RMSprop
//! (eps 0.01), a linearly annealed learning rate and norm clipping at 40. Actors pick up new
//! weights between unrolls, so the policy lag V-trace corrects is real. Rewards are clipped to
//! [-1, 1] for the loss (monobeast's `abs_one`), not for the reported returns.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use bot_host_nn::checkpoint::Checkpoint;
use bot_host_nn::dist::MaskedCategorical;
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_nn::{ActorCritic, NetConfig, Optimizer, returns};
use bot_host_policy::{EpisodeRow, VecEnv};
use bot_host_sdk::{EnvSpec, Rng, rng::mix_seed};
use serde::{Deserialize, Serialize};
use tch::{Device, Kind, Tensor, nn};

use crate::LearnError;
use crate::algorithm::{ModelFree, Play, Setup};
use crate::envs::{EnvRunner, StepOut, worker_seed};
use crate::hyper::Hyper;
use crate::nets::{Learn, Nets, plumbing};
use crate::onpolicy::{act, actor_critic, to_host, truncation_bootstrap};
use crate::run::Ctx;

/// IMPALA in the registry; its agent samples from its policy.
pub static IMPALA: ModelFree = ModelFree {
    name: "impala",
    defaults: ImpalaHyper::defaults,
    build: |s| Ok(Box::new(Impala::new(s)?)),
    play: Play::Policy,
};

/// Defaults: torchbeast `monobeast.py` (the paper's Atari settings in its PyTorch form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ImpalaHyper {
    /// Steps per actor trajectory (80).
    pub unroll_length: usize,
    /// Trajectories (rows) per learner batch, at least (8).
    pub batch_size: usize,
    /// RMSprop learning rate (4.8e-4, annealed linearly to 0), decay (0.99), epsilon (0.01).
    pub learning_rate: f64,
    pub anneal_lr: bool,
    pub rms_alpha: f64,
    pub rms_eps: f64,
    /// Loss weights: entropy (0.0006) and baseline (0.5).
    pub entropy_cost: f64,
    pub baseline_cost: f64,
    pub discounting: f64,
    /// Clip rewards to [-1, 1] in the loss (true).
    pub reward_clipping: bool,
    /// Global gradient-norm clip (40).
    pub max_grad_norm: f64,
    /// V-trace truncation levels rho_bar and c_bar (1.0).
    pub rho_bar: f64,
    pub c_bar: f64,
    /// Unrolls an actor may queue ahead of the learner (2).
    pub queue: usize,
    #[serde(flatten)]
    pub net: NetConfig,
}

impl Default for ImpalaHyper {
    fn default() -> Self {
        ImpalaHyper {
            unroll_length: 80,
            batch_size: 8,
            learning_rate: 4.8e-4,
            anneal_lr: true,
            rms_alpha: 0.99,
            rms_eps: 0.01,
            entropy_cost: 0.0006,
            baseline_cost: 0.5,
            discounting: 0.99,
            reward_clipping: true,
            max_grad_norm: 40.0,
            rho_bar: 1.0,
            c_bar: 1.0,
            queue: 2,
            net: NetConfig::default(),
        }
    }
}

impl Hyper for ImpalaHyper {
    const ALGORITHM: &'static str = "impala";

    fn checks(&self) -> Vec<(bool, &'static str)> {
        vec![(
            self.unroll_length > 0 && self.batch_size > 0,
            "unroll_length and batch_size must be at least 1",
        )]
    }
}

/// One actor trajectory of `rows` rows, step-major; `obs` has `unroll + 1` steps.
struct Unroll {
    rows: usize,
    obs: ObsRows,
    actions: Vec<i32>,
    logp: Vec<f32>,
    rewards: Vec<f32>,
    /// `discounting * V(final observation)` where a step truncated the row's episode, else
    /// 0; added to the (clipped) reward, see [`truncation_bootstrap`].
    bootstrap: Vec<f32>,
    costs: Vec<f32>,
    dones: Vec<f32>,
    episodes: Vec<EpisodeRow>,
}

/// Named host copies of the learner's variables.
type Params = Vec<(String, Vec<f32>)>;

/// The learner's latest weights, as host copies, for the actors.
struct Shared {
    version: AtomicU64,
    params: Mutex<Arc<Params>>,
    stop: AtomicBool,
}

struct Impala {
    h: ImpalaHyper,
    nets: Nets,
    model: ActorCritic,
    shared: Arc<Shared>,
    rx: Option<Receiver<Result<Unroll, String>>>,
    actors: Vec<JoinHandle<()>>,
    dims: ObsDims,
    diag: [f64; 4],
}

fn publish(vs: &nn::VarStore, shared: &Shared) {
    let params: Params = vs
        .variables()
        .into_iter()
        .map(|(n, t)| (n, to_host(&t)))
        .collect();
    if let Ok(mut p) = shared.params.lock() {
        *p = Arc::new(params);
    }
    shared.version.fetch_add(1, Ordering::SeqCst);
}

impl Impala {
    fn new(s: Setup<'_>) -> Result<Impala, LearnError> {
        let (envs, spec, seed) = (s.envs, s.spec, s.seed);
        let h = ImpalaHyper::from_overrides(s.hyper)?;
        let (vs, model) = actor_critic(spec, &h.net, s.device)?;
        let opt = Optimizer::rmsprop(&vs, h.learning_rate, h.rms_alpha, h.rms_eps);
        let shared = Arc::new(Shared {
            version: AtomicU64::new(0),
            params: Mutex::new(Arc::new(Vec::new())),
            stop: AtomicBool::new(false),
        });
        publish(&vs, &shared);
        let (tx, rx) = sync_channel(h.queue.max(1) * envs.len());
        let mut actors = Vec::new();
        for (w, env) in envs.into_iter().enumerate() {
            let (tx, shared, spec, h) = (tx.clone(), shared.clone(), spec.clone(), h.clone());
            let join = std::thread::Builder::new()
                .name(format!("impala-actor-{w}"))
                .spawn(move || actor(env, &spec, &h, worker_seed(seed, w), &shared, &tx))
                .map_err(|e| LearnError::Env(format!("cannot start actor {w}: {e}")))?;
            actors.push(join);
        }
        Ok(Impala {
            dims: ObsDims::new(spec),
            h,
            nets: Nets::new(vs, None, opt)?,
            model,
            shared,
            rx: Some(rx),
            actors,
            diag: [f64::NAN; 4],
        })
    }
}

/// An actor: act with the latest published weights, queue unrolls until told to stop.
fn actor(
    env: Box<dyn VecEnv + Send>,
    spec: &EnvSpec,
    h: &ImpalaHyper,
    seed: u64,
    shared: &Shared,
    tx: &SyncSender<Result<Unroll, String>>,
) {
    let (unroll, discount) = (h.unroll_length, h.discounting as f32);
    let run = || -> Result<(), String> {
        let (vs, model) = actor_critic(spec, &h.net, Device::Cpu).map_err(|e| e.to_string())?;
        let vars = vs.variables();
        let mut runner = EnvRunner::new(env);
        let rows = runner.rows();
        let mut out = StepOut::new(ObsDims::new(spec));
        runner.reset(seed, &mut out)?;
        let mut rng = Rng::seed(mix_seed(seed ^ 0x0041_4354_4F52));
        let mut seen = 0;
        while !shared.stop.load(Ordering::SeqCst) {
            let v = shared.version.load(Ordering::SeqCst);
            if v != seen {
                let params = shared
                    .params
                    .lock()
                    .map_err(|_| "weights lock poisoned")?
                    .clone();
                let _g = tch::no_grad_guard();
                for (name, data) in params.iter() {
                    if let Some(var) = vars.get(name) {
                        let mut var = var.shallow_clone();
                        var.copy_(&Tensor::from_slice(data).view(var.size().as_slice()));
                    }
                }
                seen = v;
            }
            let mut u = Unroll {
                rows,
                obs: out.obs.clone(),
                actions: Vec::with_capacity(unroll * rows),
                logp: Vec::with_capacity(unroll * rows),
                rewards: Vec::with_capacity(unroll * rows),
                bootstrap: Vec::with_capacity(unroll * rows),
                costs: Vec::with_capacity(unroll * rows),
                dones: Vec::with_capacity(unroll * rows),
                episodes: Vec::new(),
            };
            for _ in 0..unroll {
                let a = act(&model, &out.obs, &out.obs.to_tensors(Device::Cpu), &mut rng);
                runner.step(&a.actions, &mut out)?;
                u.actions.extend_from_slice(&a.actions);
                u.logp.extend_from_slice(&a.logp);
                let at = u.bootstrap.len();
                u.rewards.extend_from_slice(&out.rewards);
                u.bootstrap.resize(at + rows, 0.0);
                let boot = truncation_bootstrap(
                    &model,
                    &out.truncated_rows,
                    &out.final_obs,
                    discount,
                    Device::Cpu,
                );
                for (r, b) in boot {
                    u.bootstrap[at + r] = b;
                }
                u.costs.extend_from_slice(&out.costs);
                u.dones.extend_from_slice(&out.dones);
                u.episodes.extend_from_slice(&out.episodes);
                u.obs.extend(&out.obs);
            }
            if tx.send(Ok(u)).is_err() {
                return Ok(());
            }
        }
        Ok(())
    };
    if let Err(e) = run() {
        let _ = tx.send(Err(e));
    }
}

impl Learn for Impala {
    type Hyper = ImpalaHyper;
    const DIAGNOSTICS: &'static [&'static str] =
        &["policy_loss", "baseline_loss", "entropy", "mean_rho"];
    plumbing!(policy: model);

    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        let h = &self.h;
        self.nets
            .anneal(h.anneal_lr, h.learning_rate, ctx.remaining());
        // Gather at least `batch_size` trajectories from the actors.
        let rx = self
            .rx
            .as_ref()
            .ok_or_else(|| LearnError::Env("IMPALA actors already stopped".into()))?;
        let mut batch = Vec::new();
        let mut n = 0;
        while n < h.batch_size {
            let u = rx
                .recv()
                .map_err(|_| LearnError::Env("every IMPALA actor has stopped".into()))?
                .map_err(|e| LearnError::Env(format!("IMPALA actor: {e}")))?;
            n += u.rows;
            ctx.record(&u.costs, &u.episodes);
            batch.push(u);
        }
        // Interleave the trajectories step-major: index = t * n + row.
        let t_len = h.unroll_length;
        let mut obs = ObsRows::new(self.dims);
        let (mut actions, mut mu, mut rewards, mut discounts) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for t in 0..=t_len {
            for u in &batch {
                for r in 0..u.rows {
                    obs.push_row_of(&u.obs, t * u.rows + r);
                }
                if t == t_len {
                    continue;
                }
                let (s, e) = (t * u.rows, (t + 1) * u.rows);
                let alen = u.actions.len() / (t_len * u.rows);
                actions.extend_from_slice(&u.actions[s * alen..e * alen]);
                mu.extend_from_slice(&u.logp[s..e]);
                for k in s..e {
                    let r = u.rewards[k];
                    let r = if h.reward_clipping {
                        r.clamp(-1.0, 1.0)
                    } else {
                        r
                    };
                    rewards.push(r + u.bootstrap[k]);
                    discounts.push(h.discounting as f32 * (1.0 - u.dones[k]));
                }
            }
        }
        let dev = ctx.device;
        let o = obs.to_tensors(dev);
        let (logits, values) = self.model.forward(&o);
        let steps = (t_len * n) as i64;
        let dist = MaskedCategorical::new(
            &logits.narrow(0, 0, steps),
            &o.mask.narrow(0, 0, steps),
            &self.model.space,
        );
        let act_t = Tensor::from_slice(&actions)
            .to_kind(Kind::Int64)
            .view([steps, -1])
            .to_device(dev);
        let logp = dist.log_prob(&act_t);
        // V-trace targets from the learner's (detached) policy and values.
        let pi = to_host(&logp);
        let v = to_host(&values);
        let log_rhos: Vec<f32> = pi.iter().zip(&mu).map(|(p, m)| p - m).collect();
        let (vs, pg_adv) = returns::vtrace(
            &log_rhos,
            &discounts,
            &rewards,
            &v[..t_len * n],
            &v[t_len * n..],
            h.rho_bar as f32,
            h.c_bar as f32,
            h.rho_bar as f32,
        );
        let vs = Tensor::from_slice(&vs).to_device(dev);
        let pg_adv = Tensor::from_slice(&pg_adv).to_device(dev);
        let pg_loss = -(logp * pg_adv).sum(Kind::Float);
        let baseline_loss = 0.5 * (vs - values.narrow(0, 0, steps)).square().sum(Kind::Float);
        let entropy_loss = -dist.entropy().sum(Kind::Float);
        let loss = &pg_loss + h.baseline_cost * &baseline_loss + h.entropy_cost * &entropy_loss;
        self.nets.opt.backward_step(&loss, Some(h.max_grad_norm));
        ctx.updates += 1;
        publish(&self.nets.vs, &self.shared);
        let f = |t: &Tensor| f64::try_from(t).unwrap_or(f64::NAN) / steps as f64;
        let rho_mean = log_rhos
            .iter()
            .map(|&l| f64::from(l.exp()).min(h.rho_bar))
            .sum::<f64>()
            / log_rhos.len() as f64;
        self.diag = [f(&pg_loss), f(&baseline_loss), -f(&entropy_loss), rho_mean];
        Ok(())
    }

    fn finish(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        self.rx.take();
        for a in self.actors.drain(..) {
            let _ = a.join();
        }
    }

    fn resumed(&mut self, _: &Checkpoint) {
        publish(&self.nets.vs, &self.shared);
    }
}

impl Drop for Impala {
    fn drop(&mut self) {
        Learn::finish(self);
    }
}
