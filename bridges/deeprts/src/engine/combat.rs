//! Combat (docs/games.md §1.2): chase until in range, hit every `tickModifier` ticks with the HEAD
//! damage formula, and an idle victim retaliates. Lava damage goes through the same
//! `Game::apply_damage`.

use super::Game;
use super::events::GameEvent;
use super::units::{NONE, UnitState};

impl Game {
    /// Order `slot` to attack the unit `target` (the original's `Unit::attack`). False if it
    /// cannot attack or is not on the map.
    pub(crate) fn order_attack(&mut self, slot: u16, target: u16) -> bool {
        let u = &self.units[slot as usize];
        if !u.placed || !u.stats().can_attack || target == NONE {
            return false;
        }
        self.new_order(slot);
        self.attack(slot, target);
        true
    }

    fn attack(&mut self, slot: u16, target: u16) {
        self.units[slot as usize].combat_target = target;
        self.enter(slot, UnitState::Combat);
    }

    /// `state/Combat.cpp`: every `tickModifier` ticks, chase a target out of range (walk the
    /// missing steps toward it, then look again) or hit it; an idle victim strikes back.
    pub(crate) fn update_combat(&mut self, slot: u16) {
        let interval = self.config.combat_interval();
        let u = &mut self.units[slot as usize];
        u.combat_timer = (u.combat_timer + 1).min(interval);
        if u.combat_timer < interval {
            return;
        }
        let t = u.combat_target;
        if t == NONE || !self.units[t as usize].placed {
            self.stop_combat(slot);
            return;
        }
        let (u, target) = (&self.units[slot as usize], &self.units[t as usize]);
        let distance = u.distance_to_unit(target);
        let range = u.stats().range;
        if distance > range {
            let goal = self.terrain.idx(target.x as i32, target.y as i32);
            self.units[slot as usize].steps_left = (distance - range) as u16;
            self.order_walk(slot, goal);
            self.enqueue(slot, UnitState::Combat);
            return;
        }
        let dmg = self.roll_damage(slot, t);
        self.apply_damage(t, dmg, Some(slot));
        self.units[slot as usize].combat_timer = 0;
        let victim = &self.units[t as usize];
        if matches!(victim.state, UnitState::Dead | UnitState::Despawned) {
            self.stop_combat(slot);
            return;
        }
        if victim.state == UnitState::Idle && victim.stats().can_attack && victim.placed {
            self.attack(t, slot);
        }
    }

    fn stop_combat(&mut self, slot: u16) {
        let interval = self.config.combat_interval();
        let u = &mut self.units[slot as usize];
        u.combat_target = NONE;
        u.combat_timer = interval;
        self.pop_state(slot);
    }

    /// HEAD damage (§1.2): `base = dmgMin + U(dmgMin, dmgMax)`, `x = max(0, base − 0.12·armor
    /// + pierce)`, `dmg = floor(0.5x + U(0.5x, x))`.
    fn roll_damage(&mut self, slot: u16, target: u16) -> i32 {
        let s = self.units[slot as usize].stats();
        let armor = self.units[target as usize].stats().armor;
        let roll = match &mut self.peer_rolls {
            Some(r) => r.int_inclusive(s.damage_min, s.damage_max),
            None => self.rng.int_inclusive(s.damage_min, s.damage_max),
        };
        let base = s.damage_min + roll;
        let x = (base as f64 - 0.12 * armor as f64 + s.pierce as f64).max(0.0);
        let half = 0.5 * x;
        let u = match &mut self.peer_rolls {
            Some(r) => r.unit(),
            None => self.rng.unit(),
        };
        // Summed as the original does: mini + (mini + u·(x − mini)).
        (half + (half + u * (x - half))).floor() as i32
    }

    /// Take `dmg` hit points from `victim` (an attack when `attacker` is set, lava otherwise).
    /// At 0 hp it turns Dead: it stays on its tile until its own next update removes it, as in
    /// the original. Returns whether it is dead.
    pub(crate) fn apply_damage(&mut self, victim: u16, dmg: i32, attacker: Option<u16>) -> bool {
        let v = &mut self.units[victim as usize];
        v.hp = (v.hp - dmg).max(0);
        let (owner, hp, vx, vy) = (v.owner as usize, v.hp, v.x, v.y);
        if let Some(a) = attacker {
            let a = &self.units[a as usize];
            let (ap, ak) = (a.owner, a.kind);
            self.players[ap as usize].stats.damage_done += dmg as i64;
            self.players[owner].stats.damage_taken += dmg as i64;
            self.events.push(GameEvent::Damage {
                player: ap,
                kind: ak,
                x: vx,
                y: vy,
                amount: dmg,
            });
        }
        self.players[owner].stats.hp_lost += dmg as i64;
        if hp == 0 {
            self.enter(victim, UnitState::Dead);
            return true;
        }
        false
    }
}

/// The damage rolls of the lockstep peer (`bridges/deeprts/peer/`): the original draws them
/// from an unseeded generator, so the peer's stub of it draws from this SplitMix64 stream, and
/// a game told to [`Game::use_peer_rolls`] draws the same numbers the same way.
#[derive(Debug, Clone)]
pub struct PeerRolls(u64);

impl PeerRolls {
    pub fn new(seed: u64) -> PeerRolls {
        PeerRolls(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// `lo + next() % (hi − lo + 1)`.
    fn int_inclusive(&mut self, lo: i32, hi: i32) -> i32 {
        let n = (hi - lo + 1).max(1) as u64;
        lo + (self.next_u64() % n) as i32
    }

    /// `(next() >> 11) · 2⁻⁵³`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }
}

impl Game {
    /// Draw combat damage from the lockstep peer's stream from now on (`None`: the game's own
    /// seeded generator again). For comparing with the original only; a reset keeps it.
    pub fn use_peer_rolls(&mut self, seed: Option<u64>) {
        self.peer_rolls = seed.map(PeerRolls::new);
    }
}
