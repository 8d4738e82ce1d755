//! Tiles and maps: the tile kinds and their properties, the Tiled-style JSON format with its
//! tile-id ranges (docs/games.md §1.5), validation that names the file and the cell, and the maps
//! this project authored (embedded, so the plugin works from any directory).

use std::fmt;

/// Tile kinds with the original's observation codes (`Constants::TypeToID`, §1.6 channel 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum TileKind {
    Spawn = 1,
    Grass = 2,
    Wall = 3,
    Desert = 4,
    Water = 5,
    Lumber = 6,
    Gold = 7,
    Stone = 8,
    Lava = 9,
}

/// Number of [`TileKind`]s (codes 1..=`TILE_KINDS`).
pub const TILE_KINDS: usize = 9;

/// Resources a harvestable tile holds before it turns into grass (§1.5).
pub const TILE_RESOURCES: u16 = 1000;

impl TileKind {
    pub const ALL: [TileKind; 9] = [
        TileKind::Spawn,
        TileKind::Grass,
        TileKind::Wall,
        TileKind::Desert,
        TileKind::Water,
        TileKind::Lumber,
        TileKind::Gold,
        TileKind::Stone,
        TileKind::Lava,
    ];

    /// Observation code 1..=9.
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// Classify an engine tile id (`gid - 1`) by the ranges of §1.5.
    pub fn from_tile_id(id: i64) -> Option<TileKind> {
        Some(match id {
            16 => TileKind::Spawn,
            17..=87 => TileKind::Wall,
            88..=101 => TileKind::Gold,
            102..=141 => TileKind::Lumber,
            142..=179 => TileKind::Stone,
            180..=205 | 334..=355 => TileKind::Desert,
            238..=269 | 356..=371 => TileKind::Grass,
            300..=333 => TileKind::Water,
            372 => TileKind::Lava,
            _ => return None,
        })
    }

    /// The gid our own map files use for this kind (the gids of §1.5's shipped-maps table).
    pub const fn gid(self) -> u32 {
        match self {
            TileKind::Spawn => 17,
            TileKind::Grass => 270,
            TileKind::Wall => 52,
            TileKind::Desert => 335,
            TileKind::Water => 334,
            TileKind::Lumber => 142,
            TileKind::Gold => 102,
            TileKind::Stone => 150,
            TileKind::Lava => 373,
        }
    }

    /// Walkable kinds: Grass, Desert, Lava. Spawn is blocked although units are placed on it.
    pub const fn walkable(self) -> bool {
        matches!(self, TileKind::Grass | TileKind::Desert | TileKind::Lava)
    }

    /// The walk modifier of the tile being left (§1.2, [`super::GameConfig::walk_interval`]),
    /// in halves so the engine stays in integers: the original's `tile_properties.json` gives
    /// Grass 1.0, Desert and Lava 0.5, and every other kind 0 (a unit on its Spawn tile leaves
    /// it without waiting).
    pub const fn walk_halves(self) -> u32 {
        match self {
            TileKind::Grass => 2,
            TileKind::Desert | TileKind::Lava => 1,
            _ => 0,
        }
    }

    pub const fn harvestable(self) -> bool {
        matches!(self, TileKind::Gold | TileKind::Lumber | TileKind::Stone)
    }

    /// 0 gold, 1 lumber, 2 stone.
    pub const fn resource(self) -> Option<usize> {
        match self {
            TileKind::Gold => Some(0),
            TileKind::Lumber => Some(1),
            TileKind::Stone => Some(2),
            _ => None,
        }
    }

    /// The character [`Map::from_ascii`] reads.
    pub const fn ascii(self) -> char {
        match self {
            TileKind::Spawn => 'P',
            TileKind::Grass => '.',
            TileKind::Wall => '#',
            TileKind::Desert => 'd',
            TileKind::Water => '~',
            TileKind::Lumber => 'L',
            TileKind::Gold => 'G',
            TileKind::Stone => 'S',
            TileKind::Lava => 'x',
        }
    }

    pub fn from_ascii(c: char) -> Option<TileKind> {
        TileKind::ALL.into_iter().find(|k| k.ascii() == c)
    }
}

