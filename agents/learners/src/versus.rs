//! [`Versus`]: a two-host-slot [`VecEnv`] seen as a one-slot one, the second slot driven by a
//! host [`Agent`] (random, a scripted bot, a frozen checkpoint). The learner sees only its own
//! rows; the opponent acts on the same observations the env produced, before each step, and
//! is reseeded from each episode's seed whenever one starts. This is how a learner trains or
//! is evaluated against an opponent that the bridge itself does not provide. It is a wrapper
//! on the one episode loop: the inner env plans, books and reports the episodes; `Versus`
//! only renumbers the learner's rows (inner row `2e` is row `e`).

use bot_host_policy::{
    Agent, Batch, EpisodeRow, Episodes, FinalRows, Finals, PlanesRef, RowOutcome, Start, VecEnv,
};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{BridgeError, EnvSpec, rng::mix_seed};

/// Slot 0 of `env` for the learner, slot 1 for `opponent`.
pub struct Versus {
    env: Box<dyn VecEnv + Send>,
    opponent: Box<dyn Agent>,
    spec: EnvSpec,
    envs: usize,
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
    /// The inner env's reports, restricted to the learner's rows and renumbered.
    live_rows: Vec<usize>,
    taken: Vec<i32>,
    finished: Vec<EpisodeRow>,
    started: Vec<Start>,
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
            opponent_rows: Vec::with_capacity(envs),
            env,
            opponent,
            spec,
            envs,
            planes_u8: Vec::new(),
            planes_f32: Vec::new(),
            vector: Vec::new(),
            mask: Vec::new(),
            rewards: Vec::new(),
            costs: Vec::new(),
            finals: FinalRows::default(),
            live_rows: Vec::with_capacity(envs),
            taken: Vec::new(),
            finished: Vec::new(),
            started: Vec::new(),
        })
    }

    /// Reseed the opponent on the rows that began an episode, and note the rows still live.
    fn turn_over(&mut self) {
        for s in self.env.started() {
            if s.row % 2 == 1 {
                self.opponent.reset(s.row, mix_seed(s.seed ^ 1));
            }
        }
        self.opponent_rows.clear();
        self.opponent_rows
            .extend(self.env.live_rows().iter().filter(|&&r| r % 2 == 1));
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
        self.taken.clear();
        for e in 0..self.envs {
            self.taken.extend_from_slice(self.env.taken(2 * e));
        }
        self.live_rows.clear();
        self.live_rows.extend(
            self.env
                .live_rows()
                .iter()
                .filter(|&&r| r % 2 == 0)
                .map(|r| r / 2),
        );
        self.finished.clear();
        self.finished.extend(
            self.env
                .finished()
                .iter()
                .filter(|r| r.row % 2 == 0)
                .map(|r| EpisodeRow {
                    row: r.row / 2,
                    ..r.clone()
                }),
        );
        self.started.clear();
        self.started.extend(
            self.env
                .started()
                .iter()
                .filter(|s| s.row % 2 == 0)
                .map(|s| Start {
                    row: s.row / 2,
                    ..*s
                }),
        );
    }
}

impl VecEnv for Versus {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn rows(&self) -> usize {
        self.envs
    }

    fn start(&mut self, plan: Episodes) -> Result<(), BridgeError> {
        self.env.start(plan)?;
        self.turn_over();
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
        self.turn_over();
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

    fn live_rows(&self) -> &[usize] {
        &self.live_rows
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

    fn taken(&self, row: usize) -> &[i32] {
        let a = self.spec.action.len();
        &self.taken[row * a..(row + 1) * a]
    }

    fn finished(&self) -> &[EpisodeRow] {
        &self.finished
    }

    fn started(&self) -> &[Start] {
        &self.started
    }

    fn finals(&self) -> Option<Finals<'_>> {
        self.finals.get(&self.spec)
    }
}
