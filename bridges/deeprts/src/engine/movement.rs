//! Walking (docs/games.md §1.2): a unit leaves its tile every `tickModifier × walk modifier` ticks
//! (the modifier of the tile being left), along a shortest 8-connected path. A blocked next
//! tile ends the walk, as in the original.

use super::Game;
use super::units::{Goal, NONE, UnitState};

impl Game {
    /// Order a walk to the neighbouring walkable `tile` (the Move actions): no path search.
    pub(crate) fn order_step(&mut self, slot: u16, tile: u16) {
        let u = &mut self.units[slot as usize];
        u.state = UnitState::Walking;
        u.resume = None;
        u.goal = Goal::Tile(tile);
        u.path[0] = tile;
        u.path_len = 1;
        u.path_pos = 0;
        u.path_cut = false;
        u.steps_left = 0;
    }

    /// Start walking toward `goal`; when the walk ends the unit takes up `resume` (or goes idle).
    /// `steps` > 0 ends the walk after that many steps (combat re-checks its range). Returns
    /// false, leaving the unit's state alone, when no path exists or the goal is already met.
    pub(crate) fn start_walk(
        &mut self,
        slot: u16,
        goal: Goal,
        resume: Option<UnitState>,
        steps: u16,
    ) -> bool {
        let u = &self.units[slot as usize];
        if !u.placed || !u.stats().mobile {
            return false;
        }
        if !self.plan_path(slot, goal) {
            return false;
        }
        let u = &mut self.units[slot as usize];
        u.state = UnitState::Walking;
        u.resume = resume;
        u.goal = goal;
        u.steps_left = steps;
        true
    }

    /// Search a path to `goal` into the unit's path buffer; false if none or already there.
    fn plan_path(&mut self, slot: u16, goal: Goal) -> bool {
        let Game {
            path,
            terrain,
            units,
            ..
        } = self;
        let u = &mut units[slot as usize];
        let start = terrain.idx(u.x as i32, u.y as i32);
        let w = terrain.width;
        let t = &*terrain;
        let found = path.search(
            t,
            start,
            |i| t.walkable(i),
            |x, y, _| goal.reached(x, y, w),
            &mut u.path,
        );
        match found {
            Some(f) if f.steps > 0 => {
                u.path_len = f.written as u8;
                u.path_pos = 0;
                u.path_cut = f.steps > f.written;
                true
            }
            _ => false,
        }
    }

    pub(crate) fn update_walking(&mut self, slot: u16) {
        let u = &self.units[slot as usize];
        if u.path_pos >= u.path_len {
            let (cut, goal) = (u.path_cut, u.goal);
            if !(cut && self.plan_path(slot, goal)) {
                self.end_walk(slot);
            }
            return;
        }
        let here = self.terrain.idx(u.x as i32, u.y as i32);
        let interval = self.walk_ticks[self.terrain.kind[here as usize].walk_halves() as usize];
        let u = &mut self.units[slot as usize];
        u.walk_timer += 1;
        if u.walk_timer < interval {
            return;
        }
        let next = u.path[u.path_pos as usize];
        if next == NONE || !self.terrain.walkable(next) {
            self.end_walk(slot);
            return;
        }
        self.step_to(slot, next);
        let u = &mut self.units[slot as usize];
        u.walk_timer = 0;
        u.path_pos += 1;
        if u.steps_left > 0 {
            u.steps_left -= 1;
            if u.steps_left == 0 {
                self.end_walk(slot);
                return;
            }
        }
        let u = &self.units[slot as usize];
        if u.path_pos >= u.path_len && !u.path_cut {
            self.end_walk(slot);
        }
    }

    /// Move a 1×1 unit onto the neighbouring tile `next`.
    fn step_to(&mut self, slot: u16, next: u16) {
        let u = &self.units[slot as usize];
        let old = self.terrain.idx(u.x as i32, u.y as i32) as usize;
        if self.terrain.occupant[old] == slot {
            self.terrain.occupant[old] = NONE;
        }
        let (x, y) = self.terrain.xy(next);
        let u = &mut self.units[slot as usize];
        u.x = x as i16;
        u.y = y as i16;
        self.terrain.occupant[next as usize] = slot;
        self.note_lava_entry(slot);
    }

    /// A walk is over: take up the resumed state, or go idle.
    pub(crate) fn end_walk(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        u.state = u.resume.take().unwrap_or(UnitState::Idle);
        u.path_len = 0;
        u.path_pos = 0;
        u.path_cut = false;
        u.steps_left = 0;
    }

    /// Drop whatever the unit was doing (a new order replaces it).
    pub(crate) fn go_idle(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        u.state = UnitState::Idle;
        u.resume = None;
        u.path_len = 0;
        u.path_pos = 0;
        u.path_cut = false;
        u.steps_left = 0;
    }
}
