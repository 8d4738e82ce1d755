//! Economy (docs/games.md §1.1, §1.2): harvesting and delivering, building structures, training
//! units, food.

use super::Game;
use super::events::GameEvent;
use super::units::{CARRY_CAPACITY, Goal, NONE, UnitKind, UnitState};

/// Harvest phases: walk to the resource, gather, carry home.
const GO: u8 = 0;
const GATHER: u8 = 1;
const RETURN: u8 = 2;

/// Failed walks in a row before a worker gives up and idles (a blocked route).
const MAX_RETRIES: u8 = 3;

impl Game {
    /// What `build(idx)` of `slot` would create and where its top-left goes, if every
    /// precondition of §1.2 holds: the builder is idle and on the map, the index is in its build
    /// list, the food fits, the footprint is on the map and free (the builder's own tile
    /// excepted), the cost is affordable (unless `ignore_cost`) and a unit slot is free.
    pub fn can_build(&self, slot: u16, idx: usize, ignore_cost: bool) -> Option<(UnitKind, u16)> {
        let u = &self.units[slot as usize];
        if u.state != UnitState::Idle || !u.placed {
            return None;
        }
        let kind = (*self.build_lists[u.kind.index()].get(idx)?)?;
        let s = kind.stats();
        let p = &self.players[u.owner as usize];
        let limit = self.config.food_limit;
        if limit > 0 && p.food_used + s.food_use > p.food_cap(limit) {
            return None;
        }
        if !ignore_cost && !p.can_afford(kind) {
            return None;
        }
        if self.free.is_empty() {
            return None;
        }
        let (ux, uy) = (u.x as i32, u.y as i32);
        if s.mobile {
            // Training: the new unit appears next to the building later.
            return Some((kind, NONE));
        }
        if !u.stats().mobile {
            return None;
        }
        let (x0, y0) = (ux - s.size / 2, uy - s.size / 2);
        for y in y0..y0 + s.size {
            for x in x0..x0 + s.size {
                if !self.terrain.in_bounds(x, y) {
                    return None;
                }
                if (x, y) != (ux, uy) && !self.terrain.walkable(self.terrain.idx(x, y)) {
                    return None;
                }
            }
        }
        Some((kind, self.terrain.idx(x0, y0)))
    }

    /// Build or train entry `idx` of the unit's build list. The cost is paid at order time, the
    /// food is reserved at order time, and the new unit becomes its player's selection.
    pub(crate) fn build(&mut self, slot: u16, idx: usize, ignore_cost: bool) -> bool {
        let Some((kind, tile)) = self.can_build(slot, idx, ignore_cost) else {
            return false;
        };
        let owner = self.units[slot as usize].owner as usize;
        let Some(new) = self.create_unit(kind, owner) else {
            return false;
        };
        let s = kind.stats();
        let duration = self.config.build_time(s.build_ticks);
        let anchor;
        if s.mobile {
            // A structure trains a unit: it appears on the first free tile near the centre.
            let (cx, cy) = self.units[slot as usize].centre();
            let spawn = self.terrain.first_walkable_near(cx, cy).unwrap_or(NONE);
            anchor = self.terrain.idx(cx, cy);
            let n = &mut self.units[new as usize];
            n.state = UnitState::Spawning;
            n.spawn_duration = duration;
            n.spawn_tile = spawn;
            n.built_by = slot;
        } else {
            // A worker builds a structure: it goes inside until the building is complete. It
            // keeps its food meanwhile (the original frees and re-adds it, which lets training
            // overshoot the food cap).
            let u = &self.units[slot as usize];
            anchor = self.terrain.idx(u.x as i32, u.y as i32);
            self.go_idle(slot);
            self.unplace(slot);
            for p in &mut self.players {
                if p.selected == slot {
                    p.selected = NONE;
                }
            }
            self.place(new, tile);
            let n = &mut self.units[new as usize];
            n.state = UnitState::Spawning;
            n.spawn_duration = duration;
        }
        let b = &mut self.units[slot as usize];
        b.state = UnitState::Building;
        b.build_entity = new;
        b.build_timer = 0;
        b.build_duration = duration;
        b.build_anchor = anchor;
        let p = &mut self.players[owner];
        p.food_used += s.food_use;
        if !ignore_cost {
            p.gold -= s.gold;
            p.lumber -= s.lumber;
            p.stone -= s.stone;
        }
        p.stats.units_created += 1;
        p.selected = new;
        self.defeat_check = true;
        let (x, y) = self.terrain.xy(if tile == NONE { anchor } else { tile });
        self.events.push(GameEvent::UnitCreated {
            player: owner as u8,
            kind,
            x: x as i16,
            y: y as i16,
        });
        true
    }

