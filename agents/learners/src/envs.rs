//! The environments of a run: each [`VecEnv`] steps on its own thread ([`Workers`]), while
//! the learner batches every row into one forward pass. [`EnvRunner`] is one env with its
//! episode bookkeeping, used by the worker threads and by IMPALA's actors.
//!
//! Buffers travel between threads by ownership (a boxed exchange sent back and forth), so a
//! step allocates nothing once the first step has sized them.

use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

use bot_host_nn::checkpoint::SpecFingerprint;
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_policy::{EpisodeRow, VecEnv};
use bot_host_sdk::{EnvSpec, rng::mix_seed};

use crate::LearnError;

/// What one step of one env produced.
#[derive(Debug)]
pub struct StepOut {
    pub obs: ObsRows,
    pub rewards: Vec<f32>,
    pub costs: Vec<f32>,
    /// 1.0 where the row's episode ended on this step (terminated or truncated).
    pub dones: Vec<f32>,
    /// Rows whose episode was truncated on this step (ascending), and the observations those
    /// episodes ended on, one row each: a learner bootstraps from them instead of treating
    /// the cut as an end. Empty when the env cannot keep final observations.
    pub truncated_rows: Vec<usize>,
    pub final_obs: ObsRows,
    pub episodes: Vec<EpisodeRow>,
    /// Per row: the action it played (what was sent, or what its stand-in bot chose).
    pub taken: Vec<i32>,
}

impl StepOut {
    pub fn new(dims: ObsDims) -> StepOut {
        StepOut {
            obs: ObsRows::new(dims),
            rewards: Vec::new(),
            costs: Vec::new(),
            dones: Vec::new(),
            truncated_rows: Vec::new(),
            final_obs: ObsRows::new(dims),
            episodes: Vec::new(),
            taken: Vec::new(),
        }
    }
}

/// One env of a run, stepped into a [`StepOut`].
pub struct EnvRunner {
    env: Box<dyn VecEnv + Send>,
    rows: usize,
}

