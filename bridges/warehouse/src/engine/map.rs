//! Warehouse maps: the grid size, the delivery points (an explicit list, or the original's
//! generator: row-major over rows 2..H-1, a cell is a point when CPython's
//! `random.Random(layout_seed).uniform(0, 1) <= frequency`), the spawn strategy and the number
//! of co-agents a map suggests. Maps are JSON files (format in the bridge README); the three
//! paper set-ups ship embedded, and `"WxH"` names a generated map of any size.
//!
//! Everything here is validated: a bad file, size or point is an error naming the map and the
//! field, never a panic.

use serde::Deserialize;

use super::mt::PyRandom;

/// Smallest and largest grid side. Orders need rows 2..H-1, so a grid has at least 3 rows.
pub const MIN_WIDTH: i32 = 1;
pub const MIN_HEIGHT: i32 = 3;
pub const MAX_SIDE: i32 = 512;

/// The original's delivery-point seed (`environment.py:61`) and frequency (`delivery_points.py:16`).
pub const LAYOUT_SEED: u64 = 555;
pub const FREQUENCY: f64 = 0.04;

/// Where taxis are deployed (`spawn_strategy.py`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpawnStrategy {
    /// Rows 0 and H-1, every x: 2*W cells (the original's default).
    Location,
    /// Every cell.
    Random,
}

impl SpawnStrategy {
    pub const NAMES: [&'static str; 2] = ["location", "random"];

    pub fn from_name(s: &str) -> Option<SpawnStrategy> {
        match s {
            "location" => Some(SpawnStrategy::Location),
            "random" => Some(SpawnStrategy::Random),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SpawnStrategy::Location => "location",
            SpawnStrategy::Random => "random",
        }
    }

    /// The spawn cells as flat indices `y*W + x`, in the original's order (row-major).
    pub fn cells(self, width: i32, height: i32) -> Vec<u32> {
        let rows: Vec<i32> = match self {
            SpawnStrategy::Location if height > 1 => vec![0, height - 1],
            SpawnStrategy::Location => vec![0],
            SpawnStrategy::Random => (0..height).collect(),
        };
        rows.iter()
            .flat_map(|&y| (0..width).map(move |x| (y * width + x) as u32))
            .collect()
    }
}

/// A loaded, checked map.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    pub name: String,
    pub width: i32,
    pub height: i32,
    /// In the order the scheduler samples from (the generator's row-major order).
    pub delivery_points: Vec<(i32, i32)>,
    /// `Some(seed)` when the points were generated with that seed.
    pub layout_seed: Option<u64>,
    pub frequency: f64,
    pub spawn: SpawnStrategy,
    /// The co-agents (Manhattan taxis besides the learner) the map is meant for.
    pub coagents: usize,
    pub description: String,
}

/// A map problem, naming the map and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapError(pub String);

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MapError {}

/// The shipped maps: the paper's three set-ups (`scenarios/warehouse/maps/`).
pub const SHIPPED: &[(&str, &str)] = &[
    (
        "11x11",
        include_str!("../../../../scenarios/warehouse/maps/11x11.json"),
    ),
    (
        "22x22",
        include_str!("../../../../scenarios/warehouse/maps/22x22.json"),
    ),
    (
        "41x41",
        include_str!("../../../../scenarios/warehouse/maps/41x41.json"),
    ),
];

/// The JSON map file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    width: i64,
    height: i64,
    /// Explicit points `[[x, y], ...]`; absent: generated.
    #[serde(default)]
    delivery_points: Option<Vec<[i64; 2]>>,
    #[serde(default)]
    layout_seed: Option<u64>,
    #[serde(default)]
    delivery_frequency: Option<f64>,
    #[serde(default)]
    spawn: Option<String>,
    #[serde(default)]
    coagents: Option<u64>,
}

/// The original generator: `(H-2)*W` draws, row-major over rows 2..H-1; a cell is a point when
/// its draw is `<= frequency`. May return an empty list (BUG-2: the caller refuses it).
pub fn generate_delivery_points(
    width: i32,
    height: i32,
    seed: u64,
    frequency: f64,
) -> Vec<(i32, i32)> {
    let mut rng = PyRandom::new(seed);
    let mut out = Vec::new();
    for y in 2..height {
        for x in 0..width {
            if rng.uniform(0.0, 1.0) <= frequency {
                out.push((x, y));
            }
        }
    }
    out
}

fn check_side(origin: &str, what: &str, v: i64, min: i32) -> Result<i32, MapError> {
    if v < min as i64 || v > MAX_SIDE as i64 {
        return Err(MapError(format!(
            "{origin}: {what} {v} is outside {min}..={MAX_SIDE}"
        )));
    }
    Ok(v as i32)
}

/// Check delivery points against the grid (BUG-3 fixed: no wrap, no silent out-of-bounds).
pub fn check_points(
    origin: &str,
    width: i32,
    height: i32,
    points: &[[i64; 2]],
) -> Result<Vec<(i32, i32)>, MapError> {
    if points.is_empty() {
        return Err(MapError(format!(
            "{origin}: delivery_points is empty (an order needs a delivery point)"
        )));
    }
    points
        .iter()
        .enumerate()
        .map(|(i, &[x, y])| {
            if x < 0 || y < 0 || x >= width as i64 || y >= height as i64 {
                Err(MapError(format!(
                    "{origin}: delivery point {i} ({x}, {y}) is outside the {width}x{height} grid \
                     (x in 0..{width}, y in 0..{height})"
                )))
            } else {
                Ok((x as i32, y as i32))
            }
        })
        .collect()
}

