//! Issuing orders and one game cycle (spec §2 "Actions and timing", "Conflict resolution",
//! "Game end"): `issueSafe` with its reservation checks and conflict strategies, the effects
//! of actions whose time has come, and the win and draw rules.

use crate::actions::{self, DX, DY, PlayerAction, UnitAction};
use crate::state::{Assignment, EngineEvent, GameState, Unit};
use crate::units::ConflictStrategy;

impl GameState {
    fn assignment_for(&self, u: &Unit, a: UnitAction) -> Assignment {
        let t = self.unit_type(u);
        let product = (a.kind == actions::PRODUCE && (a.unit_type as usize) < self.utt.types.len())
            .then(|| self.utt.get(a.unit_type));
        let cell = a
            .target_cell(u.x, u.y)
            .filter(|&(x, y)| self.in_bounds(x, y))
            .map_or(-1, |(x, y)| y * self.width + x);
        Assignment {
            unit: u.id,
            action: a,
            time: self.time,
            cell,
            cost: product.map_or(0, |p| p.cost),
            player: u.player,
            eta: a.eta(t, product),
        }
    }

    /// Whether two reservations can coexist (the engine's `ResourceUsage.consistentWith`).
    fn consistent(&self, old: &Assignment, new: &Assignment) -> bool {
        if new.cell >= 0 && old.cell == new.cell {
            return false;
        }
        if new.cost > 0 && old.player == new.player {
            let p = new.player as usize;
            if old.cost + new.cost > self.resources[p] {
                return false;
            }
        }
        true
    }

    /// Issue a player's orders with the engine's checks (`issueSafe`): an order the unit cannot
    /// execute becomes NONE of the same duration; then reservations are checked against every
    /// action in progress and same-cycle conflicts resolved by the table's strategy. Orders for
    /// missing or busy units are ignored.
    pub fn issue_safe(&mut self, pa: &PlayerAction) {
        for &(id, a) in &pa.orders {
            let Some(u) = self.unit(id).copied() else {
                continue;
            };
            if self.busy(id) {
                continue;
            }
            let mut a = a;
            if !self.can_execute(&u, &a) {
                let t = self.unit_type(&u);
                let product = (a.unit_type as usize) < self.utt.types.len();
                let eta = a.eta(t, product.then(|| self.utt.get(a.unit_type)));
                a = UnitAction::none(eta);
            }
            self.issue(&u, a);
        }
    }

    fn issue(&mut self, u: &Unit, a: UnitAction) {
        let mut new = self.assignment_for(u, a);
        let probe = new;
        for i in 0..self.actions.len() {
            let old = self.actions[i];
            if self.consistent(&old, &probe) {
                continue;
            }
            if old.time == self.time {
                let (cancel_old, cancel_new) = match self.utt.conflicts {
                    ConflictStrategy::CancelBoth => (true, true),
                    ConflictStrategy::Alternating => {
                        let n = self.alternating.is_multiple_of(2);
                        self.alternating += 1;
                        (!n, n)
                    }
                };
                let d = old.eta.min(probe.eta);
                if cancel_old {
                    let o = &mut self.actions[i];
                    o.action = UnitAction::none(d);
                    o.eta = d;
                    o.cell = -1;
                    o.cost = 0;
                }
                if cancel_new {
                    new = Assignment {
                        action: UnitAction::none(d),
                        eta: d,
                        cell: -1,
                        cost: 0,
                        ..new
                    };
                }
            } else {
                new = Assignment {
                    action: UnitAction::none(-1),
                    eta: -1,
                    cell: -1,
                    cost: 0,
                    ..new
                };
            }
        }
        self.actions.push(new);
    }

    /// Give every idle unit of `player` without an order in `pa` a NONE of `duration`
    /// (the engine's `fillWithNones`).
    pub fn fill_with_nones(&self, pa: &mut PlayerAction, player: i32, duration: i32) {
        for u in &self.units {
            if u.player == player && !self.busy(u.id) && !pa.has(u.id) {
                pa.push(u.id, UnitAction::none(duration));
            }
        }
    }

    /// Advance one cycle: every action whose time has come takes effect, in issue order.
    /// Returns whether the game is over.
    pub fn cycle(&mut self) -> bool {
        self.time += 1;
        self.events.clear();
        let mut ready = std::mem::take(&mut self.ready);
        ready.clear();
        let time = self.time;
        let units = &self.units;
        self.actions.retain(|a| {
            if a.eta + a.time <= time {
                if let Some(u) = units.iter().find(|u| u.id == a.unit) {
                    ready.push((*u, a.action));
                }
                false
            } else {
                true
            }
        });
        for (u, a) in &ready {
            self.execute(u, a);
        }
        self.ready = ready;
        self.gameover()
    }

