//! The model-free learners of bot-host on tch: PPO, A2C, DQN (double), Rainbow and IMPALA.
//!
//! This crate owns the algorithms (one file each, CleanRL style: hyperparameters with their
//! sources, rollout, loss, update), the training run around them ([`train`]: threaded
//! environments, progress, metrics, checkpoints, resume, a clean stop), the agent that plays
//! from a checkpoint ([`load_agent`]) and the registry of algorithms that training and loading
//! go through ([`Algorithm`], [`ALGORITHMS`]). It sees only the adapter, an `EnvSpec` and batches from
//! [`VecEnv`]s, so it works on every bridge; it must never know which game it plays, never
//! link a bridge or the host, and never leave a half-written file in a run's folder.
//!
//! # Library API
//!
//! ```text
//! ALGORITHMS: [&dyn Algorithm; 5]                     // ppo, a2c, dqn, rainbow, impala
//! find(&registry, "ppo") -> Result<&dyn Algorithm, LearnError>   // the error lists the names
//! algo.name() / algo.default_hyper() -> serde_json::Value   // every hyperparameter, default
//! hyper::parse_override("learning_rate=1e-3") -> Option<(String, Value)>   // for `--set`
//! train(algo: &dyn Algorithm, envs: Vec<Box<dyn VecEnv + Send>>, &TrainConfig, out_dir: &Path,
//!       &mut dyn TrainHooks) -> Result<TrainSummary, LearnError>
//! train_with_expert(algo, envs, &TrainConfig, Option<expert>, out_dir, hooks)  // scheme 2
//! load_agent(path: &Path, &EnvSpec, tch::Device) -> Result<Box<dyn Agent>, LearnError>
//! load_agent_with(path, &EnvSpec, tch::Device, AgentOptions { greedy, epsilon }) -> ...
//! load_agent_from(&registry, path, &EnvSpec, tch::Device, AgentOptions) -> ... // any registry
//! resolve_checkpoint(path) -> Result<PathBuf, LearnError>  // file, or DIR's final, else newest
//! evaluate(&mut dyn Agent, &mut dyn VecEnv, episodes, seed) -> Result<Evaluation, LearnError>
//! eval::evaluate_slots(&mut [&mut dyn Agent], &mut dyn VecEnv, episodes, seed) -> ...
//! Versus::new(two_host_slot_env, opponent: Box<dyn Agent>) -> Result<Versus, BridgeError>
//! impl Algorithm for X { .. build(Setup) -> Box<dyn Learner> .. }  // an algorithm of another
//!                                                   // crate, through the same run and loaders
//! envs::Workers::start(envs, &spec, seed)           // every env on its thread, one batch of rows
//! ```
//!
//! `envs` holds one VecEnv per worker thread (auto-resetting, every row the learner's); a
//! [`Versus`] turns a two-host-slot env into a one-slot one whose other slot a host agent
//! (e.g. `random`) drives. [`TrainHooks::should_stop`] is how a Ctrl-C handler ends a run: it
//! is checked between iterations, and the run then saves a checkpoint, final.safetensors and
//! summary.json (`"interrupted": true`) before returning.
//!
//! A run's folder holds `checkpoint-<env_steps>.safetensors`, `final.safetensors`,
//! `metrics.csv` (one row per evaluation: `env_steps, wall_s, steps_per_s, updates, episodes,
//! mean_return, win_rate, mean_cost, cumulative_cost, cost_rate, safety_violations_per_10k,
//! cpu_s, kwh, kg_co2eq`, then the algorithm's own diagnostics), `curves.svg` (its charts,
//! redrawn with every row by `bot_host_plots`) and `summary.json` (the last
//! row, `energy_method` and `carbon_intensity`, the algorithm, its hyperparameters, the spec).
//! Every file is written atomically. The safety figures are those of the seed paper (the
//! absolute negative episode returns per 10 000 env steps) and of Safety Gym (episodic cost
//! `mean_cost`, `cumulative_cost`, and the cost rate, cumulative cost per env step); energy
//! is measured as [`energy`] says. "Evaluation" rows report the training episodes that finished in a
//! window of the last [`stats::WINDOW`] episodes; [`evaluate`] plays separate episodes.
//!
//! Determinism: on CPU a run is a function of its seed (`tch::manual_seed`, seeded envs, host
//! sampling with a seeded RNG), except IMPALA, whose actors run asynchronously by design.

pub mod agent;
pub mod algorithm;
pub mod energy;
pub mod envs;
pub mod eval;
pub mod hyper;
mod metrics;
mod nets;
mod offpolicy;
mod onpolicy;
mod run;
pub mod stats;
#[cfg(test)]
mod tests;
pub mod versus;

pub mod a2c;
pub mod dqn;
pub mod impala;
pub mod ppo;
pub mod rainbow;

pub use agent::{AgentOptions, load_agent, load_agent_with, resolve_checkpoint};
pub use algorithm::{ALGORITHMS, Algorithm, Setup, find, load_agent_from, names};
pub use bot_host_policy::VecEnv;
pub use eval::{Evaluation, evaluate};
pub use run::{
    Ctx, Learner, NoHooks, Progress, TrainConfig, TrainHooks, TrainSummary, checkpoints,
    resume_point, train, train_with_expert,
};
pub use versus::Versus;

/// Everything a learner refuses, each naming the input at fault.
#[derive(Debug, thiserror::Error)]
pub enum LearnError {
    #[error("unknown algorithm `{name}` (valid: {valid})")]
    UnknownAlgo { name: String, valid: String },
    #[error("{algo} hyperparameters: {what}")]
    Hyper { algo: &'static str, what: String },
    #[error("environment: {0}")]
    Env(String),
    #[error(
        "checkpoint {path} was trained for {trained}, but this environment is {env}; train a new agent for it"
    )]
    SpecMismatch {
        path: String,
        trained: String,
        env: String,
    },
    #[error("{path}: {what}")]
    Run { path: String, what: String },
    #[error(transparent)]
    Nn(#[from] bot_host_nn::NnError),
    #[error("libtorch: {0}")]
    Torch(#[from] tch::TchError),
}

impl LearnError {
    pub(crate) fn run(path: &std::path::Path, what: impl Into<String>) -> LearnError {
        LearnError::Run {
            path: path.display().to_string(),
            what: what.into(),
        }
    }
}
