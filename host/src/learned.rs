//! Learned agents, behind the default-on `learn` feature (tch and libtorch): the registry of
//! algorithms `train` and checkpoint loading use, and checkpoints as agents. Without the
//! feature the host builds without libtorch, for ABI and bridge work, and a checkpoint given
//! as an agent is refused saying so.

use bot_host_policy::Agent;
use bot_host_sdk::EnvSpec;

/// A checkpoint file or training folder as an agent, on the default device (a GPU when there
/// is one); refused if made for another `spec`.
#[cfg(feature = "learn")]
pub fn checkpoint_agent(
    path: &std::path::Path,
    spec: &EnvSpec,
    greedy: bool,
) -> anyhow::Result<Box<dyn Agent + Send>> {
    let device = bot_host_nn::Backend::probe().default_device();
    load_checkpoint_agent(path, spec, device, greedy)
}

/// Without the `learn` feature there is no libtorch to run a checkpoint on.
#[cfg(not(feature = "learn"))]
pub fn checkpoint_agent(
    path: &std::path::Path,
    _spec: &EnvSpec,
    _greedy: bool,
) -> anyhow::Result<Box<dyn Agent + Send>> {
    anyhow::bail!(
        "{}: this bot-host was built without the `learn` feature (no libtorch), so it cannot \
         play checkpoints; build it with default features",
        path.display()
    )
}

/// Every algorithm the host trains and plays: the learners' registry, then S-ORACLE's (the
/// oracle crate builds on the learners', so the host joins the two lists).
#[cfg(feature = "learn")]
pub fn algorithms() -> Vec<&'static dyn bot_host_learners::Algorithm> {
    let oracle: &'static dyn bot_host_learners::Algorithm = &bot_host_oracle::ORACLE;
    bot_host_learners::ALGORITHMS
        .into_iter()
        .chain([oracle])
        .collect()
}

/// The agent of a checkpoint file or training folder, loaded by the algorithm of
/// [`algorithms`] its metadata names. `greedy`: policy-gradient agents take their most likely
/// legal action, Q-learning agents drop their evaluation epsilon (an agent that decides
/// greedily already, as S-ORACLE's vote does, ignores it).
#[cfg(feature = "learn")]
pub fn load_checkpoint_agent(
    path: &std::path::Path,
    spec: &EnvSpec,
    device: tch::Device,
    greedy: bool,
) -> anyhow::Result<Box<dyn Agent + Send>> {
    let opts = bot_host_learners::AgentOptions {
        greedy,
        epsilon: greedy.then_some(0.0),
    };
    let registry = algorithms();
    Ok(bot_host_learners::load_agent_from(
        &registry, path, spec, device, opts,
    )?)
}
