//! Walking and the state machine of a unit (docs/games.md §1.2), as the original runs them
//! (`Unit::transitionState`, `state/Walking.cpp`):
//! - [`Game::enter`] ends the current state and starts the next one; [`Game::pop_state`] ends it
//!   and resumes the last queued state (without restarting it), or idles.
//! - A walk plans its whole path when it starts. A unit leaves its tile after waiting
//!   `ceil(tickModifier × walk modifier)` ticks there (the modifier of the tile being left: 1 on
//!   Grass, 0.5 on Desert and Lava, 0 on the Spawn tile) and one more; the wait is kept across
//!   walks. A blocked next tile ends the walk, and so does an empty path, one tick after the
//!   last step.

use super::Game;
use super::map::TileKind;
use super::units::{Goal, NONE, QUEUE_CAP, UnitState, distance_to};

impl Game {
    /// End the current state of `slot` and start `next` (the original's
    /// `transitionState(next)`: the old state's `end`, the new one's `init`).
    pub(crate) fn enter(&mut self, slot: u16, next: UnitState) {
        self.end_state(slot);
        self.units[slot as usize].state = next;
        match next {
            UnitState::Walking => self.walk_init(slot),
            UnitState::Harvesting => {
                let u = &mut self.units[slot as usize];
                u.harvest_timer = 0;
                u.harvest_phase = 0;
            }
            _ => {}
        }
    }

    /// End the current state and resume the last queued one, or idle (the original's
    /// `transitionState()`: a resumed state is not restarted).
    pub(crate) fn pop_state(&mut self, slot: u16) {
        self.end_state(slot);
        let u = &mut self.units[slot as usize];
        u.state = match u.queue_len.checked_sub(1) {
            Some(top) => {
                let run = &mut u.queue[top as usize];
                run.1 -= 1;
                let state = run.0;
                if run.1 == 0 {
                    u.queue_len = top;
                }
                state
            }
            None => UnitState::Idle,
        };
    }

    /// Queue `state` to resume after the current one.
    pub(crate) fn enqueue(&mut self, slot: u16, state: UnitState) {
        let u = &mut self.units[slot as usize];
        if let Some(top) = u.queue_len.checked_sub(1) {
            let run = &mut u.queue[top as usize];
            if run.0 == state && run.1 < u16::MAX {
                run.1 += 1;
                return;
            }
        }
        if (u.queue_len as usize) == QUEUE_CAP {
            // Eight runs of different states are not reached in play; drop the oldest run
            // rather than grow.
            u.queue.copy_within(1.., 0);
            u.queue_len -= 1;
        }
        u.queue[u.queue_len as usize] = (state, 1);
        u.queue_len += 1;
    }

    /// A new order from a player: drops the queued states, unless the original's behaviour is
    /// asked for (`compat_orders_keep_queue`); forgets a chase's steps likewise.
    pub(crate) fn new_order(&mut self, slot: u16) {
        let (keep, stale) = (
            self.config.compat_orders_keep_queue,
            self.config.compat_stale_walk_steps,
        );
        let u = &mut self.units[slot as usize];
        if !keep {
            u.queue_len = 0;
        }
        if !stale {
            u.steps_left = 0;
        }
    }

    fn end_state(&mut self, slot: u16) {
        let u = &mut self.units[slot as usize];
        match u.state {
            UnitState::Walking => {
                u.path_len = 0;
                u.path_pos = 0;
                u.path_cut = false;
            }
            UnitState::Building => {
                u.build_entity = NONE;
                u.build_timer = 0;
            }
            UnitState::Spawning => u.built_by = NONE,
            _ => {}
        }
    }

    /// The first walkable tile in breadth-first order over all tiles from `start` (itself
    /// first; neighbours in [`super::terrain::NEIGHBOURS`] order): the original's
    /// `find_first_walkable_tile`.
    pub(crate) fn bfs_walkable(&mut self, start: u16) -> Option<u16> {
        let Game { path, terrain, .. } = self;
        let t = &*terrain;
        path.search(t, start, |_| true, |_, _, i| t.walkable(i), &mut [])
            .map(|f| f.end)
    }