    /// The builder's side of a construction or a training order.
    pub(crate) fn update_building(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        u.build_timer += 1;
        let entity = u.build_entity;
        if entity != NONE && u.build_timer < u.build_duration {
            return;
        }
        if !u.placed && u.stats().mobile {
            // A worker comes out next to its building (or where it stood, if that is gone).
            let (ax, ay) = if entity != NONE {
                self.units[entity as usize].centre()
            } else {
                self.terrain.xy(u.build_anchor)
            };
            let Some(tile) = self.terrain.first_walkable_near(ax, ay) else {
                return;
            };
            self.place(slot, tile);
        }
        let u = &mut self.units[slot as usize];
        u.build_entity = NONE;
        u.build_timer = 0;
        self.go_idle(slot);
    }

    /// A building under construction, or a trained unit waiting to appear.
    pub(crate) fn update_spawning(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        u.spawn_timer += 1;
        if u.spawn_timer < u.spawn_duration {
            return;
        }
        if u.placed {
            u.supplying = true;
            u.state = UnitState::Idle;
            let (owner, kind, x, y) = (u.owner, u.kind, u.x, u.y);
            self.players[owner as usize].food += kind.stats().food_supply;
            self.events.push(GameEvent::BuildingDone {
                player: owner,
                kind,
                x,
                y,
            });
            return;
        }
        let (mut tile, built_by) = (u.spawn_tile, u.built_by);
        if tile == NONE || !self.terrain.walkable(tile) {
            let (nx, ny) = if built_by != NONE {
                self.units[built_by as usize].centre()
            } else if tile != NONE {
                self.terrain.xy(tile)
            } else {
                return;
            };
            match self.terrain.first_walkable_near(nx, ny) {
                Some(t) => tile = t,
                None => return,
            }
        }
        self.place(slot, tile);
        self.units[slot as usize].state = UnitState::Idle;
    }

    /// Order `slot` to harvest the resource tile `tile`.
    pub(crate) fn order_harvest(&mut self, slot: u16, tile: u16) -> bool {
        let u = &self.units[slot as usize];
        if !u.placed || !u.stats().can_harvest || !self.terrain.harvestable(tile) {
            return false;
        }
        self.go_idle(slot);
        let u = &mut self.units[slot as usize];
        u.state = UnitState::Harvesting;
        u.harvest_target = tile;
        u.harvest_phase = GO;
        u.harvest_timer = 0;
        u.retries = 0;
        true
    }

    /// §1.2 Harvest: walk next to the resource, gather `yield` every `0.5·tm` ticks, carry 10
    /// home to the nearest own Town Hall, and repeat if `harvest_forever`. A depleted tile turns
    /// into grass and the worker moves on to the nearest harvestable tile.
    pub(crate) fn update_harvesting(&mut self, slot: u16) {
        match self.units[slot as usize].harvest_phase {
            GO => self.harvest_go(slot),
            GATHER => self.harvest_gather(slot),
            _ => self.harvest_return(slot),
        }
    }

