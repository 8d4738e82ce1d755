//! Rainbow (Hessel et al. 2018, "Rainbow: Combining Improvements in Deep Reinforcement
//! Learning"): double Q-learning, proportional prioritised replay (priority = the sample's
//! distributional loss, importance exponent beta annealed to 1), dueling streams, n-step
//! returns, C51 return distributions (Bellemare et al. 2017) and NoisyNet exploration instead of
//! epsilon. The loss and projection follow Kaixhin/Rainbow's `agent.learn`: the online net picks
//! `a* = argmax_a E[Z(s', a)]` among legal actions, the target net (fresh noise) gives
//! `p(s', a*)`, whose atoms shifted to `r + gamma^n z` are projected back onto the support;
//! the loss is the cross-entropy to that projection, weighted by importance.
//! MultiDiscrete actions use one distributional head per branch (mean loss over branches).

use bot_host_nn::checkpoint::Checkpoint;
use bot_host_nn::dist::{branch_argmax, branch_offsets};
use bot_host_nn::returns::c51_project;
use bot_host_nn::{NetConfig, QConfig, QNetwork};
use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use tch::{Device, Kind, Tensor, nn};

use crate::LearnError;
use crate::algorithm::{ModelFree, Play, Setup};
use crate::envs::Workers;
use crate::hyper::Hyper;
use crate::nets::{Learn, Nets, plumbing};
use crate::offpolicy::{Experience, Minibatch, Schedule, act_on_q, q_networks};
use crate::onpolicy::to_host;
use crate::run::Ctx;

/// Rainbow in the registry; its agent plays greedily (noise off) but for the paper's
/// evaluation epsilon 0.001.
pub static RAINBOW: ModelFree = ModelFree {
    name: "rainbow",
    defaults: RainbowHyper::defaults,
    build: |s| Ok(Box::new(Rainbow::new(s)?)),
    play: Play::Q {
        network,
        epsilon: 0.001,
    },
};

/// Defaults: the paper's Table 1 (frames / 4 = env steps), except `buffer_size` (1e6 there;
/// see `DqnHyper`) and `max_grad_norm` (Kaixhin/Rainbow's norm clip of 10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RainbowHyper {
    pub buffer_size: usize,
    /// Adam learning rate (6.25e-5) and epsilon (1.5e-4).
    pub learning_rate: f64,
    pub adam_eps: f64,
    pub gamma: f64,
    /// Multi-step return length (3).
    pub n_step: usize,
    pub batch_size: usize,
    /// Transitions in replay before learning (80k frames = 20000).
    pub learning_starts: u64,
    /// Env steps between target copies (32k frames = 8000).
    pub target_network_frequency: u64,
    /// Env steps per gradient step (4).
    pub train_frequency: f64,
    /// C51: atoms (51) on [v_min, v_max] = [-10, 10].
    pub atoms: i64,
    pub v_min: f64,
    pub v_max: f64,
    /// NoisyNet sigma0 (0.5).
    pub noisy_sigma0: f64,
    /// Prioritised replay: exponent alpha (0.5), importance beta from 0.4 to 1 over the run,
    /// and the epsilon added to priorities (1e-6).
    pub per_alpha: f64,
    pub per_beta0: f64,
    pub per_eps: f64,
    pub dueling: bool,
    pub max_grad_norm: Option<f64>,
    /// Act uniformly at random (among legal actions) until learning starts, as SB3's off-policy
    /// learners do (true); the paper acts with the untrained noisy network instead.
    pub random_warmup: bool,
    #[serde(flatten)]
    pub net: NetConfig,
}

impl Default for RainbowHyper {
    fn default() -> Self {
        RainbowHyper {
            buffer_size: 100_000,
            learning_rate: 6.25e-5,
            adam_eps: 1.5e-4,
            gamma: 0.99,
            n_step: 3,
            batch_size: 32,
            learning_starts: 20_000,
            target_network_frequency: 8000,
            train_frequency: 4.0,
            atoms: 51,
            v_min: -10.0,
            v_max: 10.0,
            noisy_sigma0: 0.5,
            per_alpha: 0.5,
            per_beta0: 0.4,
            per_eps: 1e-6,
            dueling: true,
            max_grad_norm: Some(10.0),
            random_warmup: true,
            net: NetConfig::default(),
        }
    }
}

impl Hyper for RainbowHyper {
    const ALGORITHM: &'static str = "rainbow";

    fn checks(&self) -> Vec<(bool, &'static str)> {
        vec![
            (self.atoms >= 2, "atoms must be at least 2"),
            (self.v_max > self.v_min, "v_max must exceed v_min"),
            (
                self.n_step >= 1 && self.batch_size >= 1,
                "n_step and batch_size must be at least 1",
            ),
            (
                self.train_frequency > 0.0,
                "train_frequency must be positive",
            ),
        ]
    }
}

fn qconfig(h: &RainbowHyper) -> QConfig {
    QConfig {
        dueling: h.dueling,
        noisy_sigma0: Some(h.noisy_sigma0),
        atoms: h.atoms,
    }
}

fn support(h: &RainbowHyper, device: Device) -> Tensor {
    Tensor::linspace(h.v_min, h.v_max, h.atoms, (Kind::Float, device))
}

/// The network and its support from stored hyperparameters (what `load_agent` rebuilds).
fn network(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    stored: &Value,
) -> Result<(QNetwork, Option<Tensor>), LearnError> {
    let h = RainbowHyper::from_overrides(&stored.as_object().cloned().unwrap_or_default())?;
    let q = QNetwork::new(&(vs.root() / "model"), spec, &h.net, qconfig(&h))?;
    Ok((q, Some(support(&h, vs.device()))))
}

