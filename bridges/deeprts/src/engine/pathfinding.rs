//! Paths on 8-connected tiles (docs/games.md §1.2). Breadth-first search gives shortest paths
//! (the default for walks, and every "first tile of a kind" search); [`PathFinder::jps_walk`]
//! plans a walk as the original's Jump Point Search does (`GameConfig::compat_jps_paths`), tile
//! for tile, which among equally long paths picks other tiles and is not always shortest.
//! Buffers are allocated once per game: a generation stamp instead of clearing, a fixed queue,
//! parent and score arrays, an open list with the capacity of the map. No allocation per call.

use super::terrain::{NEIGHBOURS, Terrain};
use super::units::NONE;

#[derive(Debug)]
pub struct PathFinder {
    stamp: Vec<u32>,
    generation: u32,
    parent: Vec<u16>,
    queue: Vec<u16>,
    /// Jump Point Search: cost so far and estimate per node, open / closed flags, the open list
    /// (a binary heap of node tiles ordered by `f`).
    g: Vec<i32>,
    f: Vec<i32>,
    flags: Vec<u8>,
    heap: Vec<u16>,
}

const OPEN: u8 = 1;
const CLOSED: u8 = 2;
/// No position (a failed jump).
const NPOS: (i32, i32) = (i32::MIN, i32::MIN);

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
            g: vec![0; tiles],
            f: vec![0; tiles],
            flags: vec![0; tiles],
            heap: Vec::with_capacity(tiles),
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

    /// A walk's path from `start` to `end` as the original plans it (`Walking::init` calls
    /// `JPS::findPath(..., step 1, NoStartCheck | NoEndCheck)`, `util/JPS.h`), every tile
    /// written: first a greedy try (diagonally, then straight, which needs the start tile itself
    /// walkable, so in play it only succeeds along a row or column), else Jump Point Search with
    /// step cost `max(|dx|, |dy|)` between jump points, estimate `|dx| + |dy|` to `end`, and the
    /// original's binary-heap open list, so that ties come out in the same order. Walkability is
    /// `walkable` at the original's index `width·y + x`, whose unsigned coordinates wrap at the
    /// left edge into the row above. `None` if there is no path.
    pub fn jps_walk(
        &mut self,
        t: &Terrain,
        start: u16,
        end: u16,
        walkable: impl Fn(u16) -> bool,
        out: &mut [u16],
    ) -> Option<Found> {
        let (w, h, len) = (t.width, t.height, t.len() as i64);
        let grid = |x: i32, y: i32| {
            if x >= w || y >= h {
                return false;
            }
            let i = w as i64 * y as i64 + x as i64;
            (0..len).contains(&i) && walkable(i as u16)
        };
        let stamp_now = self.next_generation();
        self.heap.clear();
        let s = t.xy(start);
        let e = t.xy(end);
        self.touch(end, stamp_now);
        self.touch(start, stamp_now);
        let found = self.jps_greedy(t, s, e, &grid, stamp_now)
            || self.jps_search(t, s, e, &grid, stamp_now);
        if !found || self.parent[end as usize] == NONE {
            return None;
        }
        // The tiles from `end` back to `start`, each segment between jump points straight.
        let mut steps = 0usize;
        let mut c = end;
        while self.parent[c as usize] != NONE {
            let (x, y) = t.xy(c);
            let (px, py) = t.xy(self.parent[c as usize]);
            steps += (px - x).abs().max((py - y).abs()) as usize;
            c = self.parent[c as usize];
        }
        let written = steps.min(out.len());
        let mut k = steps;
        let mut c = end;
        while self.parent[c as usize] != NONE {
            let (x, y) = t.xy(c);
            let (px, py) = t.xy(self.parent[c as usize]);
            let n = (px - x).abs().max((py - y).abs());
            let (sx, sy) = ((px - x).signum(), (py - y).signum());
            for i in 0..n {
                k -= 1;
                if k < written {
                    out[k] = t.idx(x + sx * i, y + sy * i);
                }
            }
            c = self.parent[c as usize];
        }
        Some(Found {
            end,
            steps,
            written,
        })
    }

    /// Create node `i` for this search if it is new (scores 0, no parent, neither open nor
    /// closed).
    fn touch(&mut self, i: u16, stamp_now: u32) {
        let i = i as usize;
        if self.stamp[i] != stamp_now {
            self.stamp[i] = stamp_now;
            self.g[i] = 0;
            self.f[i] = 0;
            self.parent[i] = NONE;
            self.flags[i] = 0;
        }
    }

    /// The greedy try: diagonally until aligned with `e`, then straight; every tile on the way
    /// (the start tile included in the diagonal part) walkable, no squeeze between two blocked
    /// tiles. On success the parents are start → the corner → end.
    fn jps_greedy(
        &mut self,
        t: &Terrain,
        s: (i32, i32),
        e: (i32, i32),
        grid: &impl Fn(i32, i32) -> bool,
        stamp_now: u32,
    ) -> bool {
        let (mut x, mut y) = s;
        let (dx, dy) = ((e.0 - x).signum(), (e.1 - y).signum());
        let mut mid = None;
        if x != e.0 && y != e.1 {
            let tx = x + dx * (e.0 - x).abs().min((e.1 - y).abs());
            while x != tx {
                if grid(x, y) && (grid(x + dx, y) || grid(x, y + dy)) {
                    x += dx;
                    y += dy;
                } else {
                    return false;
                }
            }
            if !grid(x, y) {
                return false;
            }
            mid = Some((x, y));
        }
        while x != e.0 {
            x += dx;
            if !grid(x, y) {
                return false;
            }
        }
        while y != e.1 {
            y += dy;
            if !grid(x, y) {
                return false;
            }
        }
        let (start, end) = (t.idx(s.0, s.1), t.idx(e.0, e.1));
        match mid {
            Some((mx, my)) => {
                let m = t.idx(mx, my);
                self.touch(m, stamp_now);
                self.parent[m as usize] = start;
                if m != end {
                    self.parent[end as usize] = m;
                }
            }
            None => self.parent[end as usize] = start,
        }
        true
    }

    fn jps_search(
        &mut self,
        t: &Terrain,
        s: (i32, i32),
        e: (i32, i32),
        grid: &impl Fn(i32, i32) -> bool,
        stamp_now: u32,
    ) -> bool {
        self.heap_push(t.idx(s.0, s.1));
        while let Some(n) = self.heap_pop() {
            self.flags[n as usize] |= CLOSED;
            let np = t.xy(n);
            if np == e {
                return true;
            }
            let mut buf = [(0i32, 0i32); 8];
            let num = self.jps_neighbours(t, n, grid, &mut buf);
            for &nb in buf[..num].iter().rev() {
                let jp = jump(nb, (nb.0 - np.0, nb.1 - np.1), e, grid);
                if jp == NPOS {
                    continue;
                }
                let j = t.idx(jp.0, jp.1);
                self.touch(j, stamp_now);
                if self.flags[j as usize] & CLOSED == 0 {
                    self.expand(j, jp, n, np, e);
                }
            }
        }
        false
    }

    /// Node `j` at `jp` reached from `n` at `np`: keep the cheaper parent, open it or re-order.
    fn expand(&mut self, j: u16, jp: (i32, i32), n: u16, np: (i32, i32), e: (i32, i32)) {
        let (ji, ni) = (j as usize, n as usize);
        let g = self.g[ni] + (jp.0 - np.0).abs().max((jp.1 - np.1).abs());
        if self.flags[ji] & OPEN == 0 || g < self.g[ji] {
            self.g[ji] = g;
            self.f[ji] = g + (jp.0 - e.0).abs() + (jp.1 - e.1).abs();
            self.parent[ji] = n;
            if self.flags[ji] & OPEN == 0 {
                self.heap_push(j);
                self.flags[ji] |= OPEN;
            } else if let Some(i) = self.heap.iter().position(|&h| h == j) {
                self.percolate_down(i);
                self.percolate_up(i);
            }
        }
    }

    /// The directions searched from node `n`: all eight from the start (straight first, a
    /// diagonal only past one open side); otherwise the natural and forced neighbours of the
    /// direction it was reached in.
    fn jps_neighbours(
        &self,
        t: &Terrain,
        n: u16,
        grid: &impl Fn(i32, i32) -> bool,
        buf: &mut [(i32, i32); 8],
    ) -> usize {
        let (x, y) = t.xy(n);
        let mut k = 0;
        let mut add = |dx: i32, dy: i32| {
            buf[k] = (x + dx, y + dy);
            k += 1;
        };
        let p = self.parent[n as usize];
        if p == NONE {
            for (dx, dy) in [(-1, 0), (0, -1), (0, 1), (1, 0)] {
                if grid(x + dx, y + dy) {
                    add(dx, dy);
                }
            }
            for (dx, dy) in [(-1, -1), (-1, 1), (1, -1), (1, 1)] {
                if (grid(x + dx, y) || grid(x, y + dy)) && grid(x + dx, y + dy) {
                    add(dx, dy);
                }
            }
            return k;
        }
        let (px, py) = t.xy(p);
        let (dx, dy) = ((x - px).signum(), (y - py).signum());
        if dx != 0 && dy != 0 {
            let walk_x = grid(x + dx, y);
            if walk_x {
                add(dx, 0);
            }
            let walk_y = grid(x, y + dy);
            if walk_y {
                add(0, dy);
            }
            if (walk_x || walk_y) && grid(x + dx, y + dy) {
                add(dx, dy);
            }
            if walk_y && !grid(x - dx, y) && grid(x - dx, y + dy) {
                add(-dx, dy);
            }
            if walk_x && !grid(x, y - dy) && grid(x + dx, y - dy) {
                add(dx, -dy);
            }
        } else if dx != 0 {
            if grid(x + dx, y) {
                add(dx, 0);
                if !grid(x, y + 1) && grid(x + dx, y + 1) {
                    add(dx, 1);
                }
                if !grid(x, y - 1) && grid(x + dx, y - 1) {
                    add(dx, -1);
                }
            }
        } else if dy != 0 && grid(x, y + dy) {
            add(0, dy);
            if !grid(x + 1, y) && grid(x + 1, y + dy) {
                add(1, dy);
            }
            if !grid(x - 1, y) && grid(x - 1, y + dy) {
                add(-1, dy);
            }
        }
        k
    }

    // The open list: a binary heap of tiles, the smallest `f` on top, with the original's
    // sift order (down to a leaf, preferring the right child on a tie, then up).

    fn heap_push(&mut self, n: u16) {
        self.heap.push(n);
        self.percolate_up(self.heap.len() - 1);
    }

    fn heap_pop(&mut self) -> Option<u16> {
        let root = *self.heap.first()?;
        let last = self.heap.pop()?;
        if !self.heap.is_empty() {
            self.heap[0] = last;
            if self.heap.len() > 1 {
                self.percolate_down(0);
            }
        }
        Some(root)
    }

    fn percolate_up(&mut self, mut i: usize) {
        let n = self.heap[i];
        let fv = self.f[n as usize];
        while i > 0 {
            let p = (i - 1) >> 1;
            if self.f[self.heap[p] as usize] <= fv {
                break;
            }
            self.heap[i] = self.heap[p];
            i = p;
        }
        self.heap[i] = n;
    }

    fn percolate_down(&mut self, mut i: usize) {
        let n = self.heap[i];
        let len = self.heap.len();
        let mut child = 2 * i + 1;
        while child < len {
            if child + 1 < len
                && self.f[self.heap[child + 1] as usize] <= self.f[self.heap[child] as usize]
            {
                child += 1;
            }
            self.heap[i] = self.heap[child];
            i = child;
            child = 2 * i + 1;
        }
        self.heap[i] = n;
        self.percolate_up(i);
    }
}