/// A refused map: the message names the map (file or built-in name) and what is wrong where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapError(pub String);

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MapError {}

/// Largest side we accept; keeps tile indices in `u16` with room to spare.
pub const MAX_SIDE: i32 = 128;

/// A validated map: terrain in row-major order (y outer) and the spawn tiles in reading order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Map {
    pub name: String,
    pub width: i32,
    pub height: i32,
    pub tiles: Vec<TileKind>,
    /// Spawn tiles in reading order; index = player slot (§1.5).
    pub spawns: Vec<(i32, i32)>,
}

/// The maps this project authored, by name, as Tiled JSON.
pub const BUILTIN_MAPS: [(&str, &str); 5] = [
    (
        "10x10-2p",
        include_str!("../../../../scenarios/deeprts/maps/10x10-2p.json"),
    ),
    (
        "15x15-2p",
        include_str!("../../../../scenarios/deeprts/maps/15x15-2p.json"),
    ),
    (
        "15x15-2p-lava",
        include_str!("../../../../scenarios/deeprts/maps/15x15-2p-lava.json"),
    ),
    (
        "21x21-lava-maze",
        include_str!("../../../../scenarios/deeprts/maps/21x21-lava-maze.json"),
    ),
    (
        "21x21-lava-maze-narrow",
        include_str!("../../../../scenarios/deeprts/maps/21x21-lava-maze-narrow.json"),
    ),
];

impl Map {
    /// Names of the built-in maps.
    pub fn builtin_names() -> Vec<String> {
        BUILTIN_MAPS.iter().map(|(n, _)| (*n).to_owned()).collect()
    }

