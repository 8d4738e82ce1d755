//! Breadth-first path finding on the grid for the scripted bots: the first step of a shortest
//! path from a unit to any cell of a goal set, avoiding walls, units and reserved cells.

use crate::actions::{DX, DY};
use crate::state::GameState;

/// Reusable search buffers (sized once per map, so a search never allocates).
#[derive(Debug, Clone, Default)]
pub struct PathFinder {
    /// Direction of the first step that reached each cell, or -1.
    first: Vec<i8>,
    queue: Vec<i32>,
    /// Cells reserved by orders given earlier in this cycle.
    pub claimed: Vec<i32>,
}

impl PathFinder {
    pub fn new(cells: usize) -> PathFinder {
        PathFinder {
            first: vec![-1; cells],
            queue: Vec::with_capacity(cells),
            claimed: Vec::with_capacity(cells),
        }
    }

    /// Whether a cell can be stepped into now.
    pub fn open(&self, gs: &GameState, x: i32, y: i32) -> bool {
        gs.free(x, y) && !self.claimed.contains(&(y * gs.width + x))
    }

    /// The first step direction from (sx, sy) toward the nearest cell where `goal(x, y)` holds,
    /// and the path length. Cells other than the start must be open (goal cells too, except
    /// that the start itself may be a goal, which returns `None`).
    pub fn step_toward(
        &mut self,
        gs: &GameState,
        sx: i32,
        sy: i32,
        goal: impl Fn(i32, i32) -> bool,
    ) -> Option<(i32, i32)> {
        if goal(sx, sy) {
            return None;
        }
        let w = gs.width;
        let n = (gs.width * gs.height) as usize;
        if self.first.len() != n {
            self.first = vec![-1; n];
        }
        self.first.fill(-1);
        self.queue.clear();
        let start = sy * w + sx;
        self.first[start as usize] = 4;
        self.queue.push(start);
        let mut head = 0;
        let mut depth_marks = 0usize;
        let mut depth = 0;
        while head < self.queue.len() {
            if head == depth_marks {
                depth += 1;
                depth_marks = self.queue.len();
            }
            let c = self.queue[head];
            head += 1;
            let (x, y) = (c % w, c / w);
            for d in 0..4 {
                let (nx, ny) = (x + DX[d], y + DY[d]);
                if !gs.in_bounds(nx, ny) {
                    continue;
                }
                let nc = ny * w + nx;
                if self.first[nc as usize] != -1 || !self.open(gs, nx, ny) {
                    continue;
                }
                let dir = if c == start {
                    d as i8
                } else {
                    self.first[c as usize]
                };
                self.first[nc as usize] = dir;
                if goal(nx, ny) {
                    return Some((dir as i32, depth));
                }
                self.queue.push(nc);
            }
        }
        None
    }
}
