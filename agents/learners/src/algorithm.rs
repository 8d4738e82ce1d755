//! The registry of learning algorithms: what training and loading ask of an algorithm
//! ([`Algorithm`]), the model-free learners of this crate ([`ALGORITHMS`]), and lookups by
//! name over any list of them ([`find`], [`load_agent_from`]). A crate with more algorithms
//! (S-ORACLE in `bot-host-oracle`) implements [`Algorithm`] too; a program that knows both
//! crates lists this crate's [`ALGORITHMS`] and theirs.

use std::fmt;
use std::path::Path;

use bot_host_nn::QNetwork;
use bot_host_nn::checkpoint::Checkpoint;
use bot_host_policy::{Agent, VecEnv};
use bot_host_sdk::EnvSpec;
use serde_json::{Map, Value};
use tch::{Device, Tensor, nn};

use crate::agent::{AgentOptions, LearnedAgent, resolve_checkpoint};
use crate::run::Learner;
use crate::{LearnError, a2c, dqn, impala, ppo, rainbow};

/// What a learner is built from.
pub struct Setup<'a> {
    /// One VecEnv per worker thread, all with `spec`.
    pub envs: Vec<Box<dyn VecEnv + Send>>,
    pub spec: &'a EnvSpec,
    /// Overrides of the defaults by name: a resumed checkpoint's, then the run's.
    pub hyper: &'a Map<String, Value>,
    pub seed: u64,
    pub device: Device,
    /// An expert whose play it learns from first (only where it
    /// [`learns_from_expert`](Algorithm::learns_from_expert)).
    pub expert: Option<Box<dyn Agent + Send>>,
}

/// A learning algorithm as training and loading see it.
pub trait Algorithm: Sync {
    /// The name `--agent` takes and its checkpoints carry (metadata `algorithm`).
    fn name(&self) -> &'static str;
    /// What messages call it (its name unless it has another).
    fn title(&self) -> &'static str {
        self.name()
    }
    /// Every hyperparameter with its default (the keys `TrainConfig::hyper` may set).
    fn default_hyper(&self) -> Value;
    /// Whether [`build`](Algorithm::build) takes an expert to learn from first.
    fn learns_from_expert(&self) -> bool {
        false
    }
    /// The learner (unknown or ill-valued hyperparameters are refused by name).
    fn build(&self, setup: Setup<'_>) -> Result<Box<dyn Learner>, LearnError>;
    /// The agent playing from `ckpt`, read from `file`, whose metadata names this algorithm;
    /// refused if it was trained for another spec than `spec`.
    fn load_agent(
        &self,
        file: &Path,
        ckpt: &Checkpoint,
        spec: &EnvSpec,
        device: Device,
        opts: AgentOptions,
    ) -> Result<Box<dyn Agent + Send>, LearnError>;
}

impl fmt::Debug for Setup<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Setup")
            .field("envs", &self.envs.len())
            .field("spec", &self.spec.name)
            .field("seed", &self.seed)
            .field("device", &self.device)
            .field("expert", &self.expert.as_ref().map(|e| e.name().to_owned()))
            .finish_non_exhaustive()
    }
}

impl fmt::Display for dyn Algorithm + '_ {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Debug for dyn Algorithm + '_ {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Algorithm({})", self.name())
    }
}

/// The model-free learners of this crate, in the order they are listed.
pub static ALGORITHMS: [&dyn Algorithm; 5] = [
    &ppo::PPO,
    &a2c::A2C,
    &dqn::DQN,
    &rainbow::RAINBOW,
    &impala::IMPALA,
];

/// The algorithm of `registry` named `name` (case-insensitive); the error lists the names.
pub fn find<'a>(
    registry: &[&'a dyn Algorithm],
    name: &str,
) -> Result<&'a dyn Algorithm, LearnError> {
    registry
        .iter()
        .find(|a| a.name().eq_ignore_ascii_case(name))
        .copied()
        .ok_or_else(|| LearnError::UnknownAlgo {
            name: name.to_owned(),
            valid: names(registry),
        })
}

/// The names of `registry`, comma-separated.
pub fn names(registry: &[&dyn Algorithm]) -> String {
    registry
        .iter()
        .map(|a| a.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The agent of a checkpoint file or training folder (see [`resolve_checkpoint`]), loaded by
/// the algorithm of `registry` its metadata names.
pub fn load_agent_from(
    registry: &[&dyn Algorithm],
    path: &Path,
    spec: &EnvSpec,
    device: Device,
    opts: AgentOptions,
) -> Result<Box<dyn Agent + Send>, LearnError> {
    let file = resolve_checkpoint(path)?;
    let ckpt = Checkpoint::load(&file)?;
    let name = &ckpt.meta.algorithm;
    let algo = find(registry, name).map_err(|_| {
        LearnError::run(
            &file,
            format!(
                "unknown algorithm `{name}` in its metadata (known: {})",
                names(registry)
            ),
        )
    })?;
    algo.load_agent(&file, &ckpt, spec, device, opts)
}

/// How a model-free agent plays from its checkpoint.
#[derive(Debug)]
pub(crate) enum Play {
    /// From the masked policy of the `model.` [`bot_host_nn::ActorCritic`], built from the
    /// `NetConfig` keys of the stored hyperparameters.
    Policy,
    /// The legal action of highest (expected) value, except with probability `epsilon` a
    /// uniformly drawn legal one; `network` rebuilds the Q network (noise off) and, for C51
    /// heads, its support from the stored hyperparameters.
    Q { network: QBuilder, epsilon: f64 },
}

/// Rebuilds a Q network and its C51 support (if any) from stored hyperparameters.
pub(crate) type QBuilder =
    fn(&nn::VarStore, &EnvSpec, &Value) -> Result<(QNetwork, Option<Tensor>), LearnError>;

/// A model-free learner of this crate in the registry.
#[derive(Debug)]
pub struct ModelFree {
    pub(crate) name: &'static str,
    pub(crate) defaults: fn() -> Value,
    pub(crate) build: fn(Setup<'_>) -> Result<Box<dyn Learner>, LearnError>,
    pub(crate) play: Play,
}

impl Algorithm for ModelFree {
    fn name(&self) -> &'static str {
        self.name
    }

    fn default_hyper(&self) -> Value {
        (self.defaults)()
    }

    fn build(&self, setup: Setup<'_>) -> Result<Box<dyn Learner>, LearnError> {
        (self.build)(setup)
    }

    fn load_agent(
        &self,
        file: &Path,
        ckpt: &Checkpoint,
        spec: &EnvSpec,
        device: Device,
        opts: AgentOptions,
    ) -> Result<Box<dyn Agent + Send>, LearnError> {
        Ok(Box::new(LearnedAgent::from_checkpoint(
            self, file, ckpt, spec, device, opts,
        )?))
    }
}