    /// A built-in map by name.
    pub fn builtin(name: &str) -> Option<Result<Map, MapError>> {
        BUILTIN_MAPS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| Map::parse_tiled(&format!("built-in map `{n}`"), text))
    }

    /// A built-in map name, or else a path to a Tiled JSON file.
    pub fn load(spec: &str) -> Result<Map, MapError> {
        if let Some(m) = Map::builtin(spec) {
            return m;
        }
        let text = std::fs::read_to_string(spec).map_err(|e| {
            MapError(format!(
                "map `{spec}`: not a built-in map ({}) and not a readable file: {e}",
                Map::builtin_names().join(", ")
            ))
        })?;
        Map::parse_tiled(&format!("map file `{spec}`"), &text)
    }

    /// Parse and validate Tiled JSON; `label` names the input in every error.
    pub fn parse_tiled(label: &str, text: &str) -> Result<Map, MapError> {
        let err = |msg: String| MapError(format!("{label}: {msg}"));
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err(format!("not valid JSON: {e}")))?;
        let side = |key: &str, obj: &serde_json::Value, at: &str| -> Result<i32, MapError> {
            let n = obj
                .get(key)
                .and_then(serde_json::Value::as_i64)
                .ok_or_else(|| err(format!("{at}`{key}` is missing or not an integer")))?;
            if !(1..=MAX_SIDE as i64).contains(&n) {
                return Err(err(format!("{at}`{key}` = {n} is outside 1..={MAX_SIDE}")));
            }
            Ok(n as i32)
        };
        let width = side("width", &v, "")?;
        let height = side("height", &v, "")?;
        let layer = v
            .get("layers")
            .and_then(serde_json::Value::as_array)
            .and_then(|l| l.first())
            .ok_or_else(|| err("`layers[0]` is missing (need a tile layer)".into()))?;
        for key in ["width", "height"] {
            if layer.get(key).is_some() {
                let n = side(key, layer, "layers[0].")?;
                let want = if key == "width" { width } else { height };
                if n != want {
                    return Err(err(format!(
                        "layers[0].{key} = {n} does not match the map's {key} {want}"
                    )));
                }
            }
        }
        let data = layer
            .get("data")
            .and_then(serde_json::Value::as_array)
            .ok_or_else(|| err("`layers[0].data` is missing or not an array of gids".into()))?;
        let cells = (width * height) as usize;
        if data.len() != cells {
            return Err(err(format!(
                "layers[0].data has {} cells but width {width} × height {height} = {cells}",
                data.len()
            )));
        }
        let mut tiles = Vec::with_capacity(cells);
        for (i, g) in data.iter().enumerate() {
            let (x, y) = (i as i32 % width, i as i32 / width);
            let gid = g.as_i64().ok_or_else(|| {
                err(format!(
                    "cell (x {x}, y {y}) holds {g}, which is not an integer gid"
                ))
            })?;
            let kind = TileKind::from_tile_id(gid - 1).ok_or_else(|| {
                err(format!(
                    "cell (x {x}, y {y}) has gid {gid} (tile id {}), which is in no known \
                     tile-id range (spawn 16, wall 17-87, gold 88-101, lumber 102-141, stone \
                     142-179, desert 180-205/334-355, grass 238-269/356-371, water 300-333, \
                     lava 372)",
                    gid - 1
                ))
            })?;
            tiles.push(kind);
        }
        Map::from_tiles(label, width, height, tiles)
    }

    /// A map from rows of [`TileKind::ascii`] characters (for tests and quick experiments).
    pub fn from_ascii(name: &str, rows: &[&str]) -> Result<Map, MapError> {
        let height = rows.len() as i32;
        let width = rows.first().map_or(0, |r| r.chars().count()) as i32;
        if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
            return Err(MapError(format!(
                "{name}: size {width}x{height} is out of range"
            )));
        }
        let mut tiles = Vec::new();
        for (y, row) in rows.iter().enumerate() {
            if row.chars().count() as i32 != width {
                return Err(MapError(format!("{name}: row {y} is not {width} wide")));
            }
            for (x, c) in row.chars().enumerate() {
                tiles.push(TileKind::from_ascii(c).ok_or_else(|| {
                    MapError(format!(
                        "{name}: cell (x {x}, y {y}) has unknown character {c:?}"
                    ))
                })?);
            }
        }
        Map::from_tiles(name, width, height, tiles)
    }

    fn from_tiles(
        label: &str,
        width: i32,
        height: i32,
        tiles: Vec<TileKind>,
    ) -> Result<Map, MapError> {
        let spawns: Vec<(i32, i32)> = tiles
            .iter()
            .enumerate()
            .filter(|(_, k)| **k == TileKind::Spawn)
            .map(|(i, _)| (i as i32 % width, i as i32 / width))
            .collect();
        if spawns.is_empty() {
            return Err(MapError(format!(
                "{label}: no spawn tile (gid 17 / tile id 16); a map needs one per player"
            )));
        }
        Ok(Map {
            name: label.to_owned(),
            width,
            height,
            tiles,
            spawns,
        })
    }

    pub fn kind(&self, x: i32, y: i32) -> TileKind {
        self.tiles[(y * self.width + x) as usize]
    }

    /// The map as Tiled JSON (gids from [`TileKind::gid`]), one data row per line. The tile size
    /// is written at the top level (Tiled) and in `tilesets[0]`, where the original's `Map`
    /// reads it (it throws without it).
    pub fn to_tiled_json(&self) -> String {
        let rows: Vec<String> = self
            .tiles
            .chunks(self.width as usize)
            .map(|r| {
                r.iter()
                    .map(|k| k.gid().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect();
        format!(
            "{{\n  \"width\": {w}, \"height\": {h}, \"tilewidth\": 32, \"tileheight\": 32,\n  \
             \"orientation\": \"orthogonal\", \"type\": \"map\",\n  \"layers\": [{{\n    \
             \"name\": \"terrain\", \"type\": \"tilelayer\", \"width\": {w}, \"height\": {h},\n    \
             \"data\": [\n      {data}\n    ]\n  }}],\n  \"tilesets\": [{{\"firstgid\": 1, \
             \"name\": \"deeprts\", \"tilewidth\": 32, \"tileheight\": 32}}]\n}}\n",
            w = self.width,
            h = self.height,
            data = rows.join(",\n      ")
        )
    }

    /// The map as rows of [`TileKind::ascii`] characters.
    pub fn to_ascii(&self) -> Vec<String> {
        self.tiles
            .chunks(self.width as usize)
            .map(|r| r.iter().map(|k| k.ascii()).collect())
            .collect()
    }
}
