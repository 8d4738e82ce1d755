//! One Mini-RTS game: units, players, the command queues and the tick (docs/games.md §3.3).
//!
//! Each tick runs, in ELF's order: bullets move, durative orders run (they only *queue*
//! immediate effects), immediate effects apply (first in, first out), fog of war is
//! recomputed, and the winner is checked. Decisions (bots or the host's actions) happen
//! before a tick, through [`Game::issue`].
//!
//! Durative orders run most recently issued first (ELF's command ordering): a new order for
//! a unit registers when it first runs and cancels the unit's previous one. An order issued by
//! an effect (a counter-attack) keeps the tick of its issue, so it runs first in the next tick,
//! ahead of that tick's decisions, which can then replace it (`engine/cmd.h:CmdBase::operator<`,
//! `engine/cmd_receiver.cc:ExecuteDurativeCmds`).

pub use crate::commands::{Bullet, BulletState, EventKind, GameEvent, Order};
pub(crate) use crate::commands::{DurCmd, Imm};
use crate::fog::{self, PlayerFog};
use crate::geom::PointF;
use crate::map::GameMap;
use crate::pathing::{PathCache, PathScratch};
use crate::units::{CurrentOrder, Unit, UnitId, UnitType, make_unit_id, raw_id};

pub const NUM_PLAYERS: usize = 2;
/// Bullet speed in cells per tick (`CmdEmitBullet(..., 0.2)`).
pub const BULLET_SPEED: f32 = 0.2;
/// A bullet hits when closer than this to its target (`kDistBullet`).
pub const BULLET_HIT_DIST: f32 = 0.3;
const STALL_WINDOW: usize = 30;
const EVENT_CAPACITY: usize = 4096;

/// Rule switches of one game (set from bridge options).
#[derive(Debug, Clone, PartialEq)]
pub struct Rules {
    /// Ticks after which the game is cut without a winner (ELF default 30 000).
    pub max_tick: i32,
    /// Compatibility: ELF truncates the squared distance to an integer before the attack-range
    /// test, so melee units hit from up to sqrt(2). Off by default (range is what the stats say).
    pub int_range_check: bool,
    /// Players know everything (ELF's `PV_KNOW_ALL`, which every ELF player has): attacks on
    /// targets in the fog go on. When false, an attack on a target outside the fog is dropped.
    pub know_all: bool,
    /// End the game (no winner) when at least this many moves failed in the last 30 ticks and
    /// one failed this tick (ELF's `CheckGameSmooth`, 250). 0 disables it.
    pub stall_limit: f32,
}

impl Default for Rules {
    fn default() -> Self {
        Rules {
            max_tick: 30_000,
            int_range_check: false,
            know_all: true,
            stall_limit: 250.0,
        }
    }
}

/// How the game stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Running,
    /// The only player with a base.
    Won(u8),
    /// Cut at `max_tick`.
    Timeout,
    /// Ended by too many failed moves (ELF's game error).
    Stalled,
}

#[derive(Debug, Clone)]
pub struct PlayerState {
    pub resource: i32,
    pub fog: PlayerFog,
    pub(crate) paths: PathCache,
    /// Cumulative losses (for the safety cost): units (not resources) and hit points.
    pub units_lost: u32,
    pub hp_lost: i64,
}

#[derive(Debug, Clone)]
pub struct Game {
    pub rules: Rules,
    pub tick: i32,
    pub map: GameMap,
    pub(crate) units: Vec<Unit>,
    index: Vec<u16>,
    next_raw: u32,
    pub players: [PlayerState; NUM_PLAYERS],
    pub bullets: Vec<Bullet>,
    pub(crate) cmds: Vec<DurCmd>,
    next_seq: u32,
    pub(crate) imm: Vec<Imm>,
    pub(crate) scratch: PathScratch,
    failed: [f32; STALL_WINDOW],
    pub outcome: Outcome,
    pub events: Vec<GameEvent>,
    pub events_dropped: u64,
    pub failed_moves: u64,
}

const NO_INDEX: u16 = u16::MAX;

impl Game {
    /// An empty `width x height` game.
    pub fn new(width: i32, height: i32, rules: Rules) -> Self {
        let map = GameMap::new(width, height);
        let cells = map.cells();
        let player = || PlayerState {
            resource: 0,
            fog: PlayerFog::new(cells),
            paths: PathCache::default(),
            units_lost: 0,
            hp_lost: 0,
        };
        Game {
            rules,
            tick: 0,
            map,
            units: Vec::with_capacity(256),
            index: Vec::with_capacity(1024),
            next_raw: 0,
            players: [player(), player()],
            bullets: Vec::with_capacity(256),
            cmds: Vec::with_capacity(256),
            next_seq: 0,
            imm: Vec::with_capacity(512),
            scratch: PathScratch::default(),
            failed: [0.0; STALL_WINDOW],
            outcome: Outcome::Running,
            events: Vec::with_capacity(EVENT_CAPACITY),
            events_dropped: 0,
            failed_moves: 0,
        }
    }

