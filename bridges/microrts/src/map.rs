//! Map files in the engine's XML format (spec §2 "Map XML"), and the maps this crate embeds.
//!
//! `<rts.PhysicalGameState width= height=>` holds `<terrain>` (a row-major 0/1 string, 1 =
//! wall), `<players><rts.Player ID resources/>` and `<units><rts.units.Unit type ID player x y
//! resources hitpoints/>`. Every error names the file and the element or attribute at fault.

use crate::units::{TypeId, UnitTypeTable};

/// One unit as a map places it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapUnit {
    pub type_id: TypeId,
    pub id: i64,
    pub player: i32,
    pub x: i32,
    pub y: i32,
    pub resources: i32,
    pub hitpoints: i32,
}

/// A parsed map: the initial physical game state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Map {
    pub name: String,
    pub width: i32,
    pub height: i32,
    /// `true` = wall, indexed `y * width + x`.
    pub walls: Vec<bool>,
    /// Starting resources of players 0 and 1.
    pub resources: [i32; 2],
    pub units: Vec<MapUnit>,
}

/// Maps authored for this crate (scenarios/microrts/maps), by name.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "bases8x8",
        include_str!("../../../scenarios/microrts/maps/bases8x8.xml"),
    ),
    (
        "bases10x10",
        include_str!("../../../scenarios/microrts/maps/bases10x10.xml"),
    ),
    (
        "bases12x12walls",
        include_str!("../../../scenarios/microrts/maps/bases12x12walls.xml"),
    ),
    (
        "bases16x16",
        include_str!("../../../scenarios/microrts/maps/bases16x16.xml"),
    ),
];

/// The default map.
pub const DEFAULT_MAP: &str = "bases8x8";

/// Largest side accepted (the planes and masks are sized from it).
pub const MAX_SIDE: i32 = 128;

impl Map {
    /// A built-in map by name, or a map file by path.
    pub fn load(name_or_path: &str, utt: &UnitTypeTable) -> Result<Map, String> {
        if let Some((name, xml)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Map::parse(xml, name, utt);
        }
        let path = std::path::Path::new(name_or_path);
        if !path.exists() {
            let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            return Err(format!(
                "map `{name_or_path}`: no such built-in map or file (built-in: {})",
                names.join(", ")
            ));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("map file {}: {e}", path.display()))?;
        Map::parse(&text, &path.display().to_string(), utt)
    }

    /// Parse `xml`; `origin` names the file in errors.
    pub fn parse(xml: &str, origin: &str, utt: &UnitTypeTable) -> Result<Map, String> {
        let err = |what: String| format!("map file {origin}: {what}");
        let doc = roxmltree::Document::parse(xml).map_err(|e| err(format!("not XML: {e}")))?;
        let root = doc.root_element();
        if root.tag_name().name() != "rts.PhysicalGameState" {
            return Err(err(format!(
                "root element is <{}>, expected <rts.PhysicalGameState>",
                root.tag_name().name()
            )));
        }
        let width = int_attr(&root, "width").map_err(err)?;
        let height = int_attr(&root, "height").map_err(err)?;
        if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
            return Err(err(format!(
                "<rts.PhysicalGameState> size {width}x{height} is outside 1..={MAX_SIDE}"
            )));
        }
        let child = |name: &str| root.children().find(|c| c.has_tag_name(name));
        let terrain = child("terrain").ok_or_else(|| err("missing <terrain>".into()))?;
        let text: String = terrain
            .text()
            .unwrap_or("")
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        if text.len() != (width * height) as usize {
            return Err(err(format!(
                "<terrain> has {} cells, expected {width}x{height} = {}",
                text.len(),
                width * height
            )));
        }
        let mut walls = Vec::with_capacity(text.len());
        for (i, c) in text.chars().enumerate() {
            match c {
                '0' => walls.push(false),
                '1' => walls.push(true),
                _ => {
                    return Err(err(format!(
                        "<terrain> cell ({}, {}) is `{c}`, expected 0 or 1",
                        i as i32 % width,
                        i as i32 / width
                    )));
                }
            }
        }
        let mut resources = [0; 2];
        let players = child("players").ok_or_else(|| err("missing <players>".into()))?;
        let mut seen = [false; 2];
        for p in players.children().filter(|c| c.is_element()) {
            let id = int_attr(&p, "ID").map_err(err)?;
            if !(0..2).contains(&id) {
                return Err(err(format!(
                    "<rts.Player ID=\"{id}\">: only players 0 and 1 are supported"
                )));
            }
            resources[id as usize] = int_attr(&p, "resources").map_err(err)?;
            seen[id as usize] = true;
        }
        if seen != [true, true] {
            return Err(err("<players> must list players 0 and 1".into()));
        }
        let mut units = Vec::new();
        if let Some(us) = child("units") {
            for u in us.children().filter(|c| c.is_element()) {
                let unit = parse_unit(&u, utt, width, height).map_err(err)?;
                if walls[(unit.y * width + unit.x) as usize] {
                    return Err(err(format!(
                        "unit ID {} stands on a wall at ({}, {})",
                        unit.id, unit.x, unit.y
                    )));
                }
                if units
                    .iter()
                    .any(|o: &MapUnit| o.id == unit.id || (o.x == unit.x && o.y == unit.y))
                {
                    return Err(err(format!(
                        "unit ID {} at ({}, {}) repeats an ID or a cell",
                        unit.id, unit.x, unit.y
                    )));
                }
                units.push(unit);
            }
        }
        Ok(Map {
            name: origin.to_owned(),
            width,
            height,
            walls,
            resources,
            units,
        })
    }
}

fn parse_unit(
    u: &roxmltree::Node<'_, '_>,
    utt: &UnitTypeTable,
    width: i32,
    height: i32,
) -> Result<MapUnit, String> {
    let ty = u
        .attribute("type")
        .ok_or_else(|| format!("<{}> lacks attribute `type`", u.tag_name().name()))?;
    let type_id = utt.by_name(ty).ok_or_else(|| {
        format!(
            "<{}> type=\"{ty}\" is not a unit type (known: {})",
            u.tag_name().name(),
            crate::units::TYPE_NAMES.join(", ")
        )
    })?;
    let id = int_attr(u, "ID")? as i64;
    let player = int_attr(u, "player")?;
    let x = int_attr(u, "x")?;
    let y = int_attr(u, "y")?;
    let resources = int_attr(u, "resources")?;
    let hitpoints = int_attr(u, "hitpoints")?;
    let at = format!("unit ID {id} ({ty})");
    if !(0..width).contains(&x) || !(0..height).contains(&y) {
        return Err(format!("{at}: position ({x}, {y}) is off the map"));
    }
    let is_resource = utt.get(type_id).is_resource;
    if is_resource != (player == -1) || !(-1..2).contains(&player) {
        return Err(format!(
            "{at}: player {player} (resources belong to -1, other units to 0 or 1)"
        ));
    }
    if hitpoints < 1 || resources < 0 {
        return Err(format!(
            "{at}: hitpoints {hitpoints} must be >= 1 and resources {resources} >= 0"
        ));
    }
    Ok(MapUnit {
        type_id,
        id,
        player,
        x,
        y,
        resources,
        hitpoints,
    })
}

fn int_attr(n: &roxmltree::Node<'_, '_>, name: &str) -> Result<i32, String> {
    let v = n
        .attribute(name)
        .ok_or_else(|| format!("<{}> lacks attribute `{name}`", n.tag_name().name()))?;
    v.trim().parse::<i32>().map_err(|_| {
        format!(
            "<{}> attribute {name}=\"{v}\" is not an integer",
            n.tag_name().name()
        )
    })
}
