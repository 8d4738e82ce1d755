//! Gold and what it buys: income, unit purchases and the spawn queue, tower building
//! (docs/games.md 2.1 and 2.2; `Player.update`, `Player.spawn`, `Player.build`).

use super::combat::Tower;
use super::events::{EventKind, GameEvent};
use super::game::{Game, QUEUE_CAP};
use super::rules::{TOWER_COUNT, UNIT_COUNT};
use super::units::Unit;

/// What a unit purchase did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purchase {
    /// Paid and placed on a free row of the spawn column.
    Placed,
    /// Paid and queued: the spawn column had no free row.
    Queued,
    /// Not affordable (or the queue is full): nothing happened.
    Refused,
}

impl Game {
    /// Income: every `income_period` ticks the player earns its income.
    pub(crate) fn pay_income(&mut self, p: usize) {
        let pl = &mut self.players[p];
        pl.income_counter -= 1;
        if pl.income_counter == 0 {
            pl.gold += pl.income;
            pl.income_counter = self.cfg.rules.income_period;
            let e = GameEvent::new(EventKind::IncomePaid, p).value(pl.income as f32);
            self.events.push(e);
        }
    }

    /// Whether player `p` can pay for unit type `kind` now.
    pub fn can_buy_unit(&self, p: usize, kind: usize) -> bool {
        let pl = &self.players[p];
        kind < UNIT_COUNT
            && pl.queue.len() < QUEUE_CAP
            && self
                .cfg
                .rules
                .affords(pl.gold, self.cfg.rules.units[kind].cost)
    }

    /// Buy unit type `kind` for player `p`: pay, raise income by 20 % of the cost, and place it
    /// on a random free row of the spawn column, or queue it when there is none.
    pub fn buy_unit(&mut self, p: usize, kind: usize) -> Purchase {
        if !self.can_buy_unit(p, kind) {
            return Purchase::Refused;
        }
        let r = &self.cfg.rules;
        let cost = r.units[kind].cost;
        let pl = &mut self.players[p];
        pl.gold -= cost;
        pl.income += cost * r.income_ratio_pct / 100;
        // Fixed rule: units already waiting go first.
        if !r.compat.queue_bug && !pl.queue.is_empty() {
            pl.queue.push_back(kind as u8);
            return Purchase::Queued;
        }
        if self.place_unit(p, kind) {
            Purchase::Placed
        } else {
            self.players[p].queue.push_back(kind as u8);
            Purchase::Queued
        }
    }

    /// One spawn-queue entry per tick. Fixed: the oldest waits for a free row, already paid.
    /// `compat_queue_bug`: the newest is bought again (charged again, dropped if unaffordable).
    pub(crate) fn process_queue(&mut self, p: usize) {
        if self.cfg.rules.compat.queue_bug {
            if let Some(kind) = self.players[p].queue.pop_back() {
                self.buy_unit(p, kind as usize);
            }
        } else if let Some(&kind) = self.players[p].queue.front()
            && self.place_unit(p, kind as usize)
        {
            self.players[p].queue.pop_front();
        }
    }

    /// Put a new unit of `kind` on a uniformly drawn free row of `p`'s spawn column.
    fn place_unit(&mut self, p: usize, kind: usize) -> bool {
        let Some(y) = self.pick_spawn_row(p) else {
            return false;
        };
        let x = self.spawn_x(p);
        self.spawn_unit_at(p, kind, x, y)
    }

    /// Put a unit of type `kind` for player `p` at `(x, y)` without paying for it (scenario
    /// set-ups and tests); false if the type or the cell does not exist.
    pub fn spawn_unit_at(&mut self, p: usize, kind: usize, x: i32, y: i32) -> bool {
        if kind >= UNIT_COUNT || !(0..self.w).contains(&x) || !(0..self.h).contains(&y) {
            return false;
        }
        let ut = &self.cfg.rules.units[kind];
        let u = Unit {
            kind: kind as u8,
            x: x as i16,
            y: y as i16,
            hp: ut.hp,
            move_counter: ut.move_period,
            despawn: false,
        };
        if self.cfg.rules.compat.spawn_grid {
            let c = self.cell(x, y);
            self.unit_grid[c] = 1;
        }
        let pl = &mut self.players[p];
        pl.units.push(u);
        pl.units_sent += 1;
        let e = GameEvent::new(EventKind::UnitCreated, p)
            .unit(kind)
            .at(x, y);
        self.events.push(e);
        true
    }

    /// A free row of `p`'s spawn column, drawn uniformly (`np.random.choice`), or `None`.
    fn pick_spawn_row(&mut self, p: usize) -> Option<i32> {
        let x = self.spawn_x(p);
        let mut taken = [0u64; 2];
        if self.cfg.rules.compat.spawn_grid {
            for y in 0..self.h {
                if self.unit_grid[self.cell(x, y)] != 0 {
                    taken[(y / 64) as usize] |= 1 << (y % 64);
                }
            }
        } else {
            for pl in &self.players {
                for u in pl.live_units().filter(|u| u.x as i32 == x) {
                    taken[(u.y / 64) as usize] |= 1 << (u.y % 64);
                }
            }
        }
        let taken_count = (taken[0].count_ones() + taken[1].count_ones()) as i32;
        let free = self.h - taken_count;
        if free <= 0 {
            return None;
        }
        let mut k = self.rng.below(free as u32) as i32;
        for y in 0..self.h {
            if taken[(y / 64) as usize] & (1 << (y % 64)) == 0 {
                if k == 0 {
                    return Some(y);
                }
                k -= 1;
            }
        }
        None
    }

    /// Whether player `p` may build tower type `kind` at `(x, y)` now: not on a goal column,
    /// not on a tower, affordable, and on its own side unless `build_anywhere`.
    pub fn can_build(&self, p: usize, kind: usize, x: i32, y: i32) -> bool {
        let r = &self.cfg.rules;
        kind < TOWER_COUNT
            && x > 0
            && x < self.w - 1
            && (0..self.h).contains(&y)
            && self.tower_grid[self.cell(x, y)] == 0
            && (r.build_anywhere || self.rel_x(p, x) < self.mid.0)
            && r.affords(self.players[p].gold, r.towers[kind].cost)
    }

    /// Build tower type `kind` for player `p` at `(x, y)`; false (and nothing changes) if the
    /// rules refuse it. The shop index ignores tower levels, as the original's actions do.
    pub fn build_tower(&mut self, p: usize, kind: usize, x: i32, y: i32) -> bool {
        if !self.can_build(p, kind, x, y) {
            return false;
        }
        let r = &self.cfg.rules;
        let tt = &r.towers[kind];
        let enemy_territory = self.rel_x(p, x) >= self.mid.0;
        let pl = &mut self.players[p];
        pl.gold -= tt.cost;
        if r.tower_income {
            pl.income += tt.cost * r.income_ratio_pct / 100;
        }
        pl.towers.push(Tower {
            kind: kind as u8,
            x: x as i16,
            y: y as i16,
            reload: tt.reload_period,
            hp_centi: tt.hp_centi,
            enemy_territory,
        });
        let c = self.cell(x, y);
        self.tower_grid[c] = (1 + p * TOWER_COUNT + kind) as u8;
        let e = GameEvent::new(EventKind::TowerBuilt, p).unit(kind).at(x, y);
        self.events.push(e);
        true
    }
}