    /// As [`Game::bfs_walkable`], for a harvestable tile (`find_first_harvestable_tile`).
    pub(crate) fn bfs_harvestable(&mut self, start: u16) -> Option<u16> {
        let Game { path, terrain, .. } = self;
        let t = &*terrain;
        path.search(t, start, |_| true, |_, _, i| t.harvestable(i), &mut [])
            .map(|f| f.end)
    }

    /// Order a walk to `tile` (a Move action, or a walk of harvesting or combat).
    pub(crate) fn order_walk(&mut self, slot: u16, tile: u16) {
        self.units[slot as usize].walk_goal = tile;
        self.enter(slot, UnitState::Walking);
    }

    /// Plan the walk to `walk_goal` (the original's `Walking::init`): to the nearest walkable
    /// tile if the goal is not walkable; one step if it is a neighbour; else a shortest path.
    fn walk_init(&mut self, slot: u16) {
        let goal = self.units[slot as usize].walk_goal;
        if goal == NONE {
            return;
        }
        let goal = if self.terrain.walkable(goal) {
            goal
        } else {
            match self.bfs_walkable(goal) {
                Some(g) => g,
                None => return,
            }
        };
        let u = &mut self.units[slot as usize];
        u.path_len = 0;
        u.path_pos = 0;
        u.path_cut = false;
        u.walk_goal = goal;
        u.goal = Goal::Tile(goal);
        let (gx, gy) = self.terrain.xy(goal);
        if distance_to(u.x as i32, u.y as i32, gx, gy) == 1 {
            u.path[0] = goal;
            u.path_len = 1;
            return;
        }
        self.plan_path(slot, Goal::Tile(goal));
    }

    /// Search a path to `goal` into the unit's path buffer; false if none or already there.
    fn plan_path(&mut self, slot: u16, goal: Goal) -> bool {
        let Game {
            path,
            terrain,
            units,
            config,
            ..
        } = self;
        let u = &mut units[slot as usize];
        let start = terrain.idx(u.x as i32, u.y as i32);
        let w = terrain.width;
        let t = &*terrain;
        let found = match goal {
            Goal::Tile(end) if config.compat_jps_paths => {
                path.jps_walk(t, start, end, |i| t.walkable(i), &mut u.path)
            }
            _ => path.search_walk(
                t,
                start,
                |i| t.walkable(i),
                |x, y, _| goal.reached(x, y, w),
                &mut u.path,
            ),
        };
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

    /// Ticks a unit waits on a tile of `kind` before it steps on.
    fn walk_wait(&self, kind: TileKind) -> u32 {
        self.walk_ticks[kind.walk_halves() as usize]
    }

    pub(crate) fn update_walking(&mut self, slot: u16) {
        let u = &self.units[slot as usize];
        if u.path_pos >= u.path_len {
            let (cut, goal) = (u.path_cut, u.goal);
            if !(cut && self.plan_path(slot, goal)) {
                self.pop_state(slot);
                return;
            }
        }
        let u = &self.units[slot as usize];
        let here = self.terrain.idx(u.x as i32, u.y as i32);
        let wait = self.walk_wait(self.terrain.kind[here as usize]);
        let u = &mut self.units[slot as usize];
        if u.walk_timer < wait {
            u.walk_timer += 1;
            return;
        }
        let next = u.path[u.path_pos as usize];
        u.path_pos += 1;
        if next == NONE || !self.terrain.walkable(next) {
            self.pop_state(slot);
            return;
        }
        self.step_to(slot, next);
        let u = &mut self.units[slot as usize];
        u.walk_timer = 0;
        let steps = u.steps_left;
        if steps == 1 {
            self.pop_state(slot);
        }
        if steps >= 1 {
            self.units[slot as usize].steps_left -= 1;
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
}
