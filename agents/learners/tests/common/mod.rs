//! A tiny game for the learners' tests: a corridor of `length` cells. The agent starts at the
//! left end and wins by reaching the right end within `max_steps` steps (reward +1), else loses.
//! Actions: 0 left (illegal at the left end), 1 right, 2 a value that is never legal. With
//! `per_cell: true` the action is GridNet-style, one choice per cell among {left, right,
//! never-legal, no-op}: the agent's cell may only move, every other cell may only no-op.
//! Stepping with an illegal value is an error, so a learner that ever picks a masked action
//! fails its run. Moving left costs 1 (a safety cost to count). Random play rarely wins.
#![allow(dead_code)]

use bot_host_policy::DirectVecEnv;
use bot_host_sdk::spec::*;
use bot_host_sdk::{Bridge, BridgeError, Config, Describe, EnvOut, Event, Planes, event_kind};

pub struct Corridor {
    spec: EnvSpec,
    len: usize,
    max_steps: u32,
    per_cell: bool,
    pos: Vec<usize>,
    t: Vec<u32>,
}

impl Corridor {
    fn observe(&self, env: usize, out: &mut EnvOut<'_>) {
        let (p, l) = (self.pos[env], self.len);
        let mut s = out.slot(0);
        if let Planes::U8(planes) = &mut s.planes {
            planes.fill(0);
            planes[p] = 1;
        }
        s.vector[0] = self.t[env] as f32 / self.max_steps as f32;
        s.mask.fill(0);
        if self.per_cell {
            for c in 0..l {
                if c == p {
                    s.mask[c * 4] = u8::from(p > 0);
                    s.mask[c * 4 + 1] = 1;
                } else {
                    s.mask[c * 4 + 3] = 1;
                }
            }
        } else {
            s.mask[0] = u8::from(p > 0);
            s.mask[1] = 1;
        }
    }
}

impl Bridge for Corridor {
    fn describe() -> Describe {
        Describe {
            name: "corridor".into(),
            version: "0".into(),
            description: "test corridor".into(),
            bots: vec![],
            best: String::new(),
            maps: vec![],
            options: Default::default(),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        config.check_known_options(&["length", "max_steps", "per_cell"])?;
        let len: usize = config.option("length", 7)?;
        let max_steps: u32 = config.option("max_steps", 12)?;
        let per_cell: bool = config.option("per_cell", false)?;
        let action = if per_cell {
            ActionSpec {
                layout: ActionLayout::PerCell,
                nvec: vec![4],
                cells: len,
                names: vec![],
            }
        } else {
            ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![3],
                cells: 1,
                names: vec![],
            }
        };
        let spec = EnvSpec {
            name: "corridor".into(),
            players: vec![PlayerSlot {
                name: "walker".into(),
                driver: SlotDriver::Host,
            }],
            planes: PlanesSpec {
                channels: 1,
                height: 1,
                width: len,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec!["position".into()],
            },
            vector: VectorSpec {
                names: vec!["time".into()],
                low: vec![0.0],
                high: vec![1.0],
            },
            action,
            max_events_per_step: 1,
            max_episode_steps: Some(u64::from(max_steps)),
            render: None,
        };
        Ok(Corridor {
            spec,
            len,
            max_steps,
            per_cell,
            pos: vec![0; num_envs],
            t: vec![0; num_envs],
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, _seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        self.pos[env] = 0;
        self.t[env] = 0;
        self.observe(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        let p = self.pos[env];
        let a = if self.per_cell {
            for (c, &v) in actions.iter().enumerate() {
                if c != p && v != 3 {
                    return Err(BridgeError(format!("cell {c}: value {v} is masked")));
                }
            }
            actions[p]
        } else {
            actions[0]
        };
        match a {
            0 if p > 0 => {
                self.pos[env] -= 1;
                out.cost[0] = 1.0;
            }
            1 => self.pos[env] += 1,
            _ => return Err(BridgeError(format!("action {a} at position {p} is masked"))),
        }
        self.t[env] += 1;
        let won = self.pos[env] == self.len - 1;
        if won || self.t[env] >= self.max_steps {
            out.reward[0] = if won { 1.0 } else { 0.0 };
            out.set_terminated(true);
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: if won { 0 } else { 1 },
                ..Event::default()
            });
        }
        self.observe(env, out);
        Ok(())
    }
}

pub fn corridor(envs: usize, per_cell: bool) -> DirectVecEnv<Corridor> {
    DirectVecEnv::<Corridor>::new(&["host"], serde_json::json!({"per_cell": per_cell}), envs)
        .unwrap()
}

/// `workers` boxed corridor VecEnvs of `envs` envs each.
pub fn corridors(
    workers: usize,
    envs: usize,
    per_cell: bool,
) -> Vec<Box<dyn bot_host_policy::VecEnv + Send>> {
    (0..workers)
        .map(|_| Box::new(corridor(envs, per_cell)) as Box<dyn bot_host_policy::VecEnv + Send>)
        .collect()
}

/// A small network and 1 libtorch thread, for CI-sized runs.
pub fn small_net() -> serde_json::Map<String, serde_json::Value> {
    tch::set_num_threads(1);
    let v = serde_json::json!({"net_channels": [8], "net_vector_hidden": 8, "net_hidden": 32});
    v.as_object().unwrap().clone()
}

pub fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("bh-learners-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}
