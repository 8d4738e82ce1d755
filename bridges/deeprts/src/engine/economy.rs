//! Economy (docs/games.md §1.1, §1.2): harvesting and delivering, building structures, training
//! units, food.

use super::Game;
use super::events::GameEvent;
use super::units::{CARRY_CAPACITY, NONE, UnitKind, UnitState};

/// Harvest phases: walk to the resource, gather, carry home.
const GO: u8 = 0;
const GATHER: u8 = 1;
const RETURN: u8 = 2;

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
        // The limit only switches the check on; the food itself is not capped (`Unit::build`).
        if limit > 0 && p.food_used + s.food_use > p.food {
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

    /// Build or train entry `idx` of the unit's build list (`Unit::build`). The cost is paid
    /// and the food of a trained unit reserved at order time. A Peasant building a structure
    /// goes inside it (its selection is cleared); a structure's new unit waits for its time and
    /// appears on the first free tile found from the structure's centre at order time.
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
            let (cx, cy) = self.units[slot as usize].centre();
            anchor = self.terrain.idx(cx, cy);
            let spawn = self.bfs_walkable(anchor).unwrap_or(NONE);
            let n = &mut self.units[new as usize];
            n.state = UnitState::Spawning;
            n.spawn_duration = duration;
            n.spawn_tile = spawn;
            n.built_by = slot;
            self.players[owner].food_used += s.food_use;
        } else {
            let u = &self.units[slot as usize];
            anchor = self.terrain.idx(u.x as i32, u.y as i32);
            let food_use = u.stats().food_use;
            self.end_state_for_despawn(slot);
            self.unplace(slot);
            for p in &mut self.players {
                if p.selected == slot {
                    p.selected = NONE;
                }
            }
            if self.config.compat_builder_frees_food {
                self.players[owner].food_used -= food_use;
            }
            self.place(new, tile);
            let n = &mut self.units[new as usize];
            n.state = UnitState::Spawning;
            n.spawn_duration = duration;
            n.spawn_tile = tile;
            if self.config.compat_food_at_order {
                n.supplying = true;
                self.players[owner].food += s.food_supply;
            }
        }
        let b = &mut self.units[slot as usize];
        b.state = UnitState::Building;
        b.build_entity = new;
        b.build_duration = duration;
        b.build_anchor = anchor;
        let p = &mut self.players[owner];
        if !ignore_cost || self.config.compat_instant_town_hall_paid {
            p.gold -= s.gold;
            p.lumber -= s.lumber;
            p.stone -= s.stone;
        }
        p.stats.units_created += 1;
        if self.config.select_created_units {
            p.selected = new;
        }
        let (x, y) = self.terrain.xy(if tile == NONE { anchor } else { tile });
        self.events.push(GameEvent::UnitCreated {
            player: owner as u8,
            kind,
            x: x as i16,
            y: y as i16,
        });
        true
    }

    /// The builder despawns (the original's `despawn`, whose state change ends the Idle state:
    /// nothing to end).
    fn end_state_for_despawn(&mut self, slot: u16) {
        self.units[slot as usize].state = UnitState::Despawned;
    }

    /// The builder's side of a construction or a training order (`state/Building.cpp`): once
    /// the new unit's time is up, a Peasant comes out on the first free tile found from the
    /// structure's top-left corner.
    pub(crate) fn update_building(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        u.build_timer += 1;
        let entity = u.build_entity;
        if u.build_timer < u.build_duration {
            return;
        }
        let (placed, mobile, anchor) = (u.placed, u.stats().mobile, u.build_anchor);
        if !placed && mobile {
            let from = if entity != NONE && self.units[entity as usize].placed {
                let e = &self.units[entity as usize];
                self.terrain.idx(e.x as i32, e.y as i32)
            } else {
                anchor
            };
            let Some(tile) = self.bfs_walkable(from) else {
                return;
            };
            self.place(slot, tile);
            if self.config.compat_builder_frees_food {
                let u = &self.units[slot as usize];
                let (owner, food) = (u.owner as usize, u.stats().food_use);
                self.players[owner].food_used += food;
            }
        }
        self.pop_state(slot);
    }

    /// A structure under construction or a unit in training (`state/Spawning.cpp`): after
    /// its time, and one tick more, it is complete; a trained unit whose tile was taken
    /// meanwhile appears on the first free tile from its trainer's centre.
    pub(crate) fn update_spawning(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        if u.spawn_timer < u.spawn_duration {
            u.spawn_timer += 1;
            return;
        }
        if u.placed {
            let supplied = u.supplying;
            u.supplying = true;
            let (owner, kind, x, y) = (u.owner, u.kind, u.x, u.y);
            self.pop_state(slot);
            if !supplied {
                self.players[owner as usize].food += kind.stats().food_supply;
            }
            self.events.push(GameEvent::BuildingDone {
                player: owner,
                kind,
                x,
                y,
            });
            return;
        }
        let (mut tile, built_by) = (u.spawn_tile, u.built_by);
        if tile == NONE || self.terrain.occupant[tile as usize] != NONE {
            let from = if built_by != NONE && self.units[built_by as usize].placed {
                let (cx, cy) = self.units[built_by as usize].centre();
                self.terrain.idx(cx, cy)
            } else if tile != NONE {
                tile
            } else {
                return;
            };
            match self.bfs_walkable(from) {
                Some(t) => {
                    tile = t;
                    self.units[slot as usize].spawn_tile = t;
                }
                None => return,
            }
        }
        self.pop_state(slot);
        self.place(slot, tile);
    }

    /// Order `slot` to harvest the resource tile `tile` (`Unit::harvest`).
    pub(crate) fn order_harvest(&mut self, slot: u16, tile: u16) -> bool {
        let u = &self.units[slot as usize];
        if !u.placed || !u.stats().can_harvest || !self.terrain.harvestable(tile) {
            return false;
        }
        self.new_order(slot);
        self.units[slot as usize].harvest_target = tile;
        self.enter(slot, UnitState::Harvesting);
        true
    }

    /// §1.2 Harvest, as `state/Harvesting.cpp` runs it: walk next to the resource; wait
    /// `0.5·tm` ticks and one more per gathered unit; with 10 carried walk to the nearest own
    /// Town Hall and deliver; go on if `harvest_forever`. A depleted tile turns into grass and
    /// the worker moves on to the first harvestable tile found from it.
    pub(crate) fn update_harvesting(&mut self, slot: u16) {
        match self.units[slot as usize].harvest_phase {
            GO => self.harvest_go(slot),
            GATHER => self.harvest_gather(slot),
            _ => self.harvest_return(slot),
        }
    }

    /// `int(hypot)` from the unit's tile to `tile`.
    fn tile_distance(&self, slot: u16, tile: u16) -> i32 {
        let u = &self.units[slot as usize];
        let (tx, ty) = self.terrain.xy(tile);
        super::units::distance_to(u.x as i32, u.y as i32, tx, ty)
    }

    fn harvest_go(&mut self, slot: u16) {
        let mut target = self.units[slot as usize].harvest_target;
        if !self.config.compat_harvest_unchecked && !self.terrain.harvestable(target) {
            match self.bfs_harvestable(target) {
                Some(t) => target = t,
                None => return self.enter(slot, UnitState::Idle),
            }
            self.units[slot as usize].harvest_target = target;
        }
        if self.tile_distance(slot, target) > 1 {
            let Some(walk_to) = self.bfs_walkable(target) else {
                return self.enter(slot, UnitState::Idle);
            };
            let (wx, wy) = self.terrain.xy(walk_to);
            let (tx, ty) = self.terrain.xy(target);
            if super::units::distance_to(wx, wy, tx, ty) > 1 {
                match self.bfs_harvestable(walk_to) {
                    Some(t) => self.units[slot as usize].harvest_target = t,
                    None => return self.enter(slot, UnitState::Idle),
                }
            }
            if !self.config.compat_stale_walk_steps {
                self.units[slot as usize].steps_left = 0;
            }
            self.order_walk(slot, walk_to);
            self.enqueue(slot, UnitState::Harvesting);
        }
        self.units[slot as usize].harvest_phase = GATHER;
    }

    fn harvest_gather(&mut self, slot: u16) {
        let interval = self.config.harvest_interval();
        let u = &mut self.units[slot as usize];
        if u.harvest_timer < interval {
            u.harvest_timer += 1;
            return;
        }
        if u.carried() >= CARRY_CAPACITY {
            u.harvest_phase = RETURN;
            return;
        }
        let target = u.harvest_target;
        if !self.config.compat_harvest_unchecked
            && (!self.terrain.harvestable(target) || self.tile_distance(slot, target) > 1)
        {
            // Depleted by another worker, or a blocked walk left this one away from it.
            let u = &mut self.units[slot as usize];
            u.harvest_phase = GO;
            u.harvest_timer = 0;
            return;
        }
        let r = self.terrain.yields[target as usize] as usize;
        let amount = self.config.yield_modifier;
        let u = &mut self.units[slot as usize];
        u.carry[r] += amount;
        let (owner, ux, uy) = (u.owner, u.x, u.y);
        let left = self.terrain.resources[target as usize] as i32 - 1;
        self.terrain.resources[target as usize] = left.max(0) as u16;
        self.players[owner as usize].stats.gathered[r] += 1;
        self.events.push(GameEvent::ResourceGathered {
            player: owner,
            resource: r as u8,
            x: ux,
            y: uy,
            amount,
        });
        if left <= 0 {
            self.terrain
                .set_kind(target as usize, super::map::TileKind::Grass);
            match self.bfs_harvestable(target) {
                Some(t) => self.units[slot as usize].harvest_target = t,
                None => return self.enter(slot, UnitState::Idle),
            }
        }
        self.units[slot as usize].harvest_timer = 0;
    }

    fn harvest_return(&mut self, slot: u16) {
        let Some(hall) = self.nearest_town_hall(slot) else {
            return self.pop_state(slot);
        };
        let (u, h) = (&self.units[slot as usize], &self.units[hall as usize]);
        if u.distance_to_unit(h) > 1 {
            let goal = self.terrain.idx(h.x as i32, h.y as i32);
            if !self.config.compat_stale_walk_steps {
                self.units[slot as usize].steps_left = 0;
            }
            self.order_walk(slot, goal);
            self.enqueue(slot, UnitState::Harvesting);
            return;
        }
        let (owner, carry) = (u.owner as usize, u.carry);
        let p = &mut self.players[owner];
        p.gold += carry[0];
        p.lumber += carry[1];
        p.stone += carry[2];
        self.units[slot as usize].carry = [0; 3];
        if self.config.harvest_forever {
            self.enter(slot, UnitState::Harvesting);
        } else {
            self.pop_state(slot);
        }
    }

    /// The closest own Town Hall on the map, under construction included (by distance to its
    /// top-left tile; the first in creation order on a tie, as the original).
    fn nearest_town_hall(&self, slot: u16) -> Option<u16> {
        let u = &self.units[slot as usize];
        let mut best: Option<(i32, u16)> = None;
        for &s in &self.players[u.owner as usize].units {
            let h = &self.units[s as usize];
            if h.kind != UnitKind::TownHall || !h.placed {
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