/// Jump from `p` (reached by a step `d`) to the next jump point toward `e`, or [`NPOS`].
fn jump(
    p: (i32, i32),
    d: (i32, i32),
    e: (i32, i32),
    grid: &impl Fn(i32, i32) -> bool,
) -> (i32, i32) {
    match d {
        (0, dy) => jump_y(p, dy, e, grid),
        (dx, 0) => jump_x(p, dx, e, grid),
        (dx, dy) => jump_diagonal(p, dx, dy, e, grid),
    }
}

fn jump_diagonal(
    mut p: (i32, i32),
    dx: i32,
    dy: i32,
    e: (i32, i32),
    grid: &impl Fn(i32, i32) -> bool,
) -> (i32, i32) {
    loop {
        if p == e {
            return p;
        }
        let (x, y) = p;
        if (grid(x - dx, y + dy) && !grid(x - dx, y)) || (grid(x + dx, y - dy) && !grid(x, y - dy))
        {
            return p;
        }
        let (gdx, gdy) = (grid(x + dx, y), grid(x, y + dy));
        if gdx && jump_x((x + dx, y), dx, e, grid) != NPOS {
            return p;
        }
        if gdy && jump_y((x, y + dy), dy, e, grid) != NPOS {
            return p;
        }
        if (gdx || gdy) && grid(x + dx, y + dy) {
            p = (x + dx, y + dy);
        } else {
            return NPOS;
        }
    }
}

