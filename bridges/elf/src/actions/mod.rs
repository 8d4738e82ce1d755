//! The nine global actions and the rule actor that carries them out (docs/games.md §3.4;
//! `engine/rule_actor.*`, `game_MC/mc_rule_actor.cc:ActByState`).
//!
//! A decision gathers what the player knows ([`Preload`]), turns a set of switched-on
//! actions into at most one order per unit, and sends the orders its units accept. Every
//! decision also sends idle workers to gather; with the player's resource field gone, every
//! unit attacks the enemy base instead.
//!
//! ELF's rule actor partly cheats: it lists every enemy unit and knows where the enemy base
//! is, even in the fog; only its "in range" list respects the fog. `cheat = false` limits it
//! to what the player sees (and the enemy base once seen; before that, the point mirror of
//! its own base, where generated maps put the enemy).

use crate::game::{Game, Order};
use crate::geom::PointF;
use crate::units::{NUM_UNIT_TYPES, OrderKind, Unit, UnitId, UnitType};

mod places;

pub use places::find_empty_place_nearby;

pub const NUM_ACTIONS: usize = 9;
pub const IDLE: usize = 0;
pub const BUILD_WORKER: usize = 1;
pub const BUILD_BARRACKS: usize = 2;
pub const BUILD_MELEE: usize = 3;
pub const BUILD_RANGE: usize = 4;
pub const ATTACK: usize = 5;
pub const ATTACK_IN_RANGE: usize = 6;
pub const HIT_AND_RUN: usize = 7;
pub const DEFEND: usize = 8;

/// ELF's `AIState` names, in order.
pub const ACTION_NAMES: [&str; NUM_ACTIONS] = [
    "idle",
    "build_worker",
    "build_barracks",
    "build_melee",
    "build_range",
    "attack",
    "attack_in_range",
    "hit_and_run",
    "defend",
];

/// Switched-on actions of one decision (the bots switch on several at once).
pub type ActionSet = [bool; NUM_ACTIONS];

pub fn single(action: usize) -> ActionSet {
    let mut s = [false; NUM_ACTIONS];
    if action < NUM_ACTIONS {
        s[action] = true;
    }
    s
}

