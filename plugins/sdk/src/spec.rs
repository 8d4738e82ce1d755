//! `EnvSpec`: how a pool describes its players, observations and actions to the host and to
//! agents, which never learn which game they play. Sent as JSON on the slow path only.

use serde::{Deserialize, Serialize};

/// What `describe` returns: the library's identity and its options, before any pool exists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Describe {
    pub name: String,
    pub version: String,
    pub description: String,
    /// Built-in bots the bridge can drive in a player slot (`--agent`/`--opponent` names).
    pub bots: Vec<String>,
    /// The strongest bot this project ships for the game (`--agent best`).
    pub best: String,
    /// Named maps (`--map`).
    #[serde(default)]
    pub maps: Vec<String>,
    /// Options accepted in `Config::options`, from the bridge's table
    /// ([`crate::options::describe`]).
    #[serde(default)]
    pub options: Vec<crate::options::OptionDoc>,
}

/// Who drives a player slot.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "bot")]
pub enum SlotDriver {
    /// An agent in the host; the slot has observation, mask, action, reward and cost rows.
    Host,
    /// A bot inside the bridge.
    Bridge(String),
    /// The outside world (the Java engine, the SC2 game).
    External,
}

/// One player slot of a game.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlayerSlot {
    pub name: String,
    pub driver: SlotDriver,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dtype {
    U8,
    F32,
}

/// Observation planes `[channels, height, width]` per host slot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanesSpec {
    pub channels: usize,
    pub height: usize,
    pub width: usize,
    pub dtype: Dtype,
    /// Inclusive bounds of every plane value.
    pub low: f32,
    pub high: f32,
    pub names: Vec<String>,
}

impl PlanesSpec {
    pub fn len(&self) -> usize {
        self.channels * self.height * self.width
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The flat feature vector per host slot, with inclusive per-feature bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VectorSpec {
    pub names: Vec<String>,
    pub low: Vec<f32>,
    pub high: Vec<f32>,
}

impl VectorSpec {
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionLayout {
    /// One `MultiDiscrete(nvec)` decision per step.
    Global,
    /// One `MultiDiscrete(nvec)` decision per map cell (GridNet).
    PerCell,
}

/// `MultiDiscrete(nvec)`, once globally or once per cell, with a legality mask per logit.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ActionSpec {
    pub layout: ActionLayout,
    pub nvec: Vec<u32>,
    /// 1 for `Global`, `height * width` for `PerCell`.
    pub cells: usize,
    /// Human-readable names of the values of each component (may be empty).
    #[serde(default)]
    pub names: Vec<Vec<String>>,
}

impl ActionSpec {
    /// `i32`s per host-slot row of the action buffer.
    pub fn len(&self) -> usize {
        self.nvec.len() * self.cells
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Mask bytes per host-slot row: one per logit.
    pub fn mask_len(&self) -> usize {
        self.nvec.iter().map(|&n| n as usize).sum::<usize>() * self.cells
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RenderSpec {
    pub width: usize,
    pub height: usize,
}

/// Everything the host and agents know about a pool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvSpec {
    pub name: String,
    /// All player slots in game order.
    pub players: Vec<PlayerSlot>,
    pub planes: PlanesSpec,
    pub vector: VectorSpec,
    pub action: ActionSpec,
    /// Capacity of the per-env event list of one call.
    pub max_events_per_step: usize,
    /// Environment steps after which an episode is truncated, if any.
    pub max_episode_steps: Option<u64>,
    pub render: Option<RenderSpec>,
}

impl EnvSpec {
    /// Player slots driven by the host, in the order of their buffer rows.
    pub fn host_slots(&self) -> usize {
        self.players
            .iter()
            .filter(|p| p.driver == SlotDriver::Host)
            .count()
    }

    /// Check that the spec is self-consistent: plane names and bounds, vector bounds, action
    /// cells for the layout, action names, a non-empty `nvec` without zeros. Run at every
    /// pool's creation, so no consumer meets an invalid spec.
    pub fn validate(&self) -> Result<(), String> {
        let (p, v, a) = (&self.planes, &self.vector, &self.action);
        let mut problems = Vec::new();
        if p.names.len() != p.channels {
            problems.push(format!(
                "{} plane names for {} channels",
                p.names.len(),
                p.channels
            ));
        }
        if p.low.partial_cmp(&p.high).is_none_or(|o| o.is_gt()) {
            problems.push(format!("plane bounds {}..{}", p.low, p.high));
        }
        if v.low.len() != v.len() || v.high.len() != v.len() {
            problems.push("vector names/low/high lengths differ".into());
        }
        if let Some(i) = (0..v.low.len().min(v.high.len()))
            .find(|&i| v.low[i].partial_cmp(&v.high[i]).is_none_or(|o| o.is_gt()))
        {
            problems.push(format!(
                "vector bound {i} ({}) is {}..{}",
                v.names.get(i).map_or("?", |s| s),
                v.low[i],
                v.high[i]
            ));
        }
        let want_cells = match a.layout {
            ActionLayout::Global => 1,
            ActionLayout::PerCell => p.height * p.width,
        };
        if a.cells != want_cells {
            problems.push(format!(
                "{:?} action has {} cells, expected {want_cells}",
                a.layout, a.cells
            ));
        }
        if a.nvec.is_empty() || a.nvec.contains(&0) {
            problems.push("the action nvec is empty or has a 0 component".into());
        }
        if !a.names.is_empty() && a.names.len() != a.nvec.len() {
            problems.push("action names do not match nvec".into());
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems.join("; "))
        }
    }

    /// Game-order index of the `row_slot`-th host slot.
    pub fn host_slot_player(&self, row_slot: usize) -> Option<usize> {
        self.players
            .iter()
            .enumerate()
            .filter(|(_, p)| p.driver == SlotDriver::Host)
            .nth(row_slot)
            .map(|(i, _)| i)
    }
}
