//! Who drives each player slot of a game: `--agent`, `--opponent` and `--seat` resolved
//! against a plugin's built-in bots and the host's own agents.

use std::sync::Arc;

use anyhow::{Context, bail};
use bot_host_policy::{Agent, Delegate, Random, Uniform};
use bot_host_sdk::{EnvSpec, PlayerSlot, RawPool};

use crate::plugin::{Plugin, Pool};

/// Agents the host itself provides for every bridge.
pub const HOST_AGENTS: &[&str] = &["random", "uniform"];

/// The driver of one player slot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SlotAgent {
    /// A host agent, by name (`random`, later learners and checkpoints).
    Host(String),
    /// A bot built into the bridge, by name.
    Bridge(String),
    /// The outside world (a Java engine, a game client) joins through the bridge.
    External,
    /// A trained learner: a checkpoint file or a training folder.
    Checkpoint(String),
}

impl SlotAgent {
    pub fn name(&self) -> &str {
        match self {
            SlotAgent::Host(n) | SlotAgent::Bridge(n) | SlotAgent::Checkpoint(n) => n,
            SlotAgent::External => "external",
        }
    }
}

/// Every slot's driver, plus which slot is "the agent" that results are counted for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lineup {
    pub players: Vec<SlotAgent>,
    pub agent_player: usize,
    /// Checkpoint agents act greedily (`--greedy`) instead of sampling.
    pub greedy: bool,
}

/// Resolve one `--agent`/`--opponent` value.
///
/// `host:NAME` and `bridge:NAME` say which kind of agent is meant. A bare name that is both a
/// bot of the bridge and a host agent (`random` on most bridges) is always the bridge's bot;
/// `list` marks such names, and the results header shows which one played. `best` is the
/// bridge's `describe().best`.
pub fn resolve(plugin: &Plugin, name: &str) -> anyhow::Result<SlotAgent> {
    let d = plugin.describe();
    if let Some(host) = name.strip_prefix("host:") {
        if HOST_AGENTS.contains(&host) {
            return Ok(SlotAgent::Host(host.to_owned()));
        }
        bail!(
            "unknown host agent `{host}`; the host's agents are {}",
            HOST_AGENTS.join(", ")
        );
    }
    if let Some(bot) = name.strip_prefix("bridge:") {
        if d.bots.iter().any(|b| b == bot) {
            return Ok(SlotAgent::Bridge(bot.to_owned()));
        }
        bail!(
            "`{}` has no bot `{bot}`; its bots are {}",
            d.name,
            d.bots.join(", ")
        );
    }
    let name = if name == "best" {
        d.best.as_str()
    } else {
        name
    };
    if d.bots.iter().any(|b| b == name) {
        return Ok(SlotAgent::Bridge(name.to_owned()));
    }
    if HOST_AGENTS.contains(&name) {
        return Ok(SlotAgent::Host(name.to_owned()));
    }
    if std::path::Path::new(name).exists() {
        return Ok(SlotAgent::Checkpoint(name.to_owned()));
    }
    bail!(
        "unknown agent `{name}` for plugin `{}`; known: {}",
        d.name,
        known(plugin)
    )
}

/// Every agent name `--agent` takes for `plugin`, each with who provides it.
pub fn known(plugin: &Plugin) -> String {
    let d = plugin.describe();
    let mut names: Vec<String> = d.bots.iter().map(|b| format!("{b} (bridge)")).collect();
    names.extend(
        HOST_AGENTS
            .iter()
            .filter(|h| !d.bots.iter().any(|b| b == *h))
            .map(|h| format!("{h} (host)")),
    );
    names.extend(
        HOST_AGENTS
            .iter()
            .filter(|h| d.bots.iter().any(|b| b == *h))
            .map(|h| format!("host:{h}")),
    );
    let best = match crate::best::shipped(&d.name) {
        Some(_) => format!(
            "best (= the checkpoint shipped for {} under its default rules, else {})",
            d.name, d.best
        ),
        None => format!("best (= {})", d.best),
    };
    format!("{}, {best}", names.join(", "))
}

/// The spec of the plugin's default line-up with `options` (probed with a one-env pool).
pub fn probe_spec(plugin: &Arc<Plugin>, options: &serde_json::Value) -> anyhow::Result<EnvSpec> {
    let config = serde_json::json!({ "options": options });
    let pool = Pool::create(plugin, &config, 1)?;
    Ok(RawPool::spec(&pool).clone())
}

/// The player slots of the plugin's default line-up (probed with a one-env pool).
pub fn default_players(
    plugin: &Arc<Plugin>,
    options: &serde_json::Value,
) -> anyhow::Result<Vec<PlayerSlot>> {
    Ok(probe_spec(plugin, options)?.players)
}

/// Number of player slots in the plugin's default line-up.
pub fn player_count(plugin: &Arc<Plugin>, options: &serde_json::Value) -> anyhow::Result<usize> {
    Ok(default_players(plugin, options)?.len())
}

