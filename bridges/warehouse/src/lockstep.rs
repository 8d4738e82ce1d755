//! Lockstep replay of episodes recorded from the Python original (`cair/deep-warehouse`):
//! each trace line is one episode of a fresh `Environment` (agent 0 a plain `Agent`, the
//! others `ManhattanAgent`s), with its reset's spawn cells and orders, and per tick the
//! learner's action, the orders handed out, every agent's state, the statistics, exp3
//! `Reward0` and the learner's `State1`. The replay builds the engine in compat mode with that
//! set-up, feeds it the recorded spawn cells and orders through a [`Script`], applies the
//! learner's action, ticks, and compares every field (floats exactly; `State1` to 1e-12).
//!
//! The trace format is the bridge README's "Lockstep traces". An episode stops being compared
//! at its first tick with a difference (later ticks would only repeat it). Nothing here
//! panics on a bad trace: a malformed line is an error naming the file and line.

use serde::Deserialize;

use crate::engine::observe::state1;
use crate::engine::{
    Action, Compat, Config, Control, Event, Rewards, Script, Source, SpawnStrategy, World,
};

/// How many differences a [`Replay`] keeps the text of.
pub const KEEP: usize = 20;

/// The `setup` object of a trace line.
#[derive(Debug, Clone, Deserialize)]
pub struct Setup {
    pub width: i32,
    pub height: i32,
    pub taxis: usize,
    pub tps: u32,
    pub control: String,
    pub spawn: String,
    pub delivery_points: Vec<[i32; 2]>,
}

/// One recorded tick.
#[derive(Debug, Clone, Deserialize)]
pub struct Tick {
    pub action: i64,
    #[serde(default)]
    pub orders: Vec<[i32; 5]>,
    /// Per agent `[x, y, state, heading, thrust, task, picked]`.
    pub agents: Vec<[f64; 7]>,
    pub pickups: Vec<u64>,
    pub deliveries: Vec<u64>,
    pub reward: f64,
    pub terminal: bool,
    pub state1: Vec<f64>,
}

/// One trace line: one episode.
#[derive(Debug, Clone, Deserialize)]
pub struct Episode {
    pub setup: Setup,
    pub spawns: Vec<[i32; 2]>,
    pub reset_orders: Vec<[i32; 5]>,
    pub ticks: Vec<Tick>,
}

/// What a replay found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Replay {
    pub episodes: usize,
    /// Ticks compared (an episode's ticks up to and including its first differing one).
    pub ticks: usize,
    pub differences: usize,
    /// The first [`KEEP`] differences, each naming file, line, tick and field.
    pub first: Vec<String>,
}

impl Replay {
    fn differ(&mut self, what: String) {
        self.differences += 1;
        if self.first.len() < KEEP {
            self.first.push(what);
        }
    }

    pub fn merge(&mut self, other: Replay) {
        self.episodes += other.episodes;
        self.ticks += other.ticks;
        self.differences += other.differences;
        for d in other.first {
            if self.first.len() < KEEP {
                self.first.push(d);
            }
        }
    }

    /// `episodes N ticks T differences D`.
    pub fn summary(&self) -> String {
        format!(
            "episodes {} ticks {} differences {}",
            self.episodes, self.ticks, self.differences
        )
    }
}

/// The engine config of a recorded set-up: compat, no respawn, no avoidance.
pub fn config(setup: &Setup) -> Result<Config, String> {
    Ok(Config {
        width: setup.width,
        height: setup.height,
        delivery_points: setup.delivery_points.iter().map(|&[x, y]| (x, y)).collect(),
        spawn: SpawnStrategy::from_name(&setup.spawn)
            .ok_or_else(|| format!("setup.spawn \"{}\" is not location or random", setup.spawn))?,
        taxis: setup.taxis,
        tps: setup.tps,
        control: Control::from_name(&setup.control).ok_or_else(|| {
            format!(
                "setup.control \"{}\" is not constant or constant_acceleration",
                setup.control
            )
        })?,
        respawn: false,
        wait_if_blocked: false,
        sensor_walls: false,
        compat: Compat::ALL,
    })
}

fn draw(o: &[i32; 5]) -> (i32, i32, i32, i32) {
    (o[1], o[2], o[3], o[4])
}

/// The taxis that got an order in the world's last tick or reset, in order.
fn ordered(world: &World) -> Vec<i32> {
    world
        .events()
        .iter()
        .filter_map(|e| match e {
            Event::Order { taxi } => Some(*taxi as i32),
            _ => None,
        })
        .collect()
}

/// The engine's view of agent `i` in the trace's encoding.
fn agent_row(world: &World, i: usize) -> [f64; 7] {
    let t = world.taxi(i);
    let (x, y) = t.cell().unwrap_or((-1, -1));
    [
        x as f64,
        y as f64,
        t.state as u8 as f64,
        t.heading.map_or(-1.0, |h| h.index() as f64),
        t.thrust,
        t.task.is_some() as u8 as f64,
        t.task.is_some_and(|o| o.picked_up) as u8 as f64,
    ]
}

const FIELDS: [&str; 7] = ["x", "y", "state", "heading", "thrust", "task", "picked"];

