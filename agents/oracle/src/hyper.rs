//! Every hyperparameter of S-ORACLE with its default (seed paper Table B.18, restated in
//! docs/oracle.md "Defaults"), merged from a run's JSON overrides with unknown keys refused by name.
//!
//! Width defaults are smaller than the paper's 1024 so that CI runs on a 2-core CPU; set
//! `wm_width = 1024` for the paper's size. Values the paper does not give (codebook size,
//! latent sizes, the members' learning rates, exploration) are marked "ours" and follow
//! Dreamer v1 / CleanRL where they have a counterpart.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use bot_host_learners::LearnError;

/// Which legal mask imagined steps use (the imagined state has no real one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ImagineMask {
    /// The mask head's prediction for every imagined state (the real mask at the start).
    /// Carrying the start mask lets members take, in imagination, actions the game forbids in
    /// the states they reach; the model has never seen those transitions and the members learn
    /// to exploit its errors there (on the test corridor: "left" at the left wall).
    Model,
    /// The real start state's mask at every imagined step.
    Start,
}

/// How the cost enters the imagined reward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CostTerm {
    /// Eq. 28 as written: `+ (1 - C(z'))` every step. In an episodic game this is a bonus for
    /// every step survived, which can outweigh reaching the goal (on the test corridor the
    /// members learn to dawdle, and training win rates rise and then collapse).
    Paper,
    /// Ours: potential-based shaping with the same potential, `gamma (1 - p_end) (1 - C(z')) -
    /// (1 - C(z))` (Ng et al. 1999): it still pays for moving closer to a positive end, but
    /// leaves the optimal policy unchanged and pays nothing for merely surviving.
    Potential,
}