/// Straight along x: stops where a side opens up (a forced neighbour) or at `e`.
fn jump_x(
    mut p: (i32, i32),
    dx: i32,
    e: (i32, i32),
    grid: &impl Fn(i32, i32) -> bool,
) -> (i32, i32) {
    let y = p.1;
    let sides = |x: i32| grid(x, y + 1) as u32 | (grid(x, y - 1) as u32) << 1;
    let mut a = !sides(p.0);
    loop {
        let xx = p.0 + dx;
        let b = sides(xx);
        if b & a != 0 || p == e {
            return p;
        }
        if !grid(xx, y) {
            return NPOS;
        }
        p.0 = xx;
        a = !b;
    }
}

/// Straight along y, as [`jump_x`].
fn jump_y(
    mut p: (i32, i32),
    dy: i32,
    e: (i32, i32),
    grid: &impl Fn(i32, i32) -> bool,
) -> (i32, i32) {
    let x = p.0;
    let sides = |y: i32| grid(x + 1, y) as u32 | (grid(x - 1, y) as u32) << 1;
    let mut a = !sides(p.1);
    loop {
        let yy = p.1 + dy;
        let b = sides(yy);
        if a & b != 0 || p == e {
            return p;
        }
        if !grid(x, yy) {
            return NPOS;
        }
        p.1 = yy;
        a = !b;
    }
}
