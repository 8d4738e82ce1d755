//! Rainbow (Hessel et al. 2018, "Rainbow: Combining Improvements in Deep Reinforcement
//! Learning"): double Q-learning, proportional prioritised replay (priority = the sample's
//! distributional loss, importance exponent beta annealed to 1), dueling streams, n-step
//! returns, C51 return distributions (Bellemare et al. 2017) and NoisyNet exploration instead of
//! epsilon. The loss and projection follow Kaixhin/Rainbow's `agent.learn`: the online net picks
//! `a* = argmax_a E[Z(s', a)]` among legal actions, the target net (fresh noise) gives
//! `p(s', a*)`, whose atoms shifted to `r + gamma^n z` are projected back onto the support;
//! the loss is the cross-entropy to that projection, weighted by importance.
//! MultiDiscrete actions use one distributional head per branch (mean loss over branches).

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::dist::{argmax_row, branch_argmax, branch_offsets};
use bot_host_nn::{NetConfig, Optimizer, QConfig, QNetwork, target};
use bot_host_policy::VecEnv;
use bot_host_policy::random::sample_legal;
use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use tch::{Device, Kind, Tensor, nn};

use crate::envs::Workers;
use crate::hyper::{check, merge};
use crate::offpolicy::{Experience, Minibatch, steps_due};
use crate::onpolicy::to_host;
use crate::run::{Ctx, Learner};
use crate::{Algo, LearnError};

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