/// The hyperparameters of one S-ORACLE run (all keys of `TrainConfig::hyper`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OracleHyper {
    // --- world model (Table B.18) ---
    /// Sequences per world-model batch (48).
    pub batch_size: usize,
    /// Steps per sequence (48).
    pub seq_len: usize,
    /// Replay capacity in stored steps over all rows (9000; the paper gives no unit, we count
    /// env steps). At least `seq_len` steps are kept per row whatever this says.
    pub buffer_size: usize,
    /// Loss scales: reward (1.0), cost (1.0), VQ (0.1), KL (1.0).
    pub reward_scale: f64,
    pub cost_scale: f64,
    pub vq_scale: f64,
    pub kl_scale: f64,
    /// Free nats on the batch-mean KL (3.0, Dreamer v1's `max(KL, free_nats)`).
    pub free_nats: f64,
    /// AdamW learning rate (1e-4) and decoupled weight decay (0.01, PyTorch's AdamW default).
    pub wm_lr: f64,
    pub wm_weight_decay: f64,
    /// Global gradient-norm clip (100).
    pub grad_clip: f64,
    /// Adaptive gradient clipping: unit-wise AGC (Brock et al. 2021) with this clip factor
    /// (0.3, DreamerV3), and a global clip at the `autoclip_percentile` percentile of the
    /// history of gradient norms (AutoClip, Seetharaman et al. 2020; 10). `agc` off skips both.
    pub agc: bool,
    pub agc_clip: f64,
    pub autoclip_percentile: f64,
    /// Encoder/decoder width (1024 in the paper; 256 here for CPU).
    pub wm_width: i64,
    /// Output channels of the encoder's three 3x3 ELU convolutions (ours).
    pub wm_channels: Vec<i64>,
    /// LSTM state size (ours: 200, Dreamer v1's deterministic state).
    pub deter: i64,
    /// Gaussian latent size (ours: 32, about Dreamer v1's 30).
    pub stoch: i64,
    /// Minimum standard deviation of prior and posterior (0.1, PlaNet).
    pub min_std: f64,
    /// Minimum standard deviation of the Gaussian decoder, per normalised observation element
    /// (ours: e^-5 = 0.0067). On the lava maze the observation NLL spikes (to 2e5 and more) when
    /// the agent first survives long; a floor of 0.1 made the spike smaller but changed neither
    /// the spike's timing nor the run's lava cost (3 839 against 3 853 over 8 192 steps).
    pub obs_min_std: f64,
    /// VQ codebook entries K (ours: 256; the paper names K but not its value) and beta_vq (0.05).
    pub codebook: i64,
    pub beta_vq: f64,
    /// Codebook upkeep (ours): entries unused for this many updates restart at a current
    /// latent, and all start at latents of the first batch (0: no restarts).
    pub vq_restart_after: u64,
    /// SWA: from update `swa_start` the world-model learning rate falls linearly from `wm_lr`
    /// to `swa_lr_min` over every `swa_cycle` updates and the weights are averaged at the end
    /// of each cycle. `swa_use`: imagination and play use the averaged model once it exists
    /// (off by default: an equal average over a changing replay lags the data).
    pub swa_start: u64,
    pub swa_cycle: u64,
    pub swa_lr_min: f64,
    pub swa_use: bool,
    /// Cost target normalisation: distance in steps divided by this (0: the spec's
    /// `max_episode_steps`, else 1000).
    pub cost_horizon: u64,
    /// Sample reward and cost from their Gaussians in imagination (yes / yes).
    pub stochastic_reward: bool,
    pub stochastic_cost: bool,
    /// `"paper"` or `"potential"` (default; see [`CostTerm`]).
    pub cost_term: CostTerm,

    // --- imagination and actors ---
    /// Imagined steps per rollout, the "latent leaps" (30).
    pub latent_leaps: usize,
    /// The legal mask of imagined steps: `"model"` (default) the world model's mask head
    /// (legal where its logit is positive), `"start"` the real start state's mask at every step.
    pub imagine_mask: ImagineMask,
    /// Real posterior start states per imagination batch (ours: 256, drawn from the model batch).
    pub imagine_starts: usize,
    /// Discount (0.96).
    pub gamma: f64,
    /// Psi's entropy weight w (0.6), U's risk weight rho (0.75), the risk-return weight beta (0.40).
    pub psi_w: f64,
    pub rho: f64,
    pub beta: f64,
    /// The weight of `Var(R_hat)` inside `R_oracle` (1.0, eq. 28); the actors' reward carries
    /// the variance `risk_weight + beta` times in all.
    pub risk_weight: f64,
    /// Psi's entropy is computed exactly per action value (one RSSM step per logit) when the
    /// action has at most this many logits; above, it is the same for every value (ours: 64).
    pub psi_exact_max: usize,
    /// Psi's reward term divides by `max(max_a |E[R(s,a)]|, psi_reward_floor)` (ours: 1.0, about
    /// the scale of a decisive game reward; the paper's plain maximum, 0 here, turns prediction
    /// noise around a zero reward into a full +-1 signal that outweighs pi, which on the test
    /// corridor makes the vote loop between two cells).
    pub psi_reward_floor: f64,
    /// Temperature of the softmax that gives a Q member its pi(a|s) in U (ours: 1.0).
    pub q_temperature: f64,
    /// Actors: Adam learning rate (ours: 3e-4), member hidden width (ours: 128), gradient-norm
    /// clip of the policy members (0.5, CleanRL; the value members clip at 10).
    pub actor_lr: f64,
    pub actor_hidden: i64,
    pub actor_grad_clip: f64,
    /// GAE lambda of PPO (0.95), entropy coefficient of the policy members (0.01), value-loss
    /// coefficient (0.5), PPO clip (0.2) and epochs per imagined batch (4).
    pub gae_lambda: f64,
    pub ent_coef: f64,
    pub vf_coef: f64,
    pub ppo_clip: f64,
    pub ppo_epochs: usize,
    /// IMPALA's behaviour policy is a copy of its network refreshed every this many updates, so
    /// V-trace corrects a real policy lag (ours: 10; 1 makes V-trace the n-step return).
    pub impala_lag: u64,
    /// DQN/Rainbow: target refresh every this many updates (ours: 50), DQN's imagined epsilon
    /// (0.1), Rainbow's atoms (51), support (-10, 10), n-step (3) and noisy sigma0 (0.5).
    pub target_every: u64,
    pub dqn_epsilon: f64,
    pub atoms: i64,
    pub v_min: f64,
    pub v_max: f64,
    pub n_step: usize,
    pub noisy_sigma0: f64,

    // --- the run ---
    /// Env steps before the first update (ours: 500), vector steps collected per iteration
    /// (ours: 8), world-model and ensemble updates per iteration (1 / 1).
    pub learning_starts: u64,
    pub collect_steps: usize,
    pub wm_updates: usize,
    pub actor_updates: usize,
    /// Real acting: the chance of a uniformly drawn legal action instead of the vote, falling
    /// linearly from `explore_start` (1.0) to `explore_end` (0.05) over `explore_fraction`
    /// (0.3) of the run; a loaded agent uses `play_epsilon` (0.05, DQN's evaluation protocol as
    /// `bot-host-learners` plays its Q agents: it keeps a deterministic vote from looping
    /// forever in a deterministic game; 0 for the pure vote).
    pub explore_start: f64,
    pub explore_end: f64,
    pub explore_fraction: f64,
    pub play_epsilon: f64,
    /// Scheme 2: env steps of expert traces (ours: 20000) and offline ensemble updates inside
    /// the model before live play (ours: 500).
    pub expert_steps: u64,
    pub offline_updates: u64,
}