    /// Back to an empty map at tick 0, keeping every allocation.
    pub fn clear(&mut self) {
        self.tick = 0;
        self.map.clear();
        self.units.clear();
        self.index.clear();
        self.next_raw = 0;
        for p in &mut self.players {
            p.resource = 0;
            p.fog.clear();
            p.paths.clear();
            p.units_lost = 0;
            p.hp_lost = 0;
        }
        self.bullets.clear();
        self.cmds.clear();
        self.next_seq = 0;
        self.imm.clear();
        self.failed = [0.0; STALL_WINDOW];
        self.outcome = Outcome::Running;
        self.events.clear();
        self.events_dropped = 0;
        self.failed_moves = 0;
    }

    pub fn is_over(&self) -> bool {
        self.outcome != Outcome::Running
    }

    /// All units, ordered by id (player 0's first, each player's in creation order).
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    pub fn unit(&self, id: UnitId) -> Option<&Unit> {
        let i = *self.index.get(raw_id(id) as usize)?;
        let u = self.units.get(i as usize)?;
        (i != NO_INDEX && u.id == id).then_some(u)
    }

    pub(crate) fn unit_mut(&mut self, id: UnitId) -> Option<&mut Unit> {
        let i = *self.index.get(raw_id(id) as usize)?;
        if i == NO_INDEX {
            return None;
        }
        self.units.get_mut(i as usize).filter(|u| u.id == id)
    }

    fn reindex_from(&mut self, from: usize) {
        for (i, u) in self.units.iter().enumerate().skip(from) {
            self.index[raw_id(u.id) as usize] = i as u16;
        }
    }

    /// Place a unit if the spot is free (`GameEnv::AddUnit`); returns its id.
    pub fn add_unit(&mut self, ty: UnitType, p: PointF, player: u8) -> Option<UnitId> {
        if player as usize >= NUM_PLAYERS || !self.map.can_pass(p, None) {
            return None;
        }
        if self.units.len() >= (NO_INDEX - 1) as usize {
            return None;
        }
        let id = make_unit_id(self.next_raw, player);
        self.next_raw += 1;
        self.index.push(NO_INDEX);
        let pos = self.units.partition_point(|u| u.id < id);
        self.units
            .insert(pos, Unit::new(id, ty, player, p, self.tick));
        self.reindex_from(pos);
        self.map.add_unit(id, p);
        Some(id)
    }

    fn remove_unit(&mut self, id: UnitId) -> Option<Unit> {
        let i = *self.index.get(raw_id(id) as usize)?;
        if i == NO_INDEX || self.units.get(i as usize).map(|u| u.id) != Some(id) {
            return None;
        }
        let u = self.units.remove(i as usize);
        self.index[raw_id(id) as usize] = NO_INDEX;
        self.reindex_from(i as usize);
        self.map.remove_unit(id, u.pos);
        Some(u)
    }

    pub(crate) fn push_event(&mut self, kind: EventKind, u: &Unit, value: f32) {
        if self.events.len() < EVENT_CAPACITY {
            let c = u.pos.to_coord();
            self.events.push(GameEvent {
                kind,
                player: u.player,
                unit: u.ty,
                x: c.x,
                y: c.y,
                value,
            });
        } else {
            self.events_dropped += 1;
        }
    }

    /// Give `unit` a durative order from now on (ELF's `SendCmd` of a durative command).
    pub fn issue(&mut self, unit: UnitId, order: Order) {
        let seq = self.next_seq;
        self.next_seq = self.next_seq.wrapping_add(1);
        let tick = self.tick;
        // ELF's queue order (`CmdBase::operator<`): earliest `_tick` first, then the most
        // recent start, then the lowest command id.
        let at = self
            .cmds
            .partition_point(|c| c.run_tick < tick || (c.run_tick == tick && c.start_tick >= tick));
        self.cmds.insert(
            at,
            DurCmd {
                seq,
                start_tick: tick,
                run_tick: tick,
                unit,
                order,
                state: 0,
                started: false,
                done: false,
            },
        );
    }

