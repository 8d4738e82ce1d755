//! [`Versus`]: a two-host-slot [`VecEnv`] seen as a one-slot one, the second slot driven by a
//! host [`Agent`] (random, a scripted bot, a frozen checkpoint). The learner sees only its own
//! rows; the opponent acts on the same observations the env produced, before each step, and
//! is reset with a fresh seed whenever its episode ends. This is how a learner trains or is
//! evaluated against an opponent that the bridge itself does not provide.

use bot_host_policy::{Agent, Batch, FinalRows, Finals, PlanesRef, RowOutcome, VecEnv};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{BridgeError, EnvSpec, rng::mix_seed};

/// Slot 0 of `env` for the learner, slot 1 for `opponent`.
pub struct Versus {
    env: Box<dyn VecEnv + Send>,
    opponent: Box<dyn Agent>,
    spec: EnvSpec,
    envs: usize,
    seed: u64,
    episodes: Vec<u64>,
    planes_u8: Vec<u8>,
    planes_f32: Vec<f32>,
    vector: Vec<f32>,
    mask: Vec<u8>,
    rewards: Vec<f32>,
    costs: Vec<f32>,
    actions: Vec<i32>,
    opponent_rows: Vec<usize>,
    /// The learner's rows among the inner env's final observations.
    finals: FinalRows,
}

impl std::fmt::Debug for Versus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Versus({} x {} vs {})",
            self.spec.name,
            self.envs,
            self.opponent.name()
        )
    }
}

impl Versus {
    /// `env` must have exactly two host slots.
    pub fn new(
        env: Box<dyn VecEnv + Send>,
        opponent: Box<dyn Agent>,
    ) -> Result<Versus, BridgeError> {
        let mut spec = env.spec().clone();
        if spec.host_slots() != 2 {
            return Err(BridgeError::new(format!(
                "versus {}: the env needs 2 host slots, it has {}",
                opponent.name(),
                spec.host_slots()
            )));
        }
        if let Some(p) = spec.host_slot_player(1) {
            spec.players[p].driver = SlotDriver::Bridge(opponent.name().to_owned());
        }
        let envs = env.rows() / 2;
        Ok(Versus {
            actions: vec![0; env.rows() * spec.action.len()],
            opponent_rows: (0..envs).map(|e| 2 * e + 1).collect(),
            episodes: vec![0; envs],
            env,
            opponent,
            spec,
            envs,
            seed: 0,
            planes_u8: Vec::new(),
            planes_f32: Vec::new(),
            vector: Vec::new(),
            mask: Vec::new(),
            rewards: Vec::new(),
            costs: Vec::new(),
            finals: FinalRows::default(),
        })
    }

    /// Copy the learner's rows (even rows of the inner env) out.
    fn gather(&mut self) {
        let b = self.env.batch();
        let (pl, v, m) = (
            self.spec.planes.len(),
            self.spec.vector.len(),
            self.spec.action.mask_len(),
        );
        let evens = |n: usize| (0..self.envs).map(move |e| 2 * e * n..(2 * e + 1) * n);
        self.planes_u8.clear();
        self.planes_f32.clear();
        self.vector.clear();
        self.mask.clear();
        for r in evens(pl) {
            match b.planes {
                PlanesRef::U8(p) => self.planes_u8.extend_from_slice(&p[r]),
                PlanesRef::F32(p) => self.planes_f32.extend_from_slice(&p[r]),
            }
        }
        evens(v).for_each(|r| self.vector.extend_from_slice(&b.vector[r]));
        evens(m).for_each(|r| self.mask.extend_from_slice(&b.mask[r]));
        let (rw, c) = (self.env.rewards(), self.env.costs());
        self.rewards.clear();
        self.rewards.extend((0..self.envs).map(|e| rw[2 * e]));
        self.costs.clear();
        self.costs.extend((0..self.envs).map(|e| c[2 * e]));
        self.finals.clear();
        if let Some(f) = self.env.finals() {
            for (k, &r) in f.rows.iter().enumerate() {
                if r % 2 == 0 {
                    self.finals.push_row(&f.batch, k, r / 2);
                }
            }
        }
    }
}

impl VecEnv for Versus {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn rows(&self) -> usize {
        self.envs
    }

    fn reset(&mut self, seed: u64) -> Result<(), BridgeError> {
        self.env.reset(seed)?;
        self.seed = seed;
        for e in 0..self.envs {
            self.episodes[e] = 0;
            self.opponent
                .reset(2 * e + 1, mix_seed(seed ^ mix_seed(e as u64)));
        }
        self.gather();
        Ok(())
    }

    fn step(&mut self, actions: &[i32]) -> Result<(), BridgeError> {
        let a = self.spec.action.len();
        self.opponent
            .act(&self.env.batch(), &self.opponent_rows, &mut self.actions);
        for e in 0..self.envs {
            self.actions[2 * e * a..(2 * e + 1) * a].copy_from_slice(&actions[e * a..(e + 1) * a]);
        }
        self.env.step(&self.actions)?;
        for e in 0..self.envs {
            let (t, u) = self.env.done(2 * e + 1);
            if t || u {
                self.episodes[e] += 1;
                let s = mix_seed(self.seed ^ mix_seed(e as u64) ^ self.episodes[e]);
                self.opponent.reset(2 * e + 1, s);
            }
        }
        self.gather();
        Ok(())
    }

    fn batch(&self) -> Batch<'_> {
        let planes = if self.spec.planes.dtype == bot_host_sdk::Dtype::F32 {
            PlanesRef::F32(&self.planes_f32)
        } else {
            PlanesRef::U8(&self.planes_u8)
        };
        Batch {
            spec: &self.spec,
            planes,
            vector: &self.vector,
            mask: &self.mask,
        }
    }

    fn rewards(&self) -> &[f32] {
        &self.rewards
    }

    fn costs(&self) -> &[f32] {
        &self.costs
    }

    fn done(&self, row: usize) -> (bool, bool) {
        self.env.done(2 * row)
    }

    fn outcome(&self, row: usize) -> RowOutcome {
        self.env.outcome(2 * row)
    }

    fn finals(&self) -> Option<Finals<'_>> {
        self.finals.get(&self.spec)
    }
}