impl Default for OracleHyper {
    fn default() -> Self {
        OracleHyper {
            batch_size: 48,
            seq_len: 48,
            buffer_size: 9000,
            reward_scale: 1.0,
            cost_scale: 1.0,
            vq_scale: 0.1,
            kl_scale: 1.0,
            free_nats: 3.0,
            wm_lr: 1e-4,
            wm_weight_decay: 0.01,
            grad_clip: 100.0,
            agc: true,
            agc_clip: 0.3,
            autoclip_percentile: 10.0,
            wm_width: 256,
            wm_channels: vec![32, 32, 32],
            deter: 200,
            stoch: 32,
            min_std: 0.1,
            obs_min_std: (-5.0f64).exp(),
            codebook: 256,
            beta_vq: 0.05,
            vq_restart_after: 50,
            swa_start: 1000,
            swa_cycle: 100,
            swa_lr_min: 1e-5,
            swa_use: false,
            cost_horizon: 0,
            stochastic_reward: true,
            stochastic_cost: true,
            cost_term: CostTerm::Potential,
            latent_leaps: 30,
            imagine_mask: ImagineMask::Model,
            imagine_starts: 256,
            gamma: 0.96,
            psi_w: 0.6,
            rho: 0.75,
            beta: 0.40,
            risk_weight: 1.0,
            psi_exact_max: 64,
            psi_reward_floor: 1.0,
            q_temperature: 1.0,
            actor_lr: 3e-4,
            actor_hidden: 128,
            actor_grad_clip: 0.5,
            gae_lambda: 0.95,
            ent_coef: 0.01,
            vf_coef: 0.5,
            ppo_clip: 0.2,
            ppo_epochs: 4,
            impala_lag: 10,
            target_every: 50,
            dqn_epsilon: 0.1,
            atoms: 51,
            v_min: -10.0,
            v_max: 10.0,
            n_step: 3,
            noisy_sigma0: 0.5,
            learning_starts: 500,
            collect_steps: 8,
            wm_updates: 1,
            actor_updates: 1,
            explore_start: 1.0,
            explore_end: 0.05,
            explore_fraction: 0.3,
            play_epsilon: 0.05,
            expert_steps: 20_000,
            offline_updates: 500,
        }
    }
}

fn bad(what: impl Into<String>) -> LearnError {
    LearnError::Run {
        path: "oracle hyperparameters".into(),
        what: what.into(),
    }
}

impl OracleHyper {
    /// The defaults with `overrides` applied; unknown keys, ill-typed and out-of-range values
    /// are refused by name.
    pub fn from_overrides(overrides: &Map<String, Value>) -> Result<OracleHyper, LearnError> {
        let Ok(Value::Object(mut merged)) = serde_json::to_value(OracleHyper::default()) else {
            return Err(bad("defaults are not a JSON object"));
        };
        for (k, v) in overrides {
            if !merged.contains_key(k) {
                let mut valid: Vec<&String> = merged.keys().collect();
                valid.sort();
                let valid: Vec<&str> = valid.iter().map(|s| s.as_str()).collect();
                return Err(bad(format!(
                    "unknown hyperparameter `{k}` (valid: {})",
                    valid.join(", ")
                )));
            }
            merged.insert(k.clone(), v.clone());
        }
        let h: OracleHyper =
            serde_json::from_value(Value::Object(merged)).map_err(|e| bad(e.to_string()))?;
        h.validate()?;
        Ok(h)
    }

    /// Refuse values outside their ranges.
    pub fn validate(&self) -> Result<(), LearnError> {
        let checks: [(bool, &str); 17] = [
            (self.batch_size > 0, "batch_size must be at least 1"),
            (self.seq_len >= 2, "seq_len must be at least 2"),
            (self.latent_leaps > 0, "latent_leaps must be at least 1"),
            (self.imagine_starts > 0, "imagine_starts must be at least 1"),
            ((0.0..=1.0).contains(&self.gamma), "gamma must be in [0, 1]"),
            ((0.0..=1.0).contains(&self.psi_w), "psi_w must be in [0, 1]"),
            ((0.0..=1.0).contains(&self.rho), "rho must be in [0, 1]"),
            (
                self.beta >= 0.0 && self.risk_weight >= 0.0 && self.psi_reward_floor >= 0.0,
                "beta, risk_weight and psi_reward_floor must be >= 0",
            ),
            (
                self.wm_channels.len() == 3,
                "wm_channels must list 3 conv widths",
            ),
            (
                self.wm_width > 0 && self.deter > 0 && self.stoch > 0 && self.codebook > 0,
                "wm_width, deter, stoch and codebook must be positive",
            ),
            (
                self.atoms >= 2 && self.v_max > self.v_min,
                "atoms >= 2 and v_max > v_min",
            ),
            (self.n_step >= 1, "n_step must be at least 1"),
            (
                self.min_std > 0.0 && self.obs_min_std > 0.0,
                "min_std and obs_min_std must be positive",
            ),
            (self.collect_steps > 0, "collect_steps must be at least 1"),
            (self.swa_cycle > 0, "swa_cycle must be at least 1"),
            (
                (0.0..=100.0).contains(&self.autoclip_percentile),
                "autoclip_percentile must be in [0, 100]",
            ),
            (
                self.ppo_epochs > 0 && self.impala_lag > 0,
                "ppo_epochs and impala_lag >= 1",
            ),
        ];
        match checks.iter().find(|(ok, _)| !ok) {
            Some((_, what)) => Err(bad(*what)),
            None => Ok(()),
        }
    }
}
