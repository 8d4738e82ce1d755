//! Movement with path planning (docs/games.md §3.3 "Move"; `engine/cmd.cc:micro_move`,
//! `engine/player.cc:PathPlanning`).
//!
//! A unit heads straight for its target when the straight line is free; otherwise an A* search
//! on the 4-connected grid (units count as obstacles only within distance 2 of the mover)
//! picks the furthest cell of the path that is in straight sight. Each player caches the
//! answer per (start cell, target cell) for 10 ticks. A blocked step tries the two
//! perpendicular directions before giving up, which counts as a failed move.
//!
//! As in ELF, each player learns its A* heuristic per (cell, target cell): after a search,
//! every cell on the path gets `cost - g` (its remaining cost along that path) and every other
//! expanded cell `cost + 1e-5 - g`, never below the straight-line distance; later searches
//! toward the same target use these values instead of the straight line. The table is
//! cleared with the game (ELF keeps it for the player's lifetime).

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

use crate::geom::{Coord, PointF};
use crate::map::GameMap;
use crate::units::UnitId;

/// `kDistEps`.
pub const DIST_EPS: f32 = 1e-3;
const CACHE_FRESH_TICKS: i32 = 10;
/// After this many expansions the most promising cell so far counts as the goal.
const MAX_PLANNING_ITERATIONS: i32 = 1000;

/// A multiplicative hash for the (cell, target cell) keys of the heuristic table.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.0 = (self.0 ^ u64::from(v)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

type PairMap<V> = HashMap<u32, V, BuildHasherDefault<PairHasher>>;

/// A per-player path cache: (start cell, target cell) -> (tick, first waypoint), and the
/// learned A* heuristic per (cell, target cell) (`Player::_cache`, `Player::_heuristics`).
/// Both keep every key, as ELF's maps do: the cache answer is shared by all of the player's
/// units and decides their moves, so a lossy table would change the game. `clear` keeps the
/// capacity, so after the first games no step allocates.
#[derive(Debug, Clone, Default)]
pub struct PathCache {
    answers: PairMap<(i32, i32)>,
    heuristics: PairMap<f32>,
}

impl PathCache {
    pub fn clear(&mut self) {
        self.answers.clear();
        self.heuristics.clear();
    }

    /// Number of learned heuristic entries (for tests).
    pub fn learned(&self) -> usize {
        self.heuristics.len()
    }

    /// `get_path_dist_heuristic`: the learned value, else the straight-line distance.
    fn heuristic(&self, m: &GameMap, l: i32, lt: i32) -> f32 {
        let key = l as u32 * m.cells() as u32 + lt as u32;
        match self.heuristics.get(&key) {
            Some(&h) => h,
            None => line_dist(m.coord(l as usize), m.coord(lt as usize)),
        }
    }

    /// `update_heuristic`: store `value`, raised to the straight-line distance.
    fn learn(&mut self, m: &GameMap, l: i32, lt: i32, value: f32) {
        let min = line_dist(m.coord(l as usize), m.coord(lt as usize));
        let key = l as u32 * m.cells() as u32 + lt as u32;
        self.heuristics.insert(key, value.max(min));
    }

    /// The answer stored for `key` if it is fresher than 10 ticks (ELF drops a stale one on
    /// lookup; here it just waits to be overwritten).
    fn get(&self, key: u32, tick: i32) -> Option<i32> {
        let &(t, loc) = self.answers.get(&key)?;
        (tick - t < CACHE_FRESH_TICKS).then_some(loc)
    }

    fn put(&mut self, key: u32, tick: i32, loc: i32) {
        self.answers.insert(key, (tick, loc));
    }
}

#[derive(Debug, Clone, Copy)]
struct Item {
    g: f32,
    cost: f32,
    loc: i32,
    from: i32,
}

impl PartialEq for Item {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    /// The heap pops the greatest: lowest cost, then lowest g, then highest loc, then from.
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost
            .total_cmp(&self.cost)
            .then(o.g.total_cmp(&self.g))
            .then(self.loc.cmp(&o.loc))
            .then(self.from.cmp(&o.from))
    }
}

/// Reusable A* buffers.
#[derive(Debug, Clone, Default)]
pub struct PathScratch {
    from: Vec<i32>,
    gs: Vec<f32>,
    touched: Vec<usize>,
    heap: BinaryHeap<Item>,
    traj: Vec<i32>,
    popped: Vec<i32>,
    on_path: Vec<bool>,
}

const UNSEEN: i32 = -2;

fn line_dist(a: Coord, b: Coord) -> f32 {
    let dx = (a.x - b.x) as f32;
    let dy = (a.y - b.y) as f32;
    (dx * dx + dy * dy).sqrt()
}

/// Sample the segment every 0.1 cell and check each new cell on the way (`line_passable`).
pub fn line_passable(m: &GameMap, id: UnitId, s: PointF, t: PointF) -> bool {
    let dist = s.l2_sqr(t).sqrt();
    // As ELF's `(int)(dist * 10 + 0.5)`: the product in f32, the sum in f64.
    let n = (f64::from(dist * 10.0) + 0.5) as i32;
    if n <= 1 {
        return true;
    }
    let v = PointF::new((t.x - s.x) / dist, (t.y - s.y) / dist);
    let ls = s.to_coord();
    let lt = t.to_coord();
    let step = dist / n as f32;
    let mut last = Coord::new(i32::MIN, i32::MIN);
    for i in 1..n {
        let x = PointF::new(s.x + v.x * step * i as f32, s.y + v.y * step * i as f32);
        let cx = x.to_coord();
        if cx == last {
            continue;
        }
        last = cx;
        if cx != ls && cx != lt && !m.can_pass(x, Some(id)) {
            return false;
        }
    }
    true
}