    /// Mark the order registered for `unit` done and unregister it (`FinishDurativeCmd`).
    pub(crate) fn finish_order(&mut self, unit: UnitId) {
        let Some(seq) = self.unit(unit).and_then(|u| u.order).map(|o| o.seq) else {
            return;
        };
        if let Some(c) = self.cmds.iter_mut().find(|c| c.seq == seq) {
            c.done = true;
        }
        if let Some(u) = self.unit_mut(unit) {
            u.order = None;
        }
    }

    fn register(&mut self, c: &DurCmd) {
        self.finish_order(c.unit);
        let (target, build) = match c.order {
            Order::Attack(t) => (Some(t), None),
            Order::Build { ty, .. } => (None, Some(ty)),
            _ => (None, None),
        };
        if let Some(u) = self.unit_mut(c.unit) {
            u.order = Some(CurrentOrder {
                seq: c.seq,
                kind: c.order.kind(),
                target,
                build,
            });
        }
    }

    /// Whether `player` sees `u` now (`Player::FilterWithFOW`).
    pub fn sees(&self, player: u8, u: &Unit) -> bool {
        let c = u.pos.to_coord();
        self.map.is_in(c) && self.players[player as usize].fog.visible[self.map.loc(c)]
    }

    /// Advance one tick. Decisions for this tick must have been issued already.
    pub fn run_tick(&mut self) {
        if self.is_over() {
            return;
        }
        self.forward_bullets();
        self.run_durative();
        self.run_immediate();
        fog::compute(self);
        self.check_end();
    }

    fn run_durative(&mut self) {
        let tick = self.tick;
        // Orders issued by last tick's effects run first (their `_tick` is older); once every
        // order has run, all wait for the next tick and rank by start tick alone again.
        let resort = self.cmds.first().is_some_and(|c| c.run_tick < tick);
        let mut i = 0;
        while i < self.cmds.len() {
            let mut c = self.cmds[i];
            let own_tick = c.run_tick;
            c.run_tick = tick + 1;
            if !c.done {
                if self.unit(c.unit).is_none() {
                    c.done = true;
                } else {
                    if !c.started {
                        c.started = true;
                        self.register(&c);
                    }
                    self.run_order(&mut c, own_tick);
                    if c.done
                        && self.unit(c.unit).and_then(|u| u.order).map(|o| o.seq) == Some(c.seq)
                        && let Some(u) = self.unit_mut(c.unit)
                    {
                        u.order = None;
                    }
                }
                self.cmds[i] = c;
            }
            i += 1;
        }
        self.cmds.retain(|c| !c.done);
        if resort {
            self.cmds
                .sort_unstable_by_key(|c| (std::cmp::Reverse(c.start_tick), c.seq));
        }
    }

    fn check_end(&mut self) {
        let slot = self.tick as usize % STALL_WINDOW;
        let failed_now = self.failed[slot];
        let window = (self.tick as usize).min(STALL_WINDOW);
        let mut stalled = false;
        if self.rules.stall_limit > 0.0 && failed_now >= 1.0 {
            let sum: f32 = (0..window)
                .map(|i| self.failed[(self.tick as usize + STALL_WINDOW - i) % STALL_WINDOW])
                .sum();
            stalled = sum >= self.rules.stall_limit;
        }
        let winner = self.last_base_owner();
        // ELF ends after the tick numbered `max_tick` (`RTSState::PostAct`: `t >= _max_tick`
        // before the tick counter moves on), so a game plays ticks 0..=max_tick.
        let played = self.tick;
        self.tick += 1;
        self.failed[self.tick as usize % STALL_WINDOW] = 0.0;
        self.outcome = match winner {
            Some(p) => Outcome::Won(p),
            None if stalled => Outcome::Stalled,
            None if played >= self.rules.max_tick => Outcome::Timeout,
            None => Outcome::Running,
        };
    }

    /// ELF's `RecordFailedMove(tick, 1.0)`: counted at the running order's own tick.
    pub(crate) fn record_failed_move(&mut self, tick: i32) {
        self.failed[tick.max(0) as usize % STALL_WINDOW] += 1.0;
        self.failed_moves += 1;
    }

    /// The only player that owns a base, if exactly one does (`GameEnv::CheckBase`).
    pub fn last_base_owner(&self) -> Option<u8> {
        let mut owner = None;
        for u in self.units.iter().filter(|u| u.ty == UnitType::Base) {
            match owner {
                None => owner = Some(u.player),
                Some(p) if p != u.player => return None,
                _ => {}
            }
        }
        owner
    }

    pub(crate) fn take_unit(&mut self, id: UnitId) -> Option<Unit> {
        self.remove_unit(id)
    }
}