/// [`resolve`], where `best` is the checkpoint shipped for the bridge when it was trained for
/// `spec` ([`crate::best`]).
pub fn resolve_for(plugin: &Plugin, spec: &EnvSpec, name: &str) -> anyhow::Result<SlotAgent> {
    if name == "best"
        && let Some(path) = crate::best::checkpoint_for(plugin.name(), spec)?
    {
        return Ok(SlotAgent::Checkpoint(path.display().to_string()));
    }
    resolve(plugin, name)
}

impl Lineup {
    /// `agent` in slot `seat`, `opponent` (default `random`) in every other slot.
    /// `spec`: the pool's spec under the run's options ([`probe_spec`]).
    pub fn new(
        plugin: &Plugin,
        spec: &EnvSpec,
        agent: &str,
        opponent: Option<&str>,
        seat: usize,
    ) -> anyhow::Result<Lineup> {
        let players = spec.players.len();
        if seat >= players {
            bail!(
                "--seat {seat}: `{}` has {players} player slot(s) (0..{})",
                plugin.name(),
                players
            );
        }
        if players == 1 && opponent.is_some() {
            bail!(
                "--opponent: `{}` is a one-player game in this configuration",
                plugin.name()
            );
        }
        let a = resolve_for(plugin, spec, agent).context("--agent")?;
        let o = resolve_for(plugin, spec, opponent.unwrap_or("random")).context("--opponent")?;
        let players = (0..players)
            .map(|i| if i == seat { a.clone() } else { o.clone() })
            .collect();
        Ok(Lineup {
            players,
            agent_player: seat,
            greedy: false,
        })
    }

    /// Whether the host drives slot `i` (a bridge bot in the agent's seat is a host slot
    /// with the bot as its stand-in, so the agent's rewards and costs reach the host).
    fn host_drives(&self, i: usize) -> bool {
        match &self.players[i] {
            SlotAgent::Host(_) | SlotAgent::Checkpoint(_) => true,
            SlotAgent::Bridge(_) => i == self.agent_player,
            SlotAgent::External => false,
        }
    }

    /// The `players` array of the bridge config.
    pub fn config_players(&self) -> Vec<String> {
        (0..self.players.len())
            .map(|i| match &self.players[i] {
                _ if self.host_drives(i) => "host".to_owned(),
                SlotAgent::Bridge(b) => b.clone(),
                _ => "external".to_owned(),
            })
            .collect()
    }

    /// The `stand_ins` array of the bridge config: the agent's bot, when a bridge bot plays
    /// the agent's seat.
    pub fn config_stand_ins(&self) -> Option<Vec<Option<String>>> {
        let SlotAgent::Bridge(bot) = &self.players[self.agent_player] else {
            return None;
        };
        Some(
            (0..self.players.len())
                .map(|i| (i == self.agent_player).then(|| bot.clone()))
                .collect(),
        )
    }

    /// The buffer-row index of the agent's slot (`None` only for an outside driver).
    pub fn agent_host_row(&self) -> Option<usize> {
        self.host_drives(self.agent_player).then(|| {
            (0..self.agent_player)
                .filter(|&i| self.host_drives(i))
                .count()
        })
    }

    /// Fresh agents, one per host slot in row order: host agents, checkpoints (loaded onto
    /// the default device, a GPU when there is one, and refused if made for another `spec`),
    /// and [`Delegate`] for the agent's seat when a bridge bot plays it.
    pub fn make_agents(&self, spec: &EnvSpec) -> anyhow::Result<Vec<Box<dyn Agent>>> {
        (0..self.players.len())
            .filter(|&i| self.host_drives(i))
            .map(|i| match &self.players[i] {
                SlotAgent::Host(name) => Ok(make_host_agent(name) as Box<dyn Agent>),
                SlotAgent::Checkpoint(path) => {
                    crate::learned::checkpoint_agent(std::path::Path::new(path), spec, self.greedy)
                        .map(|a| a as Box<dyn Agent>)
                        .with_context(|| format!("--agent {path}"))
                }
                SlotAgent::Bridge(bot) => {
                    Ok(Box::new(Delegate::new(bot.clone())) as Box<dyn Agent>)
                }
                SlotAgent::External => unreachable!("outside drivers are not host slots"),
            })
            .collect()
    }

    /// `p0=rules (bridge) p1=random (host)`: who played each slot, for results headers.
    pub fn describe(&self) -> String {
        self.players
            .iter()
            .enumerate()
            .map(|(i, p)| match p {
                SlotAgent::Host(n) => format!("p{i}={n} (host)"),
                SlotAgent::Bridge(n) => format!("p{i}={n} (bridge)"),
                SlotAgent::Checkpoint(n) => format!("p{i}={n}"),
                SlotAgent::External => format!("p{i}=external"),
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// `resolve` admits only names in [`HOST_AGENTS`].
pub fn make_host_agent(name: &str) -> Box<dyn Agent + Send> {
    match name {
        "uniform" => Box::new(Uniform::new()),
        _ => Box::new(Random::new()),
    }
}