/// Plan from `s` to `t`; returns `(success, first waypoint)`.
pub fn plan(
    m: &GameMap,
    cache: &mut PathCache,
    sc: &mut PathScratch,
    tick: i32,
    id: UnitId,
    s: PointF,
    t: PointF,
) -> (bool, Option<Coord>) {
    let cs = s.to_coord();
    let ct = t.to_coord();
    if !m.is_in(cs) || !m.is_in(ct) {
        return (false, None);
    }
    let ls = m.loc(cs) as i32;
    let lt = m.loc(ct) as i32;
    let key = (ls as u32) * (m.cells() as u32) + lt as u32;
    if let Some(loc) = cache.get(key, tick) {
        return (true, (loc >= 0).then(|| m.coord(loc as usize)));
    }
    if line_passable(m, id, s, t) {
        cache.put(key, tick, -1);
        return (true, None);
    }
    if sc.from.len() != m.cells() {
        sc.from = vec![UNSEEN; m.cells()];
        sc.gs = vec![0.0; m.cells()];
        sc.on_path = vec![false; m.cells()];
    }
    for &l in &sc.touched {
        sc.from[l] = UNSEEN;
    }
    sc.touched.clear();
    sc.heap.clear();
    sc.popped.clear();

    const DX: [i32; 4] = [1, 0, -1, 0];
    const DY: [i32; 4] = [0, 1, 0, -1];
    sc.heap.push(Item {
        g: 0.0,
        cost: cache.heuristic(m, ls, lt),
        loc: ls,
        from: -1,
    });
    sc.from[ls as usize] = -1;
    sc.gs[ls as usize] = 0.0;
    sc.touched.push(ls as usize);
    let mut found = None;
    let mut iter = 1;
    let mut best_cost = 0.0;
    while let Some(v) = sc.heap.pop() {
        sc.popped.push(v.loc);
        if v.loc == lt || iter == MAX_PLANNING_ITERATIONS {
            found = Some(v.loc);
            best_cost = v.cost;
            break;
        }
        let c = m.coord(v.loc as usize);
        for i in 0..4 {
            let next = Coord::new(c.x + DX[i], c.y + DY[i]);
            // ELF takes a neighbour's loc as `y * width + x` with no bounds check, so a step
            // off the left or right edge lands on the row below or above. Such a loc counts
            // only when it is the target, whose cell is never tested: then, as in ELF, the
            // search reaches the target through the wrap.
            let ln = if m.is_in(next) {
                m.loc(next)
            } else if next.y * m.width + next.x == lt {
                lt as usize
            } else {
                continue;
            };
            if sc.from[ln] != UNSEEN {
                continue;
            }
            if ln as i32 != lt {
                let dx = s.x - next.x as f32;
                let dy = s.y - next.y as f32;
                let near = dx * dx + dy * dy < 4.0;
                if !m.can_pass_cell(next, Some(id), near) {
                    continue;
                }
            }
            let g = v.g + 1.0;
            sc.heap.push(Item {
                g,
                cost: g + cache.heuristic(m, ln as i32, lt),
                loc: ln as i32,
                from: v.loc,
            });
            sc.from[ln] = v.loc;
            sc.gs[ln] = g;
            sc.touched.push(ln);
        }
        iter += 1;
    }
    let Some(mut l) = found else {
        return (false, None);
    };
    sc.traj.clear();
    while l >= 0 {
        sc.traj.push(l);
        sc.on_path[l as usize] = true;
        cache.learn(m, l, lt, best_cost - sc.gs[l as usize]);
        l = sc.from[l as usize];
    }
    for k in 0..sc.popped.len() {
        let p = sc.popped[k];
        if !sc.on_path[p as usize] {
            cache.learn(m, p, lt, best_cost + 1e-5 - sc.gs[p as usize]);
        }
    }
    for &t in &sc.traj {
        sc.on_path[t as usize] = false;
    }
    for i in 0..sc.traj.len() {
        let w = m.coord(sc.traj[i] as usize);
        if line_passable(m, id, s, PointF::from_coord(w)) {
            cache.put(key, tick, sc.traj[i]);
            return (true, Some(w));
        }
    }
    cache.put(key, tick, -1);
    (false, None)
}

/// Outcome of one movement step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    To(PointF),
    Arrived,
    Blocked,
    Invalid,
}

/// One step of length `speed` toward `target`, trying straight, then CCW, then CW.
pub fn move_toward(m: &GameMap, speed: f32, id: UnitId, curr: PointF, target: PointF) -> Step {
    let diff = target - curr;
    if !diff.x.is_finite() || !diff.y.is_finite() {
        return Step::Invalid;
    }
    if diff.x.abs() < DIST_EPS && diff.y.abs() < DIST_EPS {
        return Step::Arrived;
    }
    let diff = diff.trunc(speed);
    for d in [diff, diff.ccw90(), diff.cw90()] {
        let next = curr + d;
        if m.can_pass(next, Some(id)) {
            return Step::To(next);
        }
    }
    Step::Blocked
}
