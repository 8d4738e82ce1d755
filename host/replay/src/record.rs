//! [`Recorder`]: a [`RawPool`] that passes every call through and writes each finished
//! episode of its envs as a replay file.

use std::path::PathBuf;

use bot_host_sdk::{EnvSpec, Frame, PoolBuffers, PoolError, RawPool, event_kind};

use crate::format::{End, FORMAT, FORMAT_VERSION, Head, Replay, obs_hash, spec_hash};

/// What every replay of a recording shares, and where the files go.
#[derive(Debug, Clone)]
pub struct RecordingMeta {
    pub dir: PathBuf,
    pub bridge: String,
    pub bridge_version: String,
    /// The config the pool was created with.
    pub config: serde_json::Value,
    pub scenario: Option<String>,
}

/// One env's episode so far.
#[derive(Debug)]
struct Open {
    seed: u64,
    start_hash: String,
    steps: Vec<Vec<i32>>,
    bridge_return: Vec<f64>,
    flags: (bool, bool),
    winner: Option<i32>,
}

/// A pass-through pool that records. An episode is written when its env is reset for the
/// next one, or by [`Recorder::finish`]; the file is `DIR/BRIDGE-SEED.replay` (the seed as 16
/// hex digits). Recording appends to a growing list each step; without a `meta` nothing is
/// kept and each call only passes through.
#[derive(Debug)]
pub struct Recorder<P> {
    pool: P,
    meta: Option<RecordingMeta>,
    spec_hash: String,
    open: Vec<Option<Open>>,
    written: Vec<PathBuf>,
}

impl<P: RawPool> Recorder<P> {
    pub fn new(pool: P, meta: Option<RecordingMeta>) -> Recorder<P> {
        Recorder {
            spec_hash: spec_hash(pool.spec()),
            open: (0..pool.num_envs()).map(|_| None).collect(),
            written: Vec::new(),
            meta,
            pool,
        }
    }

    pub fn inner(&self) -> &P {
        &self.pool
    }

    /// Write the episodes still open (those that ended when their env went idle) and return
    /// the paths of every file this recorder wrote, in the order written.
    pub fn finish(mut self) -> Result<Vec<PathBuf>, PoolError> {
        for env in 0..self.open.len() {
            self.close(env)?;
        }
        Ok(self.written)
    }

    fn close(&mut self, env: usize) -> Result<(), PoolError> {
        let (Some(meta), Some(open)) = (&self.meta, self.open[env].take()) else {
            return Ok(());
        };
        if open.steps.is_empty() {
            return Ok(());
        }
        let spec = self.pool.spec();
        let head = Head {
            format: FORMAT.into(),
            version: FORMAT_VERSION,
            bridge: meta.bridge.clone(),
            bridge_version: meta.bridge_version.clone(),
            spec_hash: self.spec_hash.clone(),
            config: meta.config.clone(),
            scenario: meta.scenario.clone(),
            seed: open.seed,
            players: spec.players.len(),
            host_slots: spec.host_slots(),
            action_len: spec.action.len(),
            start_hash: open.start_hash,
        };
        let replay = Replay {
            head,
            steps: open.steps,
            end: End {
                terminated: open.flags.0,
                truncated: open.flags.1,
                winner: open.winner,
                bridge_return: open.bridge_return,
                final_hash: obs_hash(spec, self.pool.buffers(), env),
            },
        };
        let path = meta
            .dir
            .join(format!("{}-{:016x}.replay", meta.bridge, open.seed));
        replay
            .write(&path)
            .map_err(|e| PoolError::new(meta.dir.display().to_string(), "record", e.to_string()))?;
        self.written.push(path);
        Ok(())
    }
}

impl<P: RawPool> RawPool for Recorder<P> {
    fn spec(&self) -> &EnvSpec {
        self.pool.spec()
    }

    fn num_envs(&self) -> usize {
        self.pool.num_envs()
    }

    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        if self.meta.is_some() {
            // The buffers still hold the ending episodes' last observations.
            for &id in ids {
                self.close(id as usize)?;
            }
        }
        self.pool.reset(ids, seeds)?;
        if self.meta.is_some() {
            let spec = self.pool.spec();
            for (&id, &seed) in ids.iter().zip(seeds) {
                self.open[id as usize] = Some(Open {
                    seed,
                    start_hash: obs_hash(spec, self.pool.buffers(), id as usize),
                    steps: Vec::new(),
                    bridge_return: vec![0.0; spec.host_slots()],
                    flags: (false, false),
                    winner: None,
                });
            }
        }
        Ok(())
    }

    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        self.pool.step(ids, actions)?;
        if self.meta.is_none() {
            return Ok(());
        }
        let spec = self.pool.spec();
        let row = spec.host_slots() * spec.action.len();
        let b = self.pool.buffers();
        for &id in ids {
            let env = id as usize;
            let Some(open) = self.open[env].as_mut() else {
                continue;
            };
            let mut step = Vec::with_capacity(row + b.env_taken(env).len());
            step.extend_from_slice(&actions[env * row..(env + 1) * row]);
            step.extend_from_slice(&b.taken[b.env_taken(env)]);
            open.steps.push(step);
            let slots = open.bridge_return.len();
            for (s, ret) in open.bridge_return.iter_mut().enumerate() {
                *ret += f64::from(b.reward[env * slots + s]);
            }
            open.flags = (b.terminated[env] != 0, b.truncated[env] != 0);
            if let Some(e) = b
                .env_events(env)
                .iter()
                .find(|e| e.kind == event_kind::GAME_OVER)
            {
                open.winner = Some(e.player);
            }
        }
        Ok(())
    }

    fn buffers(&self) -> &PoolBuffers {
        self.pool.buffers()
    }

    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        self.pool.buffers_mut()
    }

    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        self.pool.info()
    }

    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        self.pool.render(env)
    }
}