    fn execute(&mut self, u: &Unit, a: &UnitAction) {
        let t = *self.unit_type(u);
        let d = a.param;
        let near = |s: &GameState| {
            if (0..4).contains(&d) {
                s.id_at(u.x + DX[d as usize], u.y + DY[d as usize])
            } else {
                None
            }
        };
        match a.kind {
            actions::MOVE => {
                if !(0..4).contains(&d) {
                    return;
                }
                if let Some(i) = self.unit_index(u.id) {
                    let (x, y) = (u.x + DX[d as usize], u.y + DY[d as usize]);
                    let w = self.width;
                    let old = (u.y * w + u.x) as usize;
                    if self.grid[old] == u.id {
                        self.grid[old] = -1;
                    }
                    self.units[i].x = x;
                    self.units[i].y = y;
                    if self.in_bounds(x, y) {
                        self.grid[(y * w + x) as usize] = u.id;
                    }
                }
            }
            actions::ATTACK => {
                let Some(oi) = self.id_at(a.x, a.y).and_then(|id| self.unit_index(id)) else {
                    return;
                };
                let o = &mut self.units[oi];
                o.hp -= t.damage;
                let (victim, vid, vtype, dead) = (o.player, o.id, o.type_id, o.hp <= 0);
                self.events.push(EngineEvent::Damage {
                    attacker: u.player,
                    victim,
                    amount: t.damage,
                });
                if dead {
                    self.remove_unit(vid);
                    self.events.push(EngineEvent::Died {
                        player: victim,
                        type_id: vtype,
                    });
                }
            }
            actions::HARVEST => {
                let Some(ri) = near(self).and_then(|id| self.unit_index(id)) else {
                    return;
                };
                let is_res = self.utt.get(self.units[ri].type_id).is_resource;
                if is_res && t.can_harvest && u.resources == 0 {
                    self.units[ri].resources -= t.harvest_amount;
                    if self.units[ri].resources <= 0 {
                        let id = self.units[ri].id;
                        self.remove_unit(id);
                    }
                    if let Some(i) = self.unit_index(u.id) {
                        self.units[i].resources = t.harvest_amount;
                    }
                    self.events.push(EngineEvent::Harvested {
                        player: u.player,
                        amount: t.harvest_amount,
                    });
                }
            }
            actions::RETURN => {
                let Some(base) = near(self).and_then(|id| self.unit(id)) else {
                    return;
                };
                if self.utt.get(base.type_id).is_stockpile && u.resources > 0 && u.player >= 0 {
                    self.resources[u.player as usize] += u.resources;
                    self.events.push(EngineEvent::Gathered {
                        player: u.player,
                        amount: u.resources,
                    });
                    if let Some(i) = self.unit_index(u.id) {
                        self.units[i].resources = 0;
                    }
                }
            }
            actions::PRODUCE => {
                if !(0..4).contains(&d) || (a.unit_type as usize) >= self.utt.types.len() {
                    return;
                }
                let p = *self.utt.get(a.unit_type);
                let pl = u.player as usize;
                if u.player >= 0 && self.resources[pl] >= p.cost {
                    let id = self.next_id;
                    self.next_id += 1;
                    self.add_unit(Unit {
                        id,
                        type_id: p.id,
                        player: u.player,
                        x: u.x + DX[d as usize],
                        y: u.y + DY[d as usize],
                        resources: 0,
                        hp: p.hp,
                    });
                    self.resources[pl] -= p.cost;
                    self.events.push(EngineEvent::Created {
                        player: u.player,
                        type_id: p.id,
                    });
                }
            }
            _ => {}
        }
    }

    /// Game over when at most one player still has units (spec §2 "Game end").
    pub fn gameover(&self) -> bool {
        let mut has = [false; 2];
        for u in &self.units {
            if (0..2).contains(&u.player) {
                has[u.player as usize] = true;
            }
        }
        !(has[0] && has[1])
    }

    /// The player that still has units when the other has none, else -1.
    pub fn winner(&self) -> i32 {
        let mut has = [false; 2];
        for u in &self.units {
            if (0..2).contains(&u.player) {
                has[u.player as usize] = true;
            }
        }
        match has {
            [true, false] => 0,
            [false, true] => 1,
            _ => -1,
        }
    }
}
