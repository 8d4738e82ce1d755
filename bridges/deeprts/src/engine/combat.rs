//! Combat (docs/games.md §1.2): chase until in range, hit every `tickModifier` ticks with the HEAD
//! damage formula, and an idle victim retaliates. Lava damage goes through the same
//! [`Game::apply_damage`].

use super::Game;
use super::events::GameEvent;
use super::units::{Goal, NONE, UnitState};

impl Game {
    /// Order `slot` to attack the unit `target`. False if it cannot attack or is not on the map.
    pub(crate) fn order_attack(&mut self, slot: u16, target: u16) -> bool {
        let u = &self.units[slot as usize];
        if !u.placed || !u.stats().can_attack || target == NONE {
            return false;
        }
        self.go_idle(slot);
        let u = &mut self.units[slot as usize];
        u.combat_target = target;
        u.state = UnitState::Combat;
        true
    }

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
            // Walk only the missing distance, then look again (the target may move).
            let (cx, cy) = target.centre();
            let goal = Goal::Near {
                cx: cx as i16,
                cy: cy as i16,
                sub: (target.size() / 2) as i16,
                range: range as i16,
            };
            let steps = (distance - range) as u16;
            if !self.start_walk(slot, goal, Some(UnitState::Combat), steps) {
                self.stop_combat(slot);
            }
            return;
        }
        let dmg = self.roll_damage(slot, t);
        self.units[slot as usize].combat_timer = 0;
        if self.apply_damage(t, dmg, Some(slot)) {
            self.stop_combat(slot);
            return;
        }
        let victim = &self.units[t as usize];
        if victim.state == UnitState::Idle && victim.stats().can_attack {
            self.order_attack(t, slot);
        }
    }

    fn stop_combat(&mut self, slot: u16) {
        let interval = self.config.combat_interval();
        let u = &mut self.units[slot as usize];
        u.combat_target = NONE;
        u.combat_timer = interval;
        self.go_idle(slot);
    }

    /// HEAD damage (§1.2): `base = dmgMin + U(dmgMin, dmgMax)`, `x = max(0, base − 0.12·armor
    /// + pierce)`, `dmg = floor(0.5x + U(0.5x, x))`.
    fn roll_damage(&mut self, slot: u16, target: u16) -> i32 {
        let s = self.units[slot as usize].stats();
        let armor = self.units[target as usize].stats().armor;
        let base = s.damage_min + self.rng.int_inclusive(s.damage_min, s.damage_max);
        let x = (base as f64 - 0.12 * armor as f64 + s.pierce as f64).max(0.0);
        let half = 0.5 * x;
        (half + half + self.rng.unit() * (x - half)).floor() as i32
    }

    /// Take `dmg` hit points from `victim` (an attack when `attacker` is set, lava otherwise).
    /// Returns whether the victim died.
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
            self.kill(victim);
            return true;
        }
        false
    }
}
