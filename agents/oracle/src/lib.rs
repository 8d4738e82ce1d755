//! S-ORACLE on tch: the safe model-based agent of the seed paper (sections 5 and 6;
//! docs/oracle.md). A world model (LSTM RSSM with Gaussian prior and posterior, VQ latents,
//! Gaussian observation decoder, Gaussian reward head whose variance is the risk, cost head
//! for the distance to a positive end) learns from real sequences; five model-free members
//! (A2C, DQN, Rainbow, IMPALA, PPO) learn on its imagined rollouts with the risk-adjusted
//! reward; the agent acts by the majority vote of the members, each choosing by the risk-aware
//! utility `U = rho (1 - Psi) + (1 - rho) pi`.
//!
//! It owns the algorithm, its entry in the registry of algorithms ([`ORACLE`], an
//! `bot_host_learners::Algorithm`), its training through `bot_host_learners::train_with_expert`
//! (same run folder, metrics.csv, summary.json, checkpoints and resume as every learner) and
//! the agent that plays from its checkpoints. Like every learner it sees only an `EnvSpec` and batches:
//! it must never know which game it plays, and never link a bridge or the host.
//!
//! # Library API
//!
//! ```text
//! train(envs: Vec<Box<dyn VecEnv + Send>>, &TrainConfig, scheme: Scheme, out_dir: &Path,
//!       &mut dyn TrainHooks) -> Result<TrainSummary, LearnError>
//! train_scheme2(envs, &TrainConfig, expert: Box<dyn Agent + Send>, out_dir, hooks)  // = train(.., Scheme::Expert(expert), ..)
//! Scheme::Concurrent | Scheme::Expert(Box<dyn Agent + Send>)   // scheme 1 | scheme 2
//! load_agent(path: &Path, &EnvSpec, tch::Device) -> Result<Box<dyn Agent>, LearnError>
//! OracleAgent::load(path, &EnvSpec, Device) / OracleAgent::untrained(&EnvSpec, &OracleHyper, Device)
//! learner::Oracle::new(envs, &EnvSpec, &Map, seed, Device, Mode, Option<expert>)  // impl Learner
//! default_hyper() -> serde_json::Value           // every hyperparameter and its default
//! OracleHyper::from_overrides(&Map) -> Result<OracleHyper, LearnError>
//! ALGORITHM == "oracle"                          // the checkpoints' metadata `algorithm`
//! ORACLE: OracleAlgorithm                        // impl bot_host_learners::Algorithm
//! ```
//!
//! Which policy drives imagination: each member its own (see [`members`]); the vote drives
//! real play. Legal masks: real decisions use the env's mask; imagined steps use the world
//! model's mask head (or, with `imagine_mask = "start"`, the real start state's mask). The
//! vote's tie-break is documented in [`utility`]. Departures from the paper, each a
//! hyperparameter with the paper's value reachable, are listed in [`hyper`]: the cost term as
//! potential-based shaping (`cost_term`), a floor on Psi's reward normaliser
//! (`psi_reward_floor`), codebook restarts (`vq_restart_after`).

pub mod agent;
pub mod ensemble;
pub mod hyper;
pub mod imagine;
pub mod learner;
pub mod members;
pub mod replay;
pub mod utility;
pub mod world_model;

#[cfg(test)]
mod tests;

use std::path::Path;

pub use agent::{OracleAgent, load_agent};
use bot_host_learners::{AgentOptions, Algorithm, Learner, Setup};
pub use bot_host_learners::{LearnError, TrainConfig, TrainHooks, TrainSummary};
use bot_host_nn::Checkpoint;
use bot_host_policy::{Agent, VecEnv};
use bot_host_sdk::EnvSpec;
pub use hyper::OracleHyper;
use serde_json::Value;
use tch::Device;

/// The name S-ORACLE's checkpoints carry in their metadata.
pub const ALGORITHM: &str = "oracle";

/// How the world model meets the world (seed section 6.1).
pub enum Scheme {
    /// Scheme 1: world model and ensemble learn concurrently from scratch, exploring.
    Concurrent,
    /// Scheme 2: the world model first learns from `expert_steps` env steps of this expert's
    /// traces, the ensemble then trains `offline_updates` rounds inside the model, then both
    /// go on learning live.
    Expert(Box<dyn Agent + Send>),
}

impl std::fmt::Debug for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Scheme::Concurrent => f.write_str("Scheme::Concurrent"),
            Scheme::Expert(a) => write!(f, "Scheme::Expert({})", a.name()),
        }
    }
}

/// The scheme without its expert (what [`learner::Oracle::new`] takes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Concurrent,
    Expert,
}

/// Every hyperparameter of S-ORACLE with its default (the keys `TrainConfig::hyper` may set).
pub fn default_hyper() -> Value {
    serde_json::to_value(OracleHyper::default()).unwrap_or(Value::Null)
}

/// S-ORACLE in the registry of algorithms: it learns from an expert first (scheme 2) when
/// given one, else concurrently (scheme 1); its agent plays by the vote, greedy already, so
/// it ignores `AgentOptions`.
#[derive(Debug, Clone, Copy)]
pub struct OracleAlgorithm;

/// S-ORACLE's registry entry.
pub static ORACLE: OracleAlgorithm = OracleAlgorithm;

impl Algorithm for OracleAlgorithm {
    fn name(&self) -> &'static str {
        ALGORITHM
    }

    fn title(&self) -> &'static str {
        "S-ORACLE"
    }

    fn default_hyper(&self) -> Value {
        default_hyper()
    }

    fn learns_from_expert(&self) -> bool {
        true
    }

    fn build(&self, s: Setup<'_>) -> Result<Box<dyn Learner>, LearnError> {
        let mode = match s.expert {
            None => Mode::Concurrent,
            Some(_) => Mode::Expert,
        };
        let o = learner::Oracle::new(s.envs, s.spec, s.hyper, s.seed, s.device, mode, s.expert)?;
        Ok(Box::new(o))
    }

    fn load_agent(
        &self,
        file: &Path,
        ckpt: &Checkpoint,
        spec: &EnvSpec,
        device: Device,
        _: AgentOptions,
    ) -> Result<Box<dyn Agent + Send>, LearnError> {
        Ok(Box::new(OracleAgent::from_checkpoint(
            file, ckpt, spec, device,
        )?))
    }
}

/// Train S-ORACLE on `envs` (one VecEnv per worker thread, one spec) into `out_dir`; the
/// folder's contents are those of `bot_host_learners::train`.
pub fn train(
    envs: Vec<Box<dyn VecEnv + Send>>,
    cfg: &TrainConfig,
    scheme: Scheme,
    out_dir: &Path,
    hooks: &mut dyn TrainHooks,
) -> Result<TrainSummary, LearnError> {
    let expert = match scheme {
        Scheme::Concurrent => None,
        Scheme::Expert(a) => Some(a),
    };
    bot_host_learners::train_with_expert(&ORACLE, envs, cfg, expert, out_dir, hooks)
}

/// Scheme 2 with `expert` (`train(.., Scheme::Expert(expert), ..)`).
pub fn train_scheme2(
    envs: Vec<Box<dyn VecEnv + Send>>,
    cfg: &TrainConfig,
    expert: Box<dyn Agent + Send>,
    out_dir: &Path,
    hooks: &mut dyn TrainHooks,
) -> Result<TrainSummary, LearnError> {
    train(envs, cfg, Scheme::Expert(expert), out_dir, hooks)
}

pub(crate) use bot_host_nn::to_host;