struct Rainbow {
    h: RainbowHyper,
    nets: Nets,
    q: QNetwork,
    target: QNetwork,
    z: Tensor,
    workers: Workers,
    exp: Experience,
    diag: [f64; 3],
}

impl Rainbow {
    fn new(s: Setup<'_>) -> Result<Rainbow, LearnError> {
        let h = RainbowHyper::from_overrides(s.hyper)?;
        let adam = (h.learning_rate, h.adam_eps);
        let (nets, q, target) = q_networks(s.spec, &h.net, qconfig(&h), adam, s.device)?;
        let workers = Workers::start(s.envs, s.spec, s.seed)?;
        let (alpha, gamma) = (Some(h.per_alpha), h.gamma as f32);
        let schedule = Schedule::new(h.learning_starts, h.buffer_size, h.batch_size);
        let (rows, cap) = (workers.rows, h.buffer_size);
        let exp = Experience::new(s.spec, rows, cap, alpha, h.n_step, gamma, schedule);
        Ok(Rainbow {
            z: support(&h, s.device),
            h,
            nets,
            q,
            target,
            workers,
            exp,
            diag: [f64::NAN; 3],
        })
    }

    fn train_step(&mut self, ctx: &mut Ctx, beta: f64) {
        let h = &self.h;
        let space = &self.q.space;
        let s = self.exp.replay.sample(h.batch_size, beta, &mut ctx.rng);
        let mb = Minibatch::new(&s, space.action_len(), ctx.device);
        let (b, atoms) = (s.rewards.len() as i64, h.atoms);
        let offsets = branch_offsets(space, ctx.device);
        let k = offsets.size()[0];
        let gather_atoms = |t: &Tensor, idx: &Tensor| {
            t.gather(1, &idx.unsqueeze(2).expand([b, k, atoms], false), false)
        };
        // log p(s, a) of the actions taken, [B, K, atoms].
        let log_p = self.q.forward(&mb.obs).log_softmax(-1, Kind::Float);
        let log_p_a = gather_atoms(&log_p, &(&mb.actions + &offsets));
        // The projected target distribution m, [B, K, atoms].
        let m = tch::no_grad(|| {
            let p_next = self.q.forward(&mb.next_obs).softmax(-1, Kind::Float);
            let q_next = (&p_next * &self.z).sum_dim_intlist(-1, false, Kind::Float);
            let (_, next_idx) = branch_argmax(&q_next, &mb.next_obs.mask, space);
            self.target.reset_noise();
            let p_t = gather_atoms(
                &self.target.forward(&mb.next_obs).softmax(-1, Kind::Float),
                &next_idx,
            );
            c51_project(&p_t, &mb.rewards, &mb.discounts, h.v_min, h.v_max)
        });
        let loss_per = -(m * log_p_a)
            .sum_dim_intlist(-1, false, Kind::Float)
            .mean_dim(1, false, Kind::Float);
        let loss = (&mb.weights * &loss_per).mean(Kind::Float);
        self.nets.opt.backward_step(&loss, h.max_grad_norm);
        ctx.updates += 1;
        let prios: Vec<f32> = to_host(&loss_per)
            .iter()
            .map(|&p| p + h.per_eps as f32)
            .collect();
        self.exp.replay.update_priorities(&s.index, &prios);
        self.diag[0] = f64::try_from(&loss).unwrap_or(f64::NAN);
    }
}

impl Learn for Rainbow {
    type Hyper = RainbowHyper;
    const DIAGNOSTICS: &'static [&'static str] = &["loss", "q_values", "per_beta"];
    plumbing!();

    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        // Act greedily on E[Z] among legal actions, exploring through fresh network noise
        // (uniformly random legal actions while the replay warms up, if `random_warmup`).
        self.q.reset_noise();
        let h = &self.h;
        let warming = h.random_warmup && self.exp.warming();
        let q = tch::no_grad(|| {
            let obs = self.workers.obs.to_tensors(ctx.device);
            let p = self.q.forward(&obs).softmax(-1, Kind::Float);
            to_host(&(p * &self.z).sum_dim_intlist(-1, false, Kind::Float))
        });
        let obs = &self.workers.obs;
        let actions = act_on_q(&q, obs, &self.q.space, &mut ctx.rng, |_| warming);
        self.diag[1] = q.iter().map(|&v| f64::from(v)).sum::<f64>() / q.len().max(1) as f64;
        // Store the step, then learn, the importance exponent annealed from per_beta0 to 1.
        let every = (h.train_frequency, h.target_network_frequency);
        let due = self.exp.step(&mut self.workers, &actions, ctx, every)?;
        if due.learning {
            let beta = h.per_beta0 + (1.0 - h.per_beta0) * (1.0 - ctx.remaining());
            self.diag[2] = beta;
            for _ in 0..due.steps {
                self.train_step(ctx, beta);
            }
        }
        if due.target {
            self.nets.update_target(1.0)?;
        }
        Ok(())
    }

    fn resumed(&mut self, ckpt: &Checkpoint) {
        self.exp.schedule.resume(ckpt.meta.env_steps);
    }

    #[cfg(test)]
    fn net(&mut self) -> crate::agent::Net<'_> {
        crate::agent::Net::Q(&mut self.q, Some(&self.z))
    }
}