impl std::fmt::Debug for EnvRunner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvRunner")
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl EnvRunner {
    pub fn new(env: Box<dyn VecEnv + Send>) -> EnvRunner {
        let rows = env.rows();
        EnvRunner { env, rows }
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn reset(&mut self, seed: u64, out: &mut StepOut) -> Result<(), String> {
        self.env.reset(seed).map_err(|e| e.to_string())?;
        out.obs.clear();
        out.obs.push_batch(&self.env.batch(), self.rows);
        Ok(())
    }

    pub fn step(&mut self, actions: &[i32], out: &mut StepOut) -> Result<(), String> {
        self.env.step(actions).map_err(|e| e.to_string())?;
        out.obs.clear();
        out.obs.push_batch(&self.env.batch(), self.rows);
        out.rewards.clear();
        out.rewards
            .extend_from_slice(&self.env.rewards()[..self.rows]);
        out.costs.clear();
        out.costs.extend_from_slice(&self.env.costs()[..self.rows]);
        out.dones.clear();
        out.episodes.clear();
        out.truncated_rows.clear();
        out.final_obs.clear();
        if let Some(f) = self.env.finals() {
            for (k, &r) in f.rows.iter().enumerate() {
                out.truncated_rows.push(r);
                out.final_obs.push_batch_row(&f.batch, k);
            }
        }
        for r in 0..self.rows {
            let (term, trunc) = self.env.done(r);
            out.dones.push(f32::from(u8::from(term || trunc)));
        }
        out.episodes.extend_from_slice(self.env.finished());
        out.taken.clear();
        for r in 0..self.rows {
            out.taken.extend_from_slice(self.env.taken(r));
        }
        Ok(())
    }
}

/// Check that every env shares one spec and has rows; returns that spec.
pub fn common_spec(envs: &[Box<dyn VecEnv + Send>]) -> Result<EnvSpec, LearnError> {
    let first = envs
        .first()
        .ok_or_else(|| LearnError::Env("no environments to train on".into()))?;
    let fp = SpecFingerprint::of(first.spec());
    for (i, e) in envs.iter().enumerate() {
        let f = SpecFingerprint::of(e.spec());
        if f != fp {
            return Err(LearnError::Env(format!(
                "worker {i} is {f}, worker 0 is {fp}"
            )));
        }
        if e.rows() == 0 {
            return Err(LearnError::Env(format!(
                "worker {i} has no host rows to learn on"
            )));
        }
    }
    Ok(first.spec().clone())
}

/// The seed of worker `w`'s env resets.
pub fn worker_seed(seed: u64, w: usize) -> u64 {
    mix_seed(seed ^ mix_seed(0x574F_524B ^ w as u64))
}

struct Exchange {
    actions: Vec<i32>,
    out: StepOut,
}

enum Msg {
    Reset(u64, Box<Exchange>),
    Step(Box<Exchange>),
}

type Reply = (Box<Exchange>, Result<(), String>);

struct Worker {
    tx: Option<Sender<Msg>>,
    rx: Receiver<Reply>,
    join: Option<JoinHandle<()>>,
    buf: Option<Box<Exchange>>,
    rows: usize,
}

/// Every env of a run, stepped in parallel, seen as one batch of rows (worker order).
pub struct Workers {
    workers: Vec<Worker>,
    action_len: usize,
    pub rows: usize,
    /// Current observations of every row.
    pub obs: ObsRows,
    pub rewards: Vec<f32>,
    pub costs: Vec<f32>,
    pub dones: Vec<f32>,
    /// Rows truncated on the last step and the observations they ended on
    /// ([`StepOut::truncated_rows`], with rows numbered across workers).
    pub truncated_rows: Vec<usize>,
    pub final_obs: ObsRows,
    /// Episodes that ended on the last step.
    pub episodes: Vec<EpisodeRow>,
    /// Per row: the action it played on the last step ([`StepOut::taken`]).
    pub taken: Vec<i32>,
}

impl std::fmt::Debug for Workers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workers")
            .field("envs", &self.workers.len())
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl Workers {
    /// Start one thread per env and reset every env (worker `w` from [`worker_seed`]).
    pub fn start(
        envs: Vec<Box<dyn VecEnv + Send>>,
        spec: &EnvSpec,
        seed: u64,
    ) -> Result<Workers, LearnError> {
        let dims = ObsDims::new(spec);
        let mut workers = Vec::new();
        let mut rows = 0;
        for (w, env) in envs.into_iter().enumerate() {
            let (tx, wrx) = channel::<Msg>();
            let (wtx, rx) = channel::<Reply>();
            let n = env.rows();
            rows += n;
            let join = std::thread::Builder::new()
                .name(format!("env-worker-{w}"))
                .spawn(move || {
                    let mut runner = EnvRunner::new(env);
                    while let Ok(msg) = wrx.recv() {
                        let reply = match msg {
                            Msg::Reset(s, mut ex) => {
                                let r = runner.reset(s, &mut ex.out);
                                (ex, r)
                            }
                            Msg::Step(mut ex) => {
                                let r = runner.step(&ex.actions, &mut ex.out);
                                (ex, r)
                            }
                        };
                        if wtx.send(reply).is_err() {
                            break;
                        }
                    }
                })
                .map_err(|e| LearnError::Env(format!("cannot start worker {w}: {e}")))?;
            workers.push(Worker {
                tx: Some(tx),
                rx,
                join: Some(join),
                buf: Some(Box::new(Exchange {
                    actions: vec![0; n * spec.action.len()],
                    out: StepOut::new(dims),
                })),
                rows: n,
            });
        }
        let mut all = Workers {
            workers,
            action_len: spec.action.len(),
            rows,
            obs: ObsRows::new(dims),
            rewards: Vec::new(),
            costs: Vec::new(),
            dones: Vec::new(),
            truncated_rows: Vec::new(),
            final_obs: ObsRows::new(dims),
            episodes: Vec::new(),
            taken: Vec::new(),
        };
        all.exchange(|w, _, ex| Msg::Reset(worker_seed(seed, w), ex))?;
        Ok(all)
    }

    /// Step every env with one action row per row.
    pub fn step(&mut self, actions: &[i32]) -> Result<(), LearnError> {
        let alen = self.action_len;
        self.exchange(|_, rows, mut ex| {
            ex.actions
                .copy_from_slice(&actions[rows.start * alen..rows.end * alen]);
            Msg::Step(ex)
        })
    }

    fn exchange(
        &mut self,
        mut msg: impl FnMut(usize, std::ops::Range<usize>, Box<Exchange>) -> Msg,
    ) -> Result<(), LearnError> {
        let mut first = 0;
        for (i, w) in self.workers.iter_mut().enumerate() {
            let ex = w
                .buf
                .take()
                .ok_or_else(|| LearnError::Env(format!("worker {i} lost its buffers")))?;
            let m = msg(i, first..first + w.rows, ex);
            first += w.rows;
            let sent = w.tx.as_ref().is_some_and(|tx| tx.send(m).is_ok());
            if !sent {
                return Err(LearnError::Env(format!("worker {i} has stopped")));
            }
        }
        self.obs.clear();
        self.rewards.clear();
        self.costs.clear();
        self.dones.clear();
        self.truncated_rows.clear();
        self.final_obs.clear();
        self.episodes.clear();
        self.taken.clear();
        let mut first_err = None;
        let mut offset = 0;
        for (i, w) in self.workers.iter_mut().enumerate() {
            let Ok((ex, r)) = w.rx.recv() else {
                return Err(LearnError::Env(format!(
                    "worker {i} stopped (its environment panicked)"
                )));
            };
            if let Err(e) = r {
                first_err.get_or_insert(LearnError::Env(format!("worker {i}: {e}")));
            }
            self.obs.extend(&ex.out.obs);
            self.rewards.extend_from_slice(&ex.out.rewards);
            self.costs.extend_from_slice(&ex.out.costs);
            self.dones.extend_from_slice(&ex.out.dones);
            self.truncated_rows
                .extend(ex.out.truncated_rows.iter().map(|r| r + offset));
            self.final_obs.extend(&ex.out.final_obs);
            self.episodes.extend_from_slice(&ex.out.episodes);
            self.taken.extend_from_slice(&ex.out.taken);
            offset += w.rows;
            w.buf = Some(ex);
        }
        first_err.map_or(Ok(()), Err)
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        for w in &mut self.workers {
            w.tx.take();
            if let Some(j) = w.join.take() {
                let _ = j.join();
            }
        }
    }
}
