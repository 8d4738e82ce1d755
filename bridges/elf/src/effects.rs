//! Immediate effects and bullets (docs/games.md §3.3 "Attack"; `engine/cmd.cc`, `bullet.cc`,
//! `cmd_specific.cc:CmdMeleeAttack`).
//!
//! Damage is `max(0, att - def)`. A damaged unit that is idle and can attack hits back.
//! Ranged attacks fly as bullets at 0.2 cells per tick and hit within 0.3 of the target.

use crate::game::{
    BULLET_HIT_DIST, BULLET_SPEED, Bullet, BulletState, EventKind, Game, Imm, Order,
};
use crate::units::{NO_UNIT, OrderKind, UnitType};

impl Game {
    pub(crate) fn forward_bullets(&mut self) {
        let mut i = 0;
        let n = self.bullets.len();
        let mut any_done = false;
        while i < n {
            let mut b = self.bullets[i];
            if b.from.is_some_and(|f| self.unit(f).is_none()) {
                b.from = None;
            }
            b.state = match b.state {
                BulletState::Explode1 => BulletState::Explode2,
                BulletState::Explode2 => BulletState::Explode3,
                BulletState::Explode3 | BulletState::Done => BulletState::Done,
                BulletState::Flying => match self.unit(b.target) {
                    None => BulletState::Done,
                    Some(t) => {
                        if b.p.l2_sqr(t.pos) < BULLET_HIT_DIST * BULLET_HIT_DIST {
                            self.imm.push(Imm::Melee {
                                from: b.from,
                                target: b.target,
                                att: b.att,
                            });
                            BulletState::Explode1
                        } else {
                            b.p = b.p + (t.pos - b.p).trunc(BULLET_SPEED);
                            BulletState::Flying
                        }
                    }
                },
            };
            any_done |= b.state == BulletState::Done;
            self.bullets[i] = b;
            i += 1;
        }
        if any_done {
            // ELF removes finished bullets from the highest index down, swapping with the last.
            let mut k = self.bullets.len();
            while k > 0 {
                k -= 1;
                if self.bullets[k].state == BulletState::Done {
                    self.bullets.swap_remove(k);
                }
            }
        }
    }

    pub(crate) fn run_immediate(&mut self) {
        let mut k = 0;
        while k < self.imm.len() {
            let e = self.imm[k];
            k += 1;
            self.apply(e);
        }
        self.imm.clear();
    }

    fn apply(&mut self, e: Imm) {
        let tick = self.tick;
        match e {
            Imm::Move { unit, to } => {
                let Some(from) = self.unit(unit).map(|u| u.pos) else {
                    return;
                };
                if self.map.move_unit(unit, from, to)
                    && let Some(u) = self.unit_mut(unit)
                {
                    u.pos = to;
                    u.cd_last[crate::units::Cd::Move as usize] = tick;
                }
            }
            Imm::Melee { from, target, att } => self.melee(from, target, att),
            Imm::Bullet {
                from,
                target,
                p,
                att,
            } => {
                if self.unit(from).is_some() {
                    self.bullets.push(Bullet {
                        p,
                        from: Some(from),
                        target,
                        att,
                        state: BulletState::Flying,
                    });
                }
            }
            Imm::Create {
                ty,
                p,
                player,
                cost,
                built,
            } => match self.add_unit(ty, p, player) {
                Some(id) => {
                    if let Some(u) = self.unit(id).copied() {
                        self.push_event(EventKind::UnitCreated, &u, 0.0);
                        if built && ty.is_building() {
                            self.push_event(EventKind::BuildingDone, &u, 0.0);
                        }
                    }
                }
                None => self.players[player as usize].resource += cost,
            },
            Imm::Remove(id) => {
                self.finish_order(id);
                if let Some(u) = self.take_unit(id) {
                    if u.ty != UnitType::Resource {
                        self.players[u.player as usize].units_lost += 1;
                    }
                    self.push_event(EventKind::UnitDied, &u, 0.0);
                }
            }
            Imm::Resource {
                unit,
                player,
                delta,
            } => {
                let p = &mut self.players[player as usize];
                p.resource += delta;
                if p.resource < 0 {
                    p.resource -= delta;
                    self.finish_order(unit);
                } else if delta > 0
                    && let Some(u) = self.unit(unit).copied()
                {
                    self.push_event(EventKind::ResourceGathered, &u, delta as f32);
                }
            }
            Imm::CdStart { unit, cd } => {
                if let Some(u) = self.unit_mut(unit) {
                    u.cd_last[cd as usize] = tick;
                }
            }
            Imm::Harvest { resource, amount } => {
                let Some(r) = self.unit_mut(resource) else {
                    return;
                };
                if r.hp <= 0 {
                    return;
                }
                r.hp -= amount;
                if r.hp <= 0 {
                    self.imm.push(Imm::Remove(resource));
                }
            }
        }
    }

    fn melee(
        &mut self,
        from: Option<crate::units::UnitId>,
        target: crate::units::UnitId,
        att: i32,
    ) {
        let Some(t) = self.unit_mut(target) else {
            return;
        };
        if t.hp <= 0 {
            return;
        }
        let damage = (att - t.stats().def).max(0);
        t.hp -= damage;
        let t = *t;
        if damage > 0 {
            self.players[t.player as usize].hp_lost += damage as i64;
            self.push_event(EventKind::Damage, &t, damage as f32);
        }
        if t.hp <= 0 {
            self.imm.push(Imm::Remove(target));
        } else if damage > 0 {
            if let Some(u) = self.unit_mut(target) {
                u.damage_from = from;
            }
            // ELF counter-attacks even when the shooter is unknown (a bullet whose shooter
            // died): that attack on nobody still takes the unit's order slot when it first
            // runs, cancelling any other counter-attack issued this tick, and then ends.
            if t.is_idle() && t.ty.allows(OrderKind::Attack) {
                self.issue(target, Order::Attack(from.unwrap_or(NO_UNIT)));
            }
        }
    }
}