fn hyper(o: &Map<String, Value>) -> Result<RainbowHyper, LearnError> {
    let h: RainbowHyper = merge(Algo::Rainbow, &RainbowHyper::default(), o)?;
    let a = Algo::Rainbow;
    check(a, h.atoms >= 2, "atoms must be at least 2")?;
    check(a, h.v_max > h.v_min, "v_max must exceed v_min")?;
    check(
        a,
        h.n_step >= 1 && h.batch_size >= 1,
        "n_step and batch_size must be at least 1",
    )?;
    check(
        a,
        h.train_frequency > 0.0,
        "train_frequency must be positive",
    )?;
    Ok(h)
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
pub(crate) fn network(
    vs: &nn::VarStore,
    spec: &EnvSpec,
    stored: &Value,
) -> Result<(QNetwork, Tensor), LearnError> {
    let h = hyper(&stored.as_object().cloned().unwrap_or_default())?;
    let q = QNetwork::new(&(vs.root() / "model"), spec, &h.net, qconfig(&h))?;
    Ok((q, support(&h, vs.device())))
}

/// C51's projection (Bellemare et al. 2017, Algorithm 1; Kaixhin/Rainbow's `learn`): the
/// target distribution `p_next` `[B, K, atoms]` on the support `z_j = v_min + j dz`, moved to
/// `r + discount * z_j` (clamped to `[v_min, v_max]`), is split between the two neighbouring
/// atoms in proportion to closeness. Returns `m` `[B, K, atoms]`, each row summing to 1. A row
/// whose episode ended (`discount = 0`) puts all its mass on the atoms around `r`.
pub(crate) fn project(
    p_next: &Tensor,
    rewards: &Tensor,
    discounts: &Tensor,
    v_min: f64,
    v_max: f64,
) -> Tensor {
    let size = p_next.size();
    let (b, k, atoms) = (size[0], size[1], size[2]);
    let device = p_next.device();
    let z = Tensor::linspace(v_min, v_max, atoms, (Kind::Float, device));
    let tz = (rewards.unsqueeze(1) + discounts.unsqueeze(1) * z.unsqueeze(0)).clamp(v_min, v_max);
    let dz = (v_max - v_min) / (atoms - 1) as f64;
    let bpos = ((tz - v_min) / dz)
        .unsqueeze(1)
        .expand([b, k, atoms], false);
    let mut l = bpos.floor();
    let mut u = bpos.ceil();
    // Keep mass when b lands exactly on an atom (l == u).
    let same = l.eq_tensor(&u);
    l = l.where_self(&(same.logical_and(&u.gt(0.0)).logical_not()), &(&l - 1.0));
    let same = l.eq_tensor(&u);
    u = u.where_self(
        &(same.logical_and(&l.lt((atoms - 1) as f64)).logical_not()),
        &(&u + 1.0),
    );
    let base = (Tensor::arange(b * k, (Kind::Int64, device)) * atoms).view([b, k, 1]);
    let mut m = Tensor::zeros([b * k * atoms], (Kind::Float, device));
    let li = (l.to_kind(Kind::Int64) + &base).view([-1]);
    let ui = (u.to_kind(Kind::Int64) + &base).view([-1]);
    let _ = m.index_add_(0, &li, &(p_next * (&u - &bpos)).view([-1]));
    let _ = m.index_add_(0, &ui, &(p_next * (&bpos - &l)).view([-1]));
    m.view([b, k, atoms])
}

pub(crate) struct Rainbow {
    h: RainbowHyper,
    vs: nn::VarStore,
    q: QNetwork,
    target_vs: nn::VarStore,
    target: QNetwork,
    z: Tensor,
    opt: Optimizer,
    workers: Workers,
    exp: Experience,
    due: f64,
    last_target: u64,
    diag: [f64; 3],
}

impl Rainbow {
    pub(crate) fn new(
        envs: Vec<Box<dyn VecEnv + Send>>,
        spec: &EnvSpec,
        overrides: &Map<String, Value>,
        seed: u64,
        device: Device,
    ) -> Result<Rainbow, LearnError> {
        let h = hyper(overrides)?;
        let vs = nn::VarStore::new(device);
        let q = QNetwork::new(&(vs.root() / "model"), spec, &h.net, qconfig(&h))?;
        let mut target_vs = nn::VarStore::new(device);
        let target_net = QNetwork::new(&(target_vs.root() / "model"), spec, &h.net, qconfig(&h))?;
        target::update(&target_vs, &vs, 1.0)?;
        target_vs.freeze();
        let opt = Optimizer::adam(&vs, h.learning_rate, h.adam_eps);
        let workers = Workers::start(envs, spec, seed)?;
        let exp = Experience::new(
            spec,
            workers.rows,
            h.buffer_size,
            Some(h.per_alpha),
            h.n_step,
            h.gamma as f32,
        );
        Ok(Rainbow {
            z: support(&h, device),
            h,
            vs,
            q,
            target_vs,
            target: target_net,
            opt,
            workers,
            exp,
            due: 0.0,
            last_target: 0,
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
            project(&p_t, &mb.rewards, &mb.discounts, h.v_min, h.v_max)
        });
        let loss_per = -(m * log_p_a)
            .sum_dim_intlist(-1, false, Kind::Float)
            .mean_dim(1, false, Kind::Float);
        let loss = (&mb.weights * &loss_per).mean(Kind::Float);
        self.opt.backward_step(&loss, h.max_grad_norm);
        ctx.updates += 1;
        let prios: Vec<f32> = to_host(&loss_per)
            .iter()
            .map(|&p| p + h.per_eps as f32)
            .collect();
        self.exp.replay.update_priorities(&s.index, &prios);
        self.diag[0] = f64::try_from(&loss).unwrap_or(f64::NAN);
    }
}

impl Learner for Rainbow {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        // Act greedily on E[Z] among legal actions, exploring through fresh network noise
        // (uniformly random legal actions while the replay warms up, if `random_warmup`).
        self.q.reset_noise();
        let space = &self.q.space;
        let rows = self.workers.rows;
        let h = &self.h;
        let warm = (h.learning_starts.min(h.buffer_size as u64) as usize).max(h.batch_size);
        let warming = h.random_warmup && self.exp.replay.len() < warm;
        let (l, a) = (space.logits_len(), space.action_len());
        let q = tch::no_grad(|| {
            let obs = self.workers.obs.to_tensors(ctx.device);
            let p = self.q.forward(&obs).softmax(-1, Kind::Float);
            to_host(&(p * &self.z).sum_dim_intlist(-1, false, Kind::Float))
        });
        let mut actions = vec![0i32; rows * a];
        let nvec: Vec<u32> = space.nvec.iter().map(|&n| n as u32).collect();
        for r in 0..rows {
            let (mask, out) = (
                self.workers.obs.mask_row(r),
                &mut actions[r * a..(r + 1) * a],
            );
            if warming {
                sample_legal(&nvec, mask, &mut ctx.rng, out);
            } else {
                argmax_row(&q[r * l..(r + 1) * l], mask, space, out);
            }
        }
        self.diag[1] = q.iter().map(|&v| f64::from(v)).sum::<f64>() / q.len().max(1) as f64;
        self.exp.step(&mut self.workers, &actions, ctx)?;
        // Learn.
        if self.exp.replay.len() >= warm {
            let beta = h.per_beta0 + (1.0 - h.per_beta0) * (1.0 - ctx.remaining());
            self.diag[2] = beta;
            for _ in 0..steps_due(&mut self.due, rows, h.train_frequency) {
                self.train_step(ctx, beta);
            }
            let f = self.h.target_network_frequency.max(1);
            if ctx.env_steps / f > self.last_target / f {
                target::update(&self.target_vs, &self.vs, 1.0)?;
                self.last_target = ctx.env_steps;
            }
        }
        Ok(())
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.vs, "");
        s.extend(var_tensors(&self.target_vs, "target."));
        s.extend(self.opt.state("optim."));
        s
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError> {
        ckpt.load_vars(&self.vs, "")?;
        ckpt.load_vars(&self.target_vs, "target.")?;
        self.opt.load_state("optim.", &ckpt.tensors)?;
        self.last_target = ckpt.meta.env_steps;
        Ok(())
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        ["loss", "q_values", "per_beta"]
            .into_iter()
            .zip(self.diag)
            .collect()
    }

    fn hyper(&self) -> Value {
        serde_json::to_value(&self.h).unwrap_or(Value::Null)
    }

    #[cfg(test)]
    fn greedy(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<i32> {
        self.q.set_noise(false);
        let scores = crate::agent::q_values(&self.q, Some(&self.z), &rows.to_tensors(device));
        self.q.set_noise(true);
        crate::agent::greedy(&scores, rows, &self.q.space)
    }

    #[cfg(test)]
    fn value(&mut self, rows: &bot_host_nn::obs::ObsRows, device: Device) -> Vec<f32> {
        self.q.set_noise(false);
        let scores = crate::agent::q_values(&self.q, Some(&self.z), &rows.to_tensors(device));
        self.q.set_noise(true);
        crate::agent::row_max(&scores, rows.rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects the C51 projection on a hand-made batch (support {-1, 0, 1}): a shifted and
    /// shrunk distribution splits mass between neighbouring atoms, an ended episode puts all
    /// mass on its reward's atom, atoms beyond the support are clamped onto its edge, and
    /// every projected row sums to 1.
    #[test]
    fn projection_on_a_hand_made_batch() {
        let p =
            Tensor::from_slice(&[0.2f32, 0.4, 0.4, 0.2, 0.4, 0.4, 0.5, 0.3, 0.2]).view([3, 1, 3]);
        let r = Tensor::from_slice(&[0.5f32, -1.0, 1.0]);
        let d = Tensor::from_slice(&[0.5f32, 0.0, 1.0]);
        let m = Vec::<f32>::try_from(project(&p, &r, &d, -1.0, 1.0).view([-1])).unwrap();
        let want = [
            // 0.5 + 0.5 z = {0, 0.5, 1}: atom 0 -> 0; atom 1 -> half 0, half 1; atom 2 -> 1.
            0.0, 0.4, 0.6, // ended with -1: everything on -1.
            1.0, 0.0, 0.0, // 1 + z = {0, 1, 2} clamped to {0, 1, 1}.
            0.0, 0.5, 0.5,
        ];
        for (i, (g, w)) in m.iter().zip(want).enumerate() {
            assert!((g - w).abs() < 1e-6, "entry {i}: got {m:?}, want {want:?}");
        }
    }
}