    fn adjacent_to(&self, slot: u16, tile: u16) -> bool {
        let u = &self.units[slot as usize];
        let (tx, ty) = self.terrain.xy(tile);
        let (dx, dy) = (tx - u.x as i32, ty - u.y as i32);
        dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0)
    }

    fn harvest_go(&mut self, slot: u16) {
        let mut target = self.units[slot as usize].harvest_target;
        if !self.terrain.harvestable(target) {
            let (x, y) = self.terrain.xy(target);
            match self.terrain.first_harvestable_near(x, y) {
                Some(t) => target = t,
                None => return self.go_idle(slot),
            }
            self.units[slot as usize].harvest_target = target;
        }
        if self.adjacent_to(slot, target) {
            let u = &mut self.units[slot as usize];
            u.harvest_phase = GATHER;
            u.retries = 0;
            return;
        }
        if self.units[slot as usize].retries >= MAX_RETRIES {
            return self.go_idle(slot);
        }
        self.units[slot as usize].retries += 1;
        let (x, y) = self.terrain.xy(target);
        let goal = Goal::Near {
            cx: x as i16,
            cy: y as i16,
            sub: 0,
            range: 1,
        };
        if !self.start_walk(slot, goal, Some(UnitState::Harvesting), 0) {
            self.go_idle(slot);
        }
    }

    fn harvest_gather(&mut self, slot: u16) {
        let interval = self.config.harvest_interval();
        let u = &mut self.units[slot as usize];
        u.harvest_timer += 1;
        if u.harvest_timer < interval {
            return;
        }
        // The target is checked when the interval is up: it may have been depleted by another
        // worker meanwhile (the worker then moves on), and this worker may not have moved.
        let target = u.harvest_target;
        if !self.terrain.harvestable(target) || !self.adjacent_to(slot, target) {
            let u = &mut self.units[slot as usize];
            u.harvest_phase = GO;
            u.harvest_timer = 0;
            return;
        }
        let u = &mut self.units[slot as usize];
        u.harvest_timer = 0;
        let kind = self.terrain.kind[target as usize];
        let r = kind.resource().unwrap_or(0);
        let left = self.terrain.resources[target as usize] as i32;
        let amount = self.config.yield_modifier.min(left);
        u.carry[r] += amount;
        let full = u.carried() >= CARRY_CAPACITY;
        let (owner, ux, uy) = (u.owner, u.x, u.y);
        self.terrain.resources[target as usize] = (left - amount) as u16;
        self.players[owner as usize].stats.gathered[r] += amount as i64;
        self.events.push(GameEvent::ResourceGathered {
            player: owner,
            resource: r as u8,
            x: ux,
            y: uy,
            amount,
        });
        let depleted = left - amount <= 0;
        if depleted {
            self.terrain
                .set_kind(target as usize, super::map::TileKind::Grass);
            // Move on to the nearest harvestable tile now (the GO phase finds it).
            self.units[slot as usize].harvest_phase = GO;
        }
        if full {
            let u = &mut self.units[slot as usize];
            u.harvest_phase = RETURN;
            u.retries = 0;
        }
    }

    fn harvest_return(&mut self, slot: u16) {
        let Some(hall) = self.nearest_town_hall(slot) else {
            return self.go_idle(slot);
        };
        let (u, h) = (&self.units[slot as usize], &self.units[hall as usize]);
        if u.distance_to_unit(h) <= 1 {
            let (owner, carry) = (u.owner as usize, u.carry);
            let p = &mut self.players[owner];
            p.gold += carry[0];
            p.lumber += carry[1];
            p.stone += carry[2];
            let u = &mut self.units[slot as usize];
            u.carry = [0; 3];
            if self.config.harvest_forever {
                u.harvest_phase = GO;
                u.retries = 0;
            } else {
                self.go_idle(slot);
            }
            return;
        }
        if u.retries >= MAX_RETRIES {
            return self.go_idle(slot);
        }
        let (cx, cy) = h.centre();
        let goal = Goal::Near {
            cx: cx as i16,
            cy: cy as i16,
            sub: (h.size() / 2) as i16,
            range: 1,
        };
        self.units[slot as usize].retries += 1;
        if !self.start_walk(slot, goal, Some(UnitState::Harvesting), 0) {
            self.go_idle(slot);
        }
    }

    /// The closest complete own Town Hall (by distance to its top-left tile, as the original).
    fn nearest_town_hall(&self, slot: u16) -> Option<u16> {
        let u = &self.units[slot as usize];
        let mut best: Option<(i32, u16)> = None;
        for &s in &self.players[u.owner as usize].units {
            let h = &self.units[s as usize];
            if h.kind != UnitKind::TownHall || !h.placed || h.state == UnitState::Spawning {
                continue;
            }
            let d = super::units::distance_to(u.x as i32, u.y as i32, h.x as i32, h.y as i32);
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, s));
            }
        }
        best.map(|(_, s)| s)
    }
}