/// Replay one episode; `label` names it in differences (file:line).
pub fn replay_episode(ep: &Episode, label: &str) -> Replay {
    let mut r = Replay {
        episodes: 1,
        ..Replay::default()
    };
    let cfg = match config(&ep.setup) {
        Ok(c) => c,
        Err(e) => {
            r.differ(format!("{label}: {e}"));
            return r;
        }
    };
    let mut world = match World::new(cfg) {
        Ok(w) => w,
        Err(e) => {
            r.differ(format!("{label}: setup: {e}"));
            return r;
        }
    };
    let n = ep.setup.taxis;
    let spawns = ep.spawns.iter().map(|&[x, y]| (x, y)).collect();
    let orders = ep.reset_orders.iter().map(draw).collect();
    if let Err(e) = world.reset_with(Source::Script(Script::new(spawns, orders))) {
        r.differ(format!("{label}: reset: {e}"));
        return r;
    }
    let want: Vec<i32> = ep.reset_orders.iter().map(|o| o[0]).collect();
    let got = ordered(&world);
    if got != want {
        r.differ(format!(
            "{label}: reset: orders went to taxis {got:?}, the trace hands them to {want:?}"
        ));
        return r;
    }
    for (k, tick) in ep.ticks.iter().enumerate() {
        let at = format!("{label} tick {}", k + 1);
        r.ticks += 1;
        let before = r.differences;
        let Some(action) = Action::from_index(tick.action) else {
            r.differ(format!("{at}: action {} is outside 0..=4", tick.action));
            return r;
        };
        if let Some(s) = world.source_mut().script_mut() {
            s.orders.clear();
            s.missing_orders = 0;
            s.push_orders(tick.orders.iter().map(draw));
        }
        world.act(0, action);
        world.tick();
        let want: Vec<i32> = tick.orders.iter().map(|o| o[0]).collect();
        let got = ordered(&world);
        if got != want {
            r.differ(format!(
                "{at}: orders went to taxis {got:?}, the trace has {want:?}"
            ));
        }
        if tick.agents.len() != n || tick.pickups.len() != n || tick.deliveries.len() != n {
            r.differ(format!(
                "{at}: the trace lists {} agents, {} pickups, {} deliveries for {n} taxis",
                tick.agents.len(),
                tick.pickups.len(),
                tick.deliveries.len()
            ));
            return r;
        }
        for i in 0..n {
            let mine = agent_row(&world, i);
            for (f, (a, b)) in mine.iter().zip(&tick.agents[i]).enumerate() {
                if a != b {
                    r.differ(format!(
                        "{at}: agent {i} {}: engine {a}, trace {b}",
                        FIELDS[f]
                    ));
                }
            }
            let t = world.taxi(i);
            if t.total_pickups as u64 != tick.pickups[i] {
                r.differ(format!(
                    "{at}: agent {i} pickups: engine {}, trace {}",
                    t.total_pickups, tick.pickups[i]
                ));
            }
            if t.total_deliveries as u64 != tick.deliveries[i] {
                r.differ(format!(
                    "{at}: agent {i} deliveries: engine {}, trace {}",
                    t.total_deliveries, tick.deliveries[i]
                ));
            }
        }
        let (reward, terminal) = Rewards::REWARD0.of(world.taxi(0).state);
        if reward != tick.reward || terminal != tick.terminal {
            r.differ(format!(
                "{at}: reward, terminal: engine {reward}, {terminal}; trace {}, {}",
                tick.reward, tick.terminal
            ));
        }
        let s = state1(&world, 0);
        if tick.state1.len() != s.len() {
            r.differ(format!(
                "{at}: state1 has {} values, expected {}",
                tick.state1.len(),
                s.len()
            ));
        } else {
            for (f, (a, b)) in s.iter().zip(&tick.state1).enumerate() {
                if (a - b).abs() > 1e-12 || a.is_nan() != b.is_nan() {
                    r.differ(format!("{at}: state1[{f}]: engine {a}, trace {b}"));
                }
            }
        }
        if r.differences > before {
            return r;
        }
    }
    r
}

/// Replay every line of a trace file's text; `origin` names it.
pub fn replay_text(text: &str, origin: &str) -> Result<Replay, String> {
    let mut all = Replay::default();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let ep: Episode = serde_json::from_str(line)
            .map_err(|e| format!("{origin}:{}: not a trace episode: {e}", i + 1))?;
        all.merge(replay_episode(&ep, &format!("{origin}:{}", i + 1)));
    }
    Ok(all)
}

/// Replay every episode of the files at `paths`.
pub fn replay_files<P: AsRef<std::path::Path>>(paths: &[P]) -> Result<Replay, String> {
    let mut all = Replay::default();
    for p in paths {
        let p = p.as_ref();
        let text = std::fs::read_to_string(p).map_err(|e| format!("trace {}: {e}", p.display()))?;
        all.merge(replay_text(&text, &p.display().to_string())?);
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    /// Protects exact float comparison: trace floats are Python `repr`s (shortest round-trip),
    /// and must parse to the same double (serde_json's default parser may be 1 ulp off; the
    /// crate enables `float_roundtrip`).
    #[test]
    fn trace_floats_parse_exactly() {
        for (text, want) in [
            ("0.2200000000000004", 0.2200000000000004f64),
            ("0.22000000000000042", 0.22000000000000042),
            ("0.9999999999999999", 0.9999999999999999),
            ("0.36363636363636365", 4.0 / 11.0),
        ] {
            let got: f64 = serde_json::from_str(text).unwrap();
            assert_eq!(got.to_bits(), want.to_bits(), "{text}");
        }
    }
}
