//! Units coming and going (docs/games.md §1.2): a slot for each new unit, its footprint put on and
//! taken off the map, lava entries noted, death with every reference to the dead slot cleared,
//! and the direct set-up calls tests and custom scenarios use.

use super::Game;
use super::events::GameEvent;
use super::map::TileKind;
use super::units::{NONE, Unit, UnitKind, UnitState};

impl Game {
    /// Take a free unit slot for a new unit of `owner`.
    pub(crate) fn create_unit(&mut self, kind: UnitKind, owner: usize) -> Option<u16> {
        let slot = self.free.pop()?;
        self.next_uid += 1;
        let combat = self.config.combat_interval();
        self.units[slot as usize] = Unit::new(self.next_uid, kind, owner as u8, combat);
        self.live.push(slot);
        let p = &mut self.players[owner];
        p.units.push(slot);
        p.counts[kind.index()] += 1;
        Some(slot)
    }

    /// Put a unit's footprint on the map with its top-left at `tile`.
    pub(crate) fn place(&mut self, slot: u16, tile: u16) {
        let (x, y) = self.terrain.xy(tile);
        let u = &mut self.units[slot as usize];
        u.x = x as i16;
        u.y = y as i16;
        u.placed = true;
        let n = u.size();
        for yy in y..y + n {
            for xx in x..x + n {
                if self.terrain.in_bounds(xx, yy) {
                    let i = self.terrain.idx(xx, yy);
                    self.terrain.occupant[i as usize] = slot;
                }
            }
        }
        self.note_lava_entry(slot);
    }

    /// Take a unit's footprint off the map.
    pub(crate) fn unplace(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        if !u.placed {
            return;
        }
        u.placed = false;
        let (x, y, n) = (u.x as i32, u.y as i32, u.size());
        for yy in y..y + n {
            for xx in x..x + n {
                if self.terrain.in_bounds(xx, yy) {
                    let i = self.terrain.idx(xx, yy) as usize;
                    if self.terrain.occupant[i] == slot {
                        self.terrain.occupant[i] = NONE;
                    }
                }
            }
        }
    }

    /// Count and report a unit whose anchor tile is lava after it arrived there.
    pub(crate) fn note_lava_entry(&mut self, slot: u16) {
        let u = &self.units[slot as usize];
        let anchor = self.terrain.idx(u.x as i32, u.y as i32);
        if self.terrain.kind[anchor as usize] == TileKind::Lava {
            let (owner, kind, x, y) = (u.owner, u.kind, u.x, u.y);
            self.players[owner as usize].stats.lava_touches += 1;
            self.events.push(GameEvent::HazardTouched {
                player: owner,
                kind,
                x,
                y,
            });
        }
    }

    /// Remove a unit from the game and every reference to it (§1.2 death; the original's
    /// `Dead::update`, the update after the one that killed it), then evaluate its player.
    pub(crate) fn kill(&mut self, slot: u16) {
        let u = &self.units[slot as usize];
        let (owner, kind, x, y, supplying) = (u.owner as usize, u.kind, u.x, u.y, u.supplying);
        self.events.push(GameEvent::UnitDied {
            player: owner as u8,
            kind,
            x,
            y,
        });
        self.unplace(slot);
        if let Some(i) = self.live.iter().position(|&s| s == slot) {
            self.live.remove(i);
        }
        let p = &mut self.players[owner];
        if let Some(i) = p.units.iter().position(|&s| s == slot) {
            p.units.remove(i);
        }
        p.counts[kind.index()] -= 1;
        p.stats.units_lost += 1;
        p.food_used -= kind.stats().food_use;
        if supplying {
            p.food -= kind.stats().food_supply;
        }
        for p in &mut self.players {
            if p.selected == slot {
                p.selected = NONE;
            }
        }
        for &other in &self.live {
            let o = &mut self.units[other as usize];
            if o.combat_target == slot {
                o.combat_target = NONE;
            }
            if o.build_entity == slot {
                o.build_entity = NONE;
            }
            if o.built_by == slot {
                o.built_by = NONE;
            }
        }
        self.units[slot as usize].state = UnitState::Dead;
        self.free.push(slot);
        self.evaluate_after_death(owner);
    }

    /// Select the player's first unit if nothing is selected (used by the `seed13` action set,
    /// which has no selection actions).
    pub fn ensure_selection(&mut self, p: usize) {
        let pl = &mut self.players[p];
        if pl.selected == NONE
            && let Some(&first) = pl.units.first()
        {
            pl.selected = first;
        }
    }

    /// Put a unit of `kind` for player `p` directly on the map, complete (tests and custom
    /// scenario setups). Returns its slot, or `None` if the footprint is not free.
    pub fn spawn_unit(&mut self, p: usize, kind: UnitKind, x: i32, y: i32) -> Option<u16> {
        let n = kind.stats().size;
        for yy in y..y + n {
            for xx in x..x + n {
                if !self.terrain.walkable_xy(xx, yy) {
                    return None;
                }
            }
        }
        let slot = self.create_unit(kind, p)?;
        let tile = self.terrain.idx(x, y);
        self.place(slot, tile);
        let s = kind.stats();
        let u = &mut self.units[slot as usize];
        u.state = UnitState::Idle;
        u.supplying = s.food_supply > 0;
        let pl = &mut self.players[p];
        pl.food_used += s.food_use;
        pl.food += s.food_supply;
        Some(slot)
    }

    /// Set the resources left on the harvestable tile (x, y) (tests and custom setups).
    pub fn set_resources(&mut self, x: i32, y: i32, amount: u16) {
        if self.terrain.in_bounds(x, y) {
            let i = self.terrain.idx(x, y) as usize;
            if self.terrain.kind[i].harvestable() {
                self.terrain.resources[i] = amount.max(1);
            }
        }
    }

    /// Override a unit's hit points (tests); clamped to `0..=hp_max`, 0 kills it.
    pub fn set_hp(&mut self, slot: u16, hp: i32) {
        if self.units[slot as usize].state == UnitState::Dead {
            return;
        }
        let max = self.units[slot as usize].hp_max();
        self.units[slot as usize].hp = hp.clamp(0, max);
        if hp <= 0 {
            self.kill(slot);
        }
    }
}
