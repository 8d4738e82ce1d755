//! Map files: a fixed starting position in a small line format (see the crate README).
//!
//! ```text
//! # comment
//! size 20 20                 # width height (first line that is not a comment), 4..=64
//! resource 0 200             # player amount
//! unit 0 base 3 3            # player type x y [hp]
//! wall 10 10                 # an impassable cell
//! wall 5 8 7 8               # a rectangle of walls (x0 y0 x1 y1, inclusive)
//! ```

use crate::geom::{Coord, PointF};
use crate::mapgen::MapSpec;
use crate::units::UnitType;

const MAX_SIZE: i32 = 64;
const MIN_SIZE: i32 = 4;
const MAX_RESOURCE: i32 = 1_000_000;

fn err(name: &str, line: usize, msg: impl std::fmt::Display) -> String {
    format!("map file `{name}`, line {line}: {msg}")
}

fn num<T: std::str::FromStr>(
    name: &str,
    line: usize,
    field: &str,
    s: Option<&str>,
) -> Result<T, String> {
    let s = s.ok_or_else(|| err(name, line, format!("missing {field}")))?;
    s.parse()
        .map_err(|_| err(name, line, format!("{field} `{s}` is not a valid number")))
}

/// Parse a map file's text; `name` is used in error messages.
pub fn parse(name: &str, text: &str) -> Result<MapSpec, String> {
    let mut spec: Option<MapSpec> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let body = raw.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        let mut f = body.split_whitespace();
        let key = f.next().unwrap_or("");
        if key == "size" {
            if spec.is_some() {
                return Err(err(name, line, "`size` given twice"));
            }
            let w: i32 = num(name, line, "width", f.next())?;
            let h: i32 = num(name, line, "height", f.next())?;
            if !(MIN_SIZE..=MAX_SIZE).contains(&w) || !(MIN_SIZE..=MAX_SIZE).contains(&h) {
                return Err(err(
                    name,
                    line,
                    format!("size {w}x{h} is outside {MIN_SIZE}..={MAX_SIZE}"),
                ));
            }
            spec = Some(MapSpec::new(w, h));
            continue;
        }
        let Some(s) = spec.as_mut() else {
            return Err(err(
                name,
                line,
                "the first entry must be `size WIDTH HEIGHT`",
            ));
        };
        let player = |v: Option<&str>| -> Result<u8, String> {
            let p: i64 = num(name, line, "player", v)?;
            if p == 0 || p == 1 {
                Ok(p as u8)
            } else {
                Err(err(name, line, format!("player {p} is not 0 or 1")))
            }
        };
        let in_map = |x: i32, y: i32| -> Result<(), String> {
            if x < 0 || y < 0 || x >= s.width || y >= s.height {
                Err(err(
                    name,
                    line,
                    format!(
                        "cell ({x}, {y}) is outside the {}x{} map",
                        s.width, s.height
                    ),
                ))
            } else {
                Ok(())
            }
        };
        match key {
            "resource" => {
                let p = player(f.next())?;
                let amount: i32 = num(name, line, "amount", f.next())?;
                if !(0..=MAX_RESOURCE).contains(&amount) {
                    return Err(err(
                        name,
                        line,
                        format!("resource {amount} is outside 0..={MAX_RESOURCE}"),
                    ));
                }
                s.resource[p as usize] = amount;
            }
            "unit" => {
                let p = player(f.next())?;
                let tname = f
                    .next()
                    .ok_or_else(|| err(name, line, "missing unit type"))?;
                let ty = UnitType::from_name(tname).ok_or_else(|| {
                    err(name, line, format!(
                        "unknown unit type `{tname}` (valid: resource, worker, melee, range, barracks, base)"
                    ))
                })?;
                let x: f32 = num(name, line, "x", f.next())?;
                let y: f32 = num(name, line, "y", f.next())?;
                if !x.is_finite() || !y.is_finite() {
                    return Err(err(name, line, "position must be finite"));
                }
                let c = PointF::new(x, y).to_coord();
                in_map(c.x, c.y)?;
                if x < -0.5 || y < -0.5 {
                    return Err(err(
                        name,
                        line,
                        format!("position ({x}, {y}) is outside the map"),
                    ));
                }
                let hp = match f.next() {
                    None => None,
                    Some(v) => {
                        let hp: i32 = num(name, line, "hp", Some(v))?;
                        if hp < 1 || hp > ty.stats().hp {
                            return Err(err(
                                name,
                                line,
                                format!("hp {hp} is outside 1..={} for a {tname}", ty.stats().hp),
                            ));
                        }
                        Some(hp)
                    }
                };
                s.units.push((p, ty, PointF::new(x, y), hp));
            }
            "wall" => {
                let x0: i32 = num(name, line, "x", f.next())?;
                let y0: i32 = num(name, line, "y", f.next())?;
                in_map(x0, y0)?;
                let (x1, y1) = match f.next() {
                    None => (x0, y0),
                    Some(v) => {
                        let x1: i32 = num(name, line, "x1", Some(v))?;
                        let y1: i32 = num(name, line, "y1", f.next())?;
                        in_map(x1, y1)?;
                        (x1, y1)
                    }
                };
                for x in x0.min(x1)..=x0.max(x1) {
                    for y in y0.min(y1)..=y0.max(y1) {
                        s.walls.push(Coord::new(x, y));
                    }
                }
            }
            other => {
                return Err(err(
                    name,
                    line,
                    format!("unknown entry `{other}` (valid: size, resource, unit, wall)"),
                ));
            }
        }
        if let Some(extra) = f.next() {
            return Err(err(
                name,
                line,
                format!("unexpected `{extra}` at the end of the line"),
            ));
        }
    }
    let spec = spec.ok_or_else(|| format!("map file `{name}`: empty (no `size` line)"))?;
    check_overlaps(name, &spec)?;
    Ok(spec)
}

/// Units must not overlap (closer than 0.5) nor stand on walls.
fn check_overlaps(name: &str, s: &MapSpec) -> Result<(), String> {
    for (i, &(_, ta, a, _)) in s.units.iter().enumerate() {
        if s.walls.contains(&a.to_coord()) {
            return Err(format!(
                "map file `{name}`: the {} at ({}, {}) stands on a wall",
                ta.name(),
                a.x,
                a.y
            ));
        }
        for &(_, tb, b, _) in &s.units[..i] {
            if a.l2_sqr(b) < 0.25 {
                return Err(format!(
                    "map file `{name}`: the {} at ({}, {}) overlaps the {} at ({}, {}) (units need 0.5 apart)",
                    ta.name(),
                    a.x,
                    a.y,
                    tb.name(),
                    b.x,
                    b.y
                ));
            }
        }
    }
    Ok(())
}

/// Read and parse a map file.
pub fn load(path: &str) -> Result<MapSpec, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("map file `{path}`: {e}"))?;
    parse(path, &text)
}
