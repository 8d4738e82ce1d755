//! A tiny game for S-ORACLE's tests, written as an in-process bridge and stepped through the
//! one vector env (`DirectVecEnv`): a corridor of `len` cells. Every row starts at the left end
//! and wins by reaching the right end within `max_steps` steps (reward +1 on that step), else
//! the episode ends undecided (a draw). Actions (one Discrete(3)): 0 left (illegal at the left end; costs 1), 1 right, 2 never
//! legal; the SDK refuses an out-of-range value and this bridge refuses a masked one, so an
//! agent that ever picks one fails its test. Observation: a one-hot position plane
//! `[1, 1, len]` (u8) and the elapsed fraction of `max_steps`. Random play rarely wins (a
//! reflected random walk), the best play takes `len - 1` steps. Its one bot, `hug_left`, steps
//! left whenever it may (the worst legal play, unmistakable in a trace).
#![allow(dead_code)]

use bot_host_policy::{DirectVecEnv, VecEnv};
use bot_host_sdk::options::{Kind, OptionDef, Options};
use bot_host_sdk::spec::*;
use bot_host_sdk::{ACTION_DELEGATE, Bridge, BridgeError, Config, Describe, EnvOut, Planes};

/// The corridor as a vector env of `envs` rows.
pub type Corridor = DirectVecEnv<CorridorGame>;

const OPTIONS: &[OptionDef] = &[
    OptionDef::new("len", Kind::int(7, 2, 64), "cells of the corridor"),
    OptionDef::new("max_steps", Kind::int(12, 1, 10_000), "steps before a loss"),
];

pub struct CorridorGame {
    spec: EnvSpec,
    len: usize,
    max_steps: u32,
    /// Whether the host slot may delegate to `hug_left`.
    stand_in: bool,
    pos: Vec<usize>,
    t: Vec<u32>,
}

pub fn spec(len: usize, max_steps: u32) -> EnvSpec {
    EnvSpec {
        name: "oracle-corridor".into(),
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
        action: ActionSpec {
            layout: ActionLayout::Global,
            nvec: vec![3],
            cells: 1,
            names: vec![],
        },
        max_events_per_step: 1,
        max_episode_steps: Some(u64::from(max_steps)),
        render: None,
    }
}

/// `hug_left`'s choice at position `pos`.
pub fn hug_left(pos: usize) -> i32 {
    if pos > 0 { 0 } else { 1 }
}

impl CorridorGame {
    fn observe(&self, e: usize, out: &mut EnvOut<'_>) {
        let Planes::U8(planes) = &mut out.planes else {
            unreachable!("u8 planes");
        };
        planes.fill(0);
        planes[self.pos[e]] = 1;
        out.vector[0] = self.t[e] as f32 / self.max_steps as f32;
        out.mask.copy_from_slice(&[u8::from(self.pos[e] > 0), 1, 0]);
    }
}

impl Bridge for CorridorGame {
    fn describe() -> Describe {
        Describe {
            name: "oracle-corridor".into(),
            version: "1".into(),
            description: "a corridor to walk to its right end".into(),
            bots: vec!["hug_left".into()],
            best: "hug_left".into(),
            maps: vec![],
            options: bot_host_sdk::options::describe(OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let o = Options::parse(OPTIONS, config)?;
        let (len, max_steps) = (o.int("len") as usize, o.int("max_steps") as u32);
        Ok(CorridorGame {
            spec: spec(len, max_steps),
            len,
            max_steps,
            stand_in: config.stand_in(0).is_some(),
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

    fn step(&mut self, e: usize, actions: &[i32], out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let mut a = actions[0];
        if a == ACTION_DELEGATE && self.stand_in {
            a = hug_left(self.pos[e]);
            out.taken(0)[0] = a;
        }
        if a == 0 && self.pos[e] == 0 {
            return Err(BridgeError::new(format!(
                "env {e}: action 0 (left) is masked at the left end"
            )));
        }
        if a == 0 {
            self.pos[e] -= 1;
            out.cost[0] = 1.0;
        } else {
            self.pos[e] += 1;
        }
        self.t[e] += 1;
        let won = self.pos[e] == self.len - 1;
        if won {
            out.reward[0] = 1.0;
            out.events.push(bot_host_sdk::Event {
                kind: bot_host_sdk::event_kind::GAME_OVER,
                player: 0,
                ..Default::default()
            });
        } else if self.t[e] >= self.max_steps {
            out.events.push(bot_host_sdk::Event {
                kind: bot_host_sdk::event_kind::GAME_OVER,
                player: -1,
                ..Default::default()
            });
        }
        out.set_terminated(won || self.t[e] >= self.max_steps);
        self.observe(e, out);
        Ok(())
    }
}

/// `envs` corridors of `len` cells as one vector env, already reset (optionally with
/// `hug_left` standing in for the walker).
pub fn corridor(envs: usize, len: usize, max_steps: u32, stand_in: bool) -> Corridor {
    let mut config = serde_json::json!({
        "players": ["host"],
        "auto_reset": false,
        "options": { "len": len, "max_steps": max_steps },
    });
    if stand_in {
        config["stand_ins"] = serde_json::json!(["hug_left"]);
    }
    let pool = bot_host_sdk::DirectPool::<CorridorGame>::new(&config.to_string(), envs)
        .expect("the corridor's config is valid");
    let mut env = bot_host_policy::PoolEnv::over(pool);
    env.reset(0).expect("the corridor resets");
    env
}

/// `workers` boxed corridors of `envs` rows each.
pub fn corridors(workers: usize, envs: usize, len: usize) -> Vec<Box<dyn VecEnv + Send>> {
    (0..workers)
        .map(|_| Box::new(corridor(envs, len, 12, false)) as Box<dyn VecEnv + Send>)
        .collect()
}

/// CI-sized hyperparameters (1 libtorch thread).
pub fn small() -> serde_json::Map<String, serde_json::Value> {
    tch::set_num_threads(1);
    let v = serde_json::json!({
        "batch_size": 8, "seq_len": 12, "buffer_size": 4000, "wm_width": 64,
        "wm_channels": [8, 8, 8], "deter": 32, "stoch": 8, "codebook": 32,
        "imagine_starts": 32, "latent_leaps": 10, "actor_hidden": 32,
        "learning_starts": 200, "collect_steps": 4, "wm_lr": 1e-3, "atoms": 21,
        "swa_start": 50, "swa_cycle": 20
    });
    v.as_object().unwrap().clone()
}

pub fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("bh-oracle-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}
