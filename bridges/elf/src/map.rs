//! Terrain and the unit locality index (docs/games.md §3.1; `engine/map.h`, `locality_search.h`).
//!
//! Units are discs of radius 0.25: a position is free when no other unit is closer than 0.5.
//! The index buckets units into 0.5-wide squares so a free-check looks at 9 buckets.
//!
//! As ELF's `LocalitySearch`, the index covers [-0.5, size + 0.5] on each axis; a unit
//! outside it (units may stand up to half a cell beyond the map edge and a little more) is
//! kept apart, and a free-check inside the region looks only at the units inside, one outside
//! only at the units outside. So near the edge a unit can step over one that stands just
//! inside: a quirk of ELF's that decides some moves there.

use crate::geom::{Coord, PointF};
use crate::units::UnitId;

/// Radius of every unit (`kUnitRadius`).
pub const UNIT_RADIUS: f32 = 0.25;
const BUCKET: f32 = 2.0 * UNIT_RADIUS;
const MIN_DIST_SQR: f32 = (2.0 * UNIT_RADIUS) * (2.0 * UNIT_RADIUS);

#[derive(Debug, Clone)]
pub struct GameMap {
    pub width: i32,
    pub height: i32,
    impassable: Vec<bool>,
    nbx: i32,
    nby: i32,
    buckets: Vec<Vec<(UnitId, PointF)>>,
    /// Units outside the indexed region (ELF's `_irreg_keys2locs`).
    outside: Vec<(UnitId, PointF)>,
}

impl GameMap {
    pub fn new(width: i32, height: i32) -> Self {
        let nbx = ((width as f32 + 1.0 + BUCKET) / BUCKET) as i32;
        let nby = ((height as f32 + 1.0 + BUCKET) / BUCKET) as i32;
        GameMap {
            width,
            height,
            impassable: vec![false; (width * height) as usize],
            nbx,
            nby,
            buckets: (0..nbx * nby).map(|_| Vec::with_capacity(4)).collect(),
            outside: Vec::new(),
        }
    }

    /// Remove every unit and wall, keeping the allocations.
    pub fn clear(&mut self) {
        self.impassable.fill(false);
        for b in &mut self.buckets {
            b.clear();
        }
        self.outside.clear();
    }

    pub fn cells(&self) -> usize {
        (self.width * self.height) as usize
    }

    pub fn is_in(&self, c: Coord) -> bool {
        c.x >= 0 && c.x < self.width && c.y >= 0 && c.y < self.height
    }

    pub fn is_in_margin(&self, c: Coord, margin: i32) -> bool {
        c.x >= margin && c.x < self.width - margin && c.y >= margin && c.y < self.height - margin
    }

    pub fn loc(&self, c: Coord) -> usize {
        (c.y * self.width + c.x) as usize
    }

    pub fn coord(&self, loc: usize) -> Coord {
        Coord::new(loc as i32 % self.width, loc as i32 / self.width)
    }

    pub fn set_wall(&mut self, c: Coord, wall: bool) {
        let l = self.loc(c);
        self.impassable[l] = wall;
    }

    pub fn is_wall(&self, c: Coord) -> bool {
        self.impassable[self.loc(c)]
    }

    /// Inside the map, not a wall, and (optionally) free of other units.
    pub fn can_pass(&self, p: PointF, exclude: Option<UnitId>) -> bool {
        let c = p.to_coord();
        self.is_in(c) && !self.is_wall(c) && self.is_empty(p, exclude)
    }

    /// `CanPass` for a cell centre; `check_units = false` looks at the terrain only.
    pub fn can_pass_cell(&self, c: Coord, exclude: Option<UnitId>, check_units: bool) -> bool {
        if !self.is_in(c) || self.is_wall(c) {
            return false;
        }
        !check_units || self.is_empty(PointF::from_coord(c), exclude)
    }

    fn bucket_of(&self, p: PointF) -> (i32, i32) {
        (((p.x + 0.5) / BUCKET) as i32, ((p.y + 0.5) / BUCKET) as i32)
    }

    /// Inside the indexed region (`LocalitySearch::IsRegular`, bounds included).
    fn indexed(&self, p: PointF) -> bool {
        (-0.5..=self.width as f32 + 0.5).contains(&p.x)
            && (-0.5..=self.height as f32 + 0.5).contains(&p.y)
    }

    /// No unit other than `exclude` within 0.5 of `p`, among the units on `p`'s side of the
    /// index border (see the module doc).
    pub fn is_empty(&self, p: PointF, exclude: Option<UnitId>) -> bool {
        if !self.indexed(p) {
            return !self
                .outside
                .iter()
                .any(|&(id, q)| Some(id) != exclude && p.l2_sqr(q) < MIN_DIST_SQR);
        }
        let (bx, by) = self.bucket_of(p);
        for x in (bx - 1).max(0)..(bx + 2).min(self.nbx) {
            for y in (by - 1).max(0)..(by + 2).min(self.nby) {
                for &(id, q) in &self.buckets[(x * self.nby + y) as usize] {
                    if Some(id) != exclude && p.l2_sqr(q) < MIN_DIST_SQR {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn bucket_index(&self, p: PointF) -> usize {
        let (bx, by) = self.bucket_of(p);
        let bx = bx.clamp(0, self.nbx - 1);
        let by = by.clamp(0, self.nby - 1);
        (bx * self.nby + by) as usize
    }

    pub fn add_unit(&mut self, id: UnitId, p: PointF) {
        if self.indexed(p) {
            let b = self.bucket_index(p);
            self.buckets[b].push((id, p));
        } else {
            self.outside.push((id, p));
        }
    }

    pub fn remove_unit(&mut self, id: UnitId, p: PointF) {
        let list = if self.indexed(p) {
            let b = self.bucket_index(p);
            &mut self.buckets[b]
        } else {
            &mut self.outside
        };
        if let Some(i) = list.iter().position(|&(u, _)| u == id) {
            list.swap_remove(i);
        }
    }

    /// Move `id` from `from` to `to` if `to` is free (`RTSMap::MoveUnit`).
    pub fn move_unit(&mut self, id: UnitId, from: PointF, to: PointF) -> bool {
        if !self.is_empty(to, Some(id)) {
            return false;
        }
        self.remove_unit(id, from);
        self.add_unit(id, to);
        true
    }

    /// Cells within L1 distance `range` of `c`, clipped to the map (`RTSMap::GetSight`).
    ///
    /// Column by column, each from its top cell down (half-open ranges and a running index:
    /// this runs for every unit of every player on every tick, in the fog's update).
    pub fn for_each_in_sight(&self, c: Coord, range: i32, mut f: impl FnMut(usize)) {
        let xmin = (c.x - range).max(0);
        let xmax = (c.x + range).min(self.width - 1);
        let w = self.width as usize;
        for x in xmin..xmax + 1 {
            let yr = range - (c.x - x).abs();
            let ymin = (c.y - yr).max(0);
            let ymax = (c.y + yr).min(self.height - 1);
            let mut i = (ymin * self.width + x) as usize;
            for _ in ymin..ymax + 1 {
                f(i);
                i += w;
            }
        }
    }
}
