//! Shortest paths on 8-connected tiles (docs/games.md §1.2; the original uses Jump Point Search, any
//! correct shortest path will do). Breadth-first search with buffers allocated once per game:
//! a generation stamp instead of clearing, a fixed queue, a parent array. No allocation per call.

use super::terrain::{NEIGHBOURS, Terrain};
use super::units::NONE;

#[derive(Debug)]
pub struct PathFinder {
    stamp: Vec<u32>,
    generation: u32,
    parent: Vec<u16>,
    queue: Vec<u16>,
}

/// A found path: its first steps were written to the caller's buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// The tile that satisfied the goal.
    pub end: u16,
    /// Steps from the start to `end`.
    pub steps: usize,
    /// Steps written (at most the buffer's length).
    pub written: usize,
}

impl PathFinder {
    pub fn new(tiles: usize) -> PathFinder {
        PathFinder {
            stamp: vec![0; tiles],
            generation: 0,
            parent: vec![NONE; tiles],
            queue: Vec::with_capacity(tiles),
        }
    }

    fn next_generation(&mut self) -> u32 {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        self.generation
    }

    /// Breadth-first search from `start` through tiles where `passable` holds, to the nearest
    /// tile where `goal` holds (`start` itself is tested first and gives a 0-step path). The
    /// first `out.len()` steps of the path (excluding `start`) are written to `out`.
    pub fn search(
        &mut self,
        t: &Terrain,
        start: u16,
        passable: impl Fn(u16) -> bool,
        goal: impl Fn(i32, i32, u16) -> bool,
        out: &mut [u16],
    ) -> Option<Found> {
        self.search_with(t, start, passable, goal, out, false)
    }

    /// As [`PathFinder::search`] for a walk: a diagonal step needs one of its two orthogonal
    /// neighbours passable (the original's Jump Point Search does not squeeze between two
    /// blocked tiles).
    pub fn search_walk(
        &mut self,
        t: &Terrain,
        start: u16,
        passable: impl Fn(u16) -> bool,
        goal: impl Fn(i32, i32, u16) -> bool,
        out: &mut [u16],
    ) -> Option<Found> {
        self.search_with(t, start, passable, goal, out, true)
    }

    fn search_with(
        &mut self,
        t: &Terrain,
        start: u16,
        passable: impl Fn(u16) -> bool,
        goal: impl Fn(i32, i32, u16) -> bool,
        out: &mut [u16],
        no_tunnel: bool,
    ) -> Option<Found> {
        let (sx, sy) = t.xy(start);
        if goal(sx, sy, start) {
            return Some(Found {
                end: start,
                steps: 0,
                written: 0,
            });
        }
        let g = self.next_generation();
        self.queue.clear();
        self.queue.push(start);
        self.stamp[start as usize] = g;
        self.parent[start as usize] = NONE;
        let mut head = 0;
        while head < self.queue.len() {
            let cur = self.queue[head];
            head += 1;
            let (cx, cy) = t.xy(cur);
            for (dx, dy) in NEIGHBOURS {
                let (nx, ny) = (cx + dx, cy + dy);
                if !t.in_bounds(nx, ny) {
                    continue;
                }
                let n = t.idx(nx, ny);
                if self.stamp[n as usize] == g || !passable(n) {
                    continue;
                }
                if no_tunnel
                    && dx != 0
                    && dy != 0
                    && !passable(t.idx(cx + dx, cy))
                    && !passable(t.idx(cx, cy + dy))
                {
                    continue;
                }
                self.stamp[n as usize] = g;
                self.parent[n as usize] = cur;
                if goal(nx, ny, n) {
                    return Some(self.write_path(start, n, out));
                }
                self.queue.push(n);
            }
        }
        None
    }

    /// Reconstruct start → end from the parents, keeping the first `out.len()` steps.
    fn write_path(&self, start: u16, end: u16, out: &mut [u16]) -> Found {
        let mut steps = 0;
        let mut c = end;
        while c != start {
            steps += 1;
            c = self.parent[c as usize];
        }
        let written = steps.min(out.len());
        let mut c = end;
        let mut i = steps;
        while c != start {
            i -= 1;
            if i < written {
                out[i] = c;
            }
            c = self.parent[c as usize];
        }
        Found {
            end,
            steps,
            written,
        }
    }

    /// Number of steps of the shortest path, or `None` (convenience for bots and scenarios).
    pub fn distance(
        &mut self,
        t: &Terrain,
        start: u16,
        passable: impl Fn(u16) -> bool,
        goal: impl Fn(i32, i32, u16) -> bool,
    ) -> Option<usize> {
        self.search(t, start, passable, goal, &mut [])
            .map(|f| f.steps)
    }
}