/// Parse `"WxH"` (e.g. `"30x30"`).
fn parse_size(name: &str) -> Option<(i64, i64)> {
    let (w, h) = name.split_once('x')?;
    if w.is_empty() || h.is_empty() || !w.bytes().chain(h.bytes()).all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((w.parse().ok()?, h.parse().ok()?))
}

impl Map {
    /// The names `load` knows without a file.
    pub fn shipped_names() -> Vec<String> {
        SHIPPED.iter().map(|(n, _)| (*n).to_owned()).collect()
    }

    /// A generated map of `width x height`: seed-555 points, random spawn, no co-agents.
    pub fn generated(width: i64, height: i64, seed: u64) -> Result<Map, MapError> {
        let name = format!("{width}x{height}");
        let w = check_side(&name, "width", width, MIN_WIDTH)?;
        let h = check_side(&name, "height", height, MIN_HEIGHT)?;
        let points = generate_delivery_points(w, h, seed, FREQUENCY);
        if points.is_empty() {
            return Err(empty_layout(&name, seed));
        }
        Ok(Map {
            description: format!("{name}, generated delivery points (seed {seed})"),
            name,
            width: w,
            height: h,
            delivery_points: points,
            layout_seed: Some(seed),
            frequency: FREQUENCY,
            spawn: SpawnStrategy::Random,
            coagents: 0,
        })
    }

    /// A shipped name, a `"WxH"` size, or a path to a JSON map file.
    pub fn load(name: &str) -> Result<Map, MapError> {
        if let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == name) {
            return Map::parse(text, name);
        }
        if let Some((w, h)) = parse_size(name) {
            return Map::generated(w, h, LAYOUT_SEED);
        }
        let path = std::path::Path::new(name);
        if path.extension().is_some_and(|e| e == "json") || path.exists() {
            let text = std::fs::read_to_string(path)
                .map_err(|e| MapError(format!("map file {name}: {e}")))?;
            return Map::parse(&text, name);
        }
        Err(MapError(format!(
            "map `{name}`: not a shipped map ({}), not a size like \"30x30\", and no such file",
            SHIPPED
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        )))
    }

    /// Parse a JSON map; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Map, MapError> {
        let f: MapFile =
            serde_json::from_str(text).map_err(|e| MapError(format!("map {origin}: {e}")))?;
        let w = check_side(origin, "width", f.width, MIN_WIDTH)?;
        let h = check_side(origin, "height", f.height, MIN_HEIGHT)?;
        let frequency = f.delivery_frequency.unwrap_or(FREQUENCY);
        if !(0.0..=1.0).contains(&frequency) {
            return Err(MapError(format!(
                "{origin}: delivery_frequency {frequency} is outside 0..=1"
            )));
        }
        let spawn = match f.spawn.as_deref() {
            None => SpawnStrategy::Random,
            Some(s) => SpawnStrategy::from_name(s).ok_or_else(|| {
                MapError(format!(
                    "{origin}: spawn \"{s}\" is not one of {}",
                    SpawnStrategy::NAMES.join(", ")
                ))
            })?,
        };
        let (points, layout_seed) = match (&f.delivery_points, f.layout_seed) {
            (Some(_), Some(_)) => {
                return Err(MapError(format!(
                    "{origin}: give either delivery_points or layout_seed, not both"
                )));
            }
            (Some(list), None) => (check_points(origin, w, h, list)?, None),
            (None, seed) => {
                let seed = seed.unwrap_or(LAYOUT_SEED);
                let p = generate_delivery_points(w, h, seed, frequency);
                if p.is_empty() {
                    return Err(empty_layout(origin, seed));
                }
                (p, Some(seed))
            }
        };
        let coagents = f.coagents.unwrap_or(0);
        if coagents > super::MAX_TAXIS as u64 - 1 {
            return Err(MapError(format!(
                "{origin}: coagents {coagents} is more than {}",
                super::MAX_TAXIS - 1
            )));
        }
        Ok(Map {
            name: f.name.unwrap_or_else(|| origin.to_owned()),
            description: f.description.unwrap_or_default(),
            width: w,
            height: h,
            delivery_points: points,
            layout_seed,
            frequency,
            spawn,
            coagents: coagents as usize,
        })
    }

    /// The same map with its points regenerated from `seed` (only for generated maps).
    pub fn with_layout_seed(&self, seed: u64) -> Result<Map, MapError> {
        if self.layout_seed.is_none() {
            return Err(MapError(format!(
                "map {}: layout_seed applies only to maps whose delivery points are generated \
                 (this one lists them)",
                self.name
            )));
        }
        let p = generate_delivery_points(self.width, self.height, seed, self.frequency);
        if p.is_empty() {
            return Err(empty_layout(&self.name, seed));
        }
        Ok(Map {
            delivery_points: p,
            layout_seed: Some(seed),
            ..self.clone()
        })
    }
}

fn empty_layout(origin: &str, seed: u64) -> MapError {
    MapError(format!(
        "{origin}: layout seed {seed} generates no delivery point (the original would raise \
         IndexError, BUG-2); give delivery_points or another layout_seed"
    ))
}
