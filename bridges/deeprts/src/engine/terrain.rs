//! The live tile grid of one game: terrain kinds (harvested tiles turn into grass), resources
//! left, and which unit stands where. Searches here never allocate.

use super::map::{Map, TILE_KINDS, TILE_RESOURCES, TileKind};
use super::units::NONE;

/// The 8 neighbours in the fixed order every rule that scans neighbours uses; "the last
/// neighbour" of §1.3 (Attack, Harvest) is the last match in this order.
pub const NEIGHBOURS: [(i32, i32); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

#[derive(Debug, Clone)]
pub struct Terrain {
    pub width: i32,
    pub height: i32,
    /// Each tile's kind. Written only by [`Terrain::reset`] and [`Terrain::set_kind`], which
    /// keep [`Terrain::kind_planes`] in step with it.
    pub kind: Vec<TileKind>,
    /// The kinds one-hot, a plane of `len()` values per kind (code − 1): 1.0 where the tile is
    /// that kind. These are the first planes of the `onehot` observation, which copies them
    /// instead of rebuilding them from `kind` on every step.
    kind_planes: Vec<f32>,
    pub resources: Vec<u16>,
    /// The resource (0 gold, 1 lumber, 2 stone) each tile yields, as it was on the map: the
    /// original keeps a tile's yields after it is depleted.
    pub yields: Vec<u8>,
    /// Unit slot standing on each tile, or [`NONE`].
    pub occupant: Vec<u16>,
    /// Column and row of each tile index (saves a division on hot paths).
    tile_x: Vec<i16>,
    tile_y: Vec<i16>,
}

impl Terrain {
    pub fn new(map: &Map) -> Terrain {
        let n = map.tiles.len();
        let mut t = Terrain {
            width: map.width,
            height: map.height,
            kind: map.tiles.clone(),
            kind_planes: vec![0.0; TILE_KINDS * n],
            resources: vec![0; n],
            yields: map
                .tiles
                .iter()
                .map(|k| k.resource().unwrap_or(0) as u8)
                .collect(),
            occupant: vec![NONE; n],
            tile_x: (0..n).map(|i| (i as i32 % map.width) as i16).collect(),
            tile_y: (0..n).map(|i| (i as i32 / map.width) as i16).collect(),
        };
        t.reset(map);
        t
    }

    pub fn reset(&mut self, map: &Map) {
        self.kind.copy_from_slice(&map.tiles);
        let n = self.kind.len();
        self.kind_planes.fill(0.0);
        for (i, k) in self.kind.iter().enumerate() {
            self.kind_planes[(k.code() as usize - 1) * n + i] = 1.0;
        }
        for (r, k) in self.resources.iter_mut().zip(&self.kind) {
            *r = if k.harvestable() { TILE_RESOURCES } else { 0 };
        }
        self.occupant.fill(NONE);
    }

    /// Turn tile `i` into `kind` (a depleted resource into grass).
    pub fn set_kind(&mut self, i: usize, kind: TileKind) {
        let n = self.kind.len();
        self.kind_planes[(self.kind[i].code() as usize - 1) * n + i] = 0.0;
        self.kind_planes[(kind.code() as usize - 1) * n + i] = 1.0;
        self.kind[i] = kind;
    }

    /// [`Terrain::kind_planes`]: `TILE_KINDS` planes of `len()` values.
    pub fn kind_planes(&self) -> &[f32] {
        &self.kind_planes
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.kind.len()
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.kind.is_empty()
    }

    #[inline]
    pub fn in_bounds(&self, x: i32, y: i32) -> bool {
        x >= 0 && y >= 0 && x < self.width && y < self.height
    }

    #[inline]
    pub fn idx(&self, x: i32, y: i32) -> u16 {
        (y * self.width + x) as u16
    }

    #[inline]
    pub fn xy(&self, idx: u16) -> (i32, i32) {
        (
            self.tile_x[idx as usize] as i32,
            self.tile_y[idx as usize] as i32,
        )
    }

    /// Walkable kind and nobody standing there (the original's `Tile::isWalkable`).
    #[inline]
    pub fn walkable(&self, idx: u16) -> bool {
        self.kind[idx as usize].walkable() && self.occupant[idx as usize] == NONE
    }

    #[inline]
    pub fn walkable_xy(&self, x: i32, y: i32) -> bool {
        self.in_bounds(x, y) && self.walkable(self.idx(x, y))
    }

    #[inline]
    pub fn harvestable(&self, idx: u16) -> bool {
        self.kind[idx as usize].harvestable()
    }

    /// The first tile, scanning square rings of growing radius around (x, y) in reading order,
    /// that satisfies `pred` (the original's breadth-first `find_first_*_tile` searches).
    pub fn ring_search(&self, x: i32, y: i32, pred: impl Fn(u16) -> bool) -> Option<u16> {
        let max_r = self.width.max(self.height);
        for r in 1..=max_r {
            for yy in (y - r)..=(y + r) {
                let edge_row = yy == y - r || yy == y + r;
                let mut xx = x - r;
                while xx <= x + r {
                    if self.in_bounds(xx, yy) {
                        let i = self.idx(xx, yy);
                        if pred(i) {
                            return Some(i);
                        }
                    }
                    xx += if edge_row { 1 } else { 2 * r };
                }
            }
        }
        None
    }

    /// Nearest walkable tile around (x, y), (x, y) itself excluded.
    pub fn first_walkable_near(&self, x: i32, y: i32) -> Option<u16> {
        self.ring_search(x, y, |i| self.walkable(i))
    }

    /// Nearest harvestable tile around (x, y), (x, y) itself excluded.
    pub fn first_harvestable_near(&self, x: i32, y: i32) -> Option<u16> {
        self.ring_search(x, y, |i| self.harvestable(i))
    }

    /// The last neighbour of (x, y) in [`NEIGHBOURS`] order satisfying `pred`.
    pub fn last_neighbour(&self, x: i32, y: i32, pred: impl Fn(u16) -> bool) -> Option<u16> {
        let mut found = None;
        for (dx, dy) in NEIGHBOURS {
            let (nx, ny) = (x + dx, y + dy);
            if self.in_bounds(nx, ny) {
                let i = self.idx(nx, ny);
                if pred(i) {
                    found = Some(i);
                }
            }
        }
        found
    }
}