const ENEMY_AT_RESOURCE_SQR: f32 = 6.0;
const ENEMY_AT_BASE_SQR: f32 = 4.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Readiness {
    /// No own base (or, cheating, no enemy base): nothing to do.
    NoBase,
    /// The own resource field is gone: all-in attack.
    NoResource,
    Ok,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EnemyBase {
    Seen(UnitId),
    /// Known from memory only, or guessed (no-cheat mode): units walk there.
    Remembered(PointF),
}

/// What a player knows at a decision. Unit lists hold indices into `Game::units()`.
#[derive(Debug, Clone, Default)]
pub struct Preload {
    pub player: u8,
    pub my: [Vec<u16>; NUM_UNIT_TYPES],
    pub enemy: [Vec<u16>; NUM_UNIT_TYPES],
    pub in_range: Vec<u16>,
    pub all_my: Vec<u16>,
    pub attacking_economy: Vec<UnitId>,
    pub under_construction: [i32; NUM_UNIT_TYPES],
    /// Running copy of the player's resource (affordability).
    pub resource: i32,
    pub base: Option<u16>,
    pub base_loc: PointF,
    pub resource_id: Option<UnitId>,
    pub resource_loc: PointF,
    pub enemy_base: Option<EnemyBase>,
    pub readiness: Option<Readiness>,
}

impl Preload {
    pub fn affordable(&self, ty: UnitType) -> bool {
        self.resource >= ty.stats().cost
    }

    fn build_if_affordable(&mut self, ty: UnitType) -> bool {
        let ok = self.affordable(ty);
        if ok {
            self.resource -= ty.stats().cost;
        }
        ok
    }

    pub fn count(&self, ty: UnitType) -> usize {
        self.my[ty.index()].len()
    }

    pub fn enemy_count(&self, ty: UnitType) -> usize {
        self.enemy[ty.index()].len()
    }

    pub fn enemy_base_known(&self) -> bool {
        self.enemy_base.is_some()
    }
}

/// The rule actor with its reusable buffers.
#[derive(Debug, Clone, Default)]
pub struct RuleActor {
    pub pre: Preload,
    assigned: Vec<(UnitId, Order)>,
    baseline: Vec<(UnitId, Order)>,
    dist: Vec<i32>,
    current: Vec<usize>,
    next: Vec<usize>,
}

pub(crate) fn closest(units: &[Unit], list: &[u16], p: PointF, limit: f32) -> Option<u16> {
    let mut best = limit;
    let mut out = None;
    for &i in list {
        let d = units[i as usize].pos.l2_sqr(p);
        if best > d {
            best = d;
            out = Some(i);
        }
    }
    out
}

impl RuleActor {
    /// Collect what `player` knows (`Preload::GatherInfo`).
    pub fn gather_info(&mut self, game: &Game, player: u8, cheat: bool) {
        let p = &mut self.pre;
        p.player = player;
        for v in p.my.iter_mut().chain(p.enemy.iter_mut()) {
            v.clear();
        }
        p.in_range.clear();
        p.all_my.clear();
        p.attacking_economy.clear();
        p.under_construction = [0; NUM_UNIT_TYPES];
        p.resource = game.players[player as usize].resource;
        p.base = None;
        p.resource_id = None;
        p.enemy_base = None;
        for (i, u) in game.units().iter().enumerate() {
            let i = i as u16;
            if u.player == player {
                p.my[u.ty.index()].push(i);
                if let Some(o) = u.order
                    && o.kind == OrderKind::Build
                    && let Some(b) = o.build
                {
                    p.under_construction[b.index()] += 1;
                }
                p.all_my.push(i);
                if matches!(u.ty, UnitType::Worker | UnitType::Base)
                    && let Some(src) = u.damage_from
                    && game.unit(src).is_some()
                    && !p.attacking_economy.contains(&src)
                {
                    p.attacking_economy.push(src);
                }
            } else {
                let seen = game.sees(player, u);
                if cheat || seen {
                    p.enemy[u.ty.index()].push(i);
                }
                if seen && u.ty != UnitType::Resource {
                    p.in_range.push(i);
                }
            }
        }
        let units = game.units();
        if let Some(&b) = p.enemy[UnitType::Base.index()].first() {
            p.enemy_base = Some(EnemyBase::Seen(units[b as usize].id));
        } else if !cheat && let Some(b) = game.players[player as usize].fog.enemy_base {
            p.enemy_base = Some(EnemyBase::Remembered(b.pos));
        }
        let my_base = p.my[UnitType::Base.index()].first().copied();
        if !cheat
            && p.enemy_base.is_none()
            && let Some(b) = my_base
        {
            // Never seen: head for the point mirror of the own base, where generated maps put
            // the enemy's corner (a bot-host addition; ELF's actor always knows the base).
            let q = units[b as usize].pos;
            let (w, h) = (game.map.width as f32, game.map.height as f32);
            p.enemy_base = Some(EnemyBase::Remembered(PointF::new(
                w - 1.0 - q.x,
                h - 1.0 - q.y,
            )));
        }
        if my_base.is_none() || (cheat && p.enemy_base.is_none()) {
            p.readiness = Some(Readiness::NoBase);
            return;
        }
        p.base = my_base;
        p.base_loc = my_base.map_or(PointF::default(), |b| units[b as usize].pos);
        match p.my[UnitType::Resource.index()].first() {
            None => p.readiness = Some(Readiness::NoResource),
            Some(&r) => {
                p.resource_id = Some(units[r as usize].id);
                p.resource_loc = units[r as usize].pos;
                p.readiness = Some(Readiness::Ok);
            }
        }
    }

    fn attack_base_order(&self) -> Option<Order> {
        match self.pre.enemy_base? {
            EnemyBase::Seen(id) => Some(Order::Attack(id)),
            EnemyBase::Remembered(p) => Some(Order::Move(p)),
        }
    }

    /// `store_cmd`: assign unless it repeats the unit's current attack on the same target.
    pub(crate) fn store(&mut self, u: &Unit, order: Order) {
        if let (Some(cur), Order::Attack(t)) = (u.order, order)
            && cur.kind == OrderKind::Attack
            && cur.target == Some(t)
        {
            return;
        }
        match self.assigned.binary_search_by_key(&u.id, |a| a.0) {
            Ok(i) => self.assigned[i].1 = order,
            Err(i) => self.assigned.insert(i, (u.id, order)),
        }
    }

    /// `batch_store_cmds`: idle units, or (pre-emptive) units doing something of another kind.
    pub(crate) fn batch(&mut self, units: &[Unit], list: ListRef, order: Order, preemptive: bool) {
        for k in 0..self.list(list).len() {
            let u = &units[self.list(list)[k] as usize];
            let take = match u.order {
                None => true,
                Some(cur) => preemptive && cur.kind != order.kind(),
            };
            if take {
                self.store(u, order);
            }
        }
    }

    fn list(&self, l: ListRef) -> &[u16] {
        match l {
            ListRef::My(t) => &self.pre.my[t.index()],
            ListRef::AllMy => &self.pre.all_my,
        }
    }

    /// The all-in when the resource field is gone (`RuleActor::GatherInfo`).
    fn all_in(&mut self, game: &Game) {
        if let Some(o) = self.attack_base_order() {
            self.batch(game.units(), ListRef::AllMy, o, true);
        }
    }

    /// Turn `state` into orders (`MCRuleActor::ActByState`); fills the assigned list.
    fn act_by_state(&mut self, game: &Game, state: &ActionSet) {
        let units = game.units();
        if state[BUILD_WORKER]
            && let Some(b) = self.pre.base
            && units[b as usize].is_idle()
            && self.pre.build_if_affordable(UnitType::Worker)
        {
            self.store(
                &units[b as usize],
                Order::Build {
                    ty: UnitType::Worker,
                    at: None,
                },
            );
        }
        let (Some(b), Some(r)) = (self.pre.base, self.pre.resource_id) else {
            return;
        };
        let gather = Order::Gather {
            base: units[b as usize].id,
            resource: r,
        };
        for k in 0..self.pre.my[UnitType::Worker.index()].len() {
            let u = &units[self.pre.my[UnitType::Worker.index()][k] as usize];
            if u.is_idle() {
                self.store(u, gather);
            }
        }
        if state[BUILD_BARRACKS] && self.pre.affordable(UnitType::Barracks) {
            let w = self.pre.my[UnitType::Worker.index()]
                .iter()
                .map(|&i| &units[i as usize])
                .find(|u| u.order_kind() == Some(OrderKind::Gather));
            if let Some(w) = w
                && let Some(p) = find_empty_place_nearby(game, self.pre.base_loc)
            {
                self.store(
                    w,
                    Order::Build {
                        ty: UnitType::Barracks,
                        at: Some(p),
                    },
                );
                self.pre.resource -= UnitType::Barracks.stats().cost;
            }
        }
        for (action, ty) in [
            (BUILD_MELEE, UnitType::Melee),
            (BUILD_RANGE, UnitType::Range),
        ] {
            if state[action] && self.pre.affordable(ty) {
                let idle = self.pre.my[UnitType::Barracks.index()]
                    .iter()
                    .map(|&i| &units[i as usize])
                    .find(|u| u.is_idle());
                if let Some(barracks) = idle {
                    self.store(barracks, Order::Build { ty, at: None });
                    self.pre.resource -= ty.stats().cost;
                }
            }
        }
        if state[ATTACK]
            && let Some(o) = self.attack_base_order()
        {
            self.batch(units, ListRef::My(UnitType::Melee), o, false);
            self.batch(units, ListRef::My(UnitType::Range), o, false);
        }
        if state[HIT_AND_RUN] {
            self.hit_and_run_all(game);
        }
        if state[ATTACK_IN_RANGE]
            && let Some(&t) = self.pre.in_range.first()
        {
            let o = Order::Attack(units[t as usize].id);
            self.batch(units, ListRef::My(UnitType::Melee), o, false);
            self.batch(units, ListRef::My(UnitType::Range), o, false);
        }
        if state[DEFEND] {
            let targets = [
                closest(
                    units,
                    &self.pre.in_range,
                    self.pre.resource_loc,
                    ENEMY_AT_RESOURCE_SQR,
                )
                .map(|i| units[i as usize].id),
                closest(
                    units,
                    &self.pre.in_range,
                    self.pre.base_loc,
                    ENEMY_AT_BASE_SQR,
                )
                .map(|i| units[i as usize].id),
                self.pre.attacking_economy.first().copied(),
            ];
            for t in targets.into_iter().flatten() {
                self.batch(units, ListRef::AllMy, Order::Attack(t), true);
            }
        }
    }

    /// Keep the orders the units accept (`AI::actual_send_cmds`' filter).
    fn filter(&mut self, game: &Game) {
        let player = self.pre.player;
        self.assigned.retain(|(id, o)| {
            game.unit(*id)
                .is_some_and(|u| u.player == player && u.ty.allows(o.kind()))
        });
    }

    /// Work out the orders of one decision, without sending them.
    pub fn plan(&mut self, game: &Game, state: &ActionSet) -> &[(UnitId, Order)] {
        self.assigned.clear();
        match self.pre.readiness {
            Some(Readiness::Ok) => {
                let saved = self.pre.resource;
                self.act_by_state(game, state);
                self.pre.resource = saved;
            }
            Some(Readiness::NoResource) => self.all_in(game),
            _ => {}
        }
        self.filter(game);
        &self.assigned
    }

    /// Send the orders last planned.
    pub fn send(&mut self, game: &mut Game) {
        for &(id, o) in &self.assigned {
            game.issue(id, o);
        }
    }

    /// Which of the nine actions would change anything now (the "effective" mask).
    pub fn effective_mask(&mut self, game: &Game, mask: &mut [u8]) {
        self.plan(game, &single(IDLE));
        std::mem::swap(&mut self.assigned, &mut self.baseline);
        mask[IDLE] = 1;
        for (a, m) in mask.iter_mut().enumerate().take(NUM_ACTIONS).skip(1) {
            self.plan(game, &single(a));
            *m = u8::from(self.assigned != self.baseline);
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum ListRef {
    My(UnitType),
    AllMy,
}
