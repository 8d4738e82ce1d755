//! The map: a `W x H` grid whose columns x = 0 and x = W-1 are the two "goal" (spawn)
//! columns and whose middle column(s) are "mid" (docs/games.md 2.1; `Game.setup_environment`).
//!
//! The original has no other terrain, so a map is just its size. Sizes come from a name
//! (`"30x11"`), any `"<W>x<H>"` string, or a small JSON map file `{"width": W, "height": H}`.

use std::fmt;

/// Named sizes: the 2017 original's 30x11, the Nov 2017 config's 24x24, 11x11 (the smallest
/// gym id), and the seed paper's 12x11, 22x22, 40x30 and 64x64 (docs/games.md section 5).
pub const NAMED_MAPS: &[(&str, u16, u16)] = &[
    ("30x11", 30, 11),
    ("24x24", 24, 24),
    ("11x11", 11, 11),
    ("12x11", 12, 11),
    ("22x22", 22, 22),
    ("40x30", 40, 30),
    ("64x64", 64, 64),
];

/// Widths below 4 leave no buildable column between the goals and the mid column.
pub const MIN_WIDTH: u16 = 4;
pub const MAX_WIDTH: u16 = 128;
/// A cursor needs at least two rows to have a legal vertical move.
pub const MIN_HEIGHT: u16 = 2;
pub const MAX_HEIGHT: u16 = 128;

/// A validated map size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapSize {
    pub width: u16,
    pub height: u16,
}

/// Why a size or a map file is refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapError(pub String);

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MapError {}

impl MapSize {
    /// The original's default, 30 x 11.
    pub const DEFAULT: MapSize = MapSize {
        width: 30,
        height: 11,
    };

    /// Check `width` and `height` against the supported ranges.
    pub fn new(width: i64, height: i64) -> Result<MapSize, MapError> {
        let w_ok = (MIN_WIDTH as i64..=MAX_WIDTH as i64).contains(&width);
        let h_ok = (MIN_HEIGHT as i64..=MAX_HEIGHT as i64).contains(&height);
        if !w_ok {
            return Err(MapError(format!(
                "map width {width} is outside {MIN_WIDTH}..={MAX_WIDTH}"
            )));
        }
        if !h_ok {
            return Err(MapError(format!(
                "map height {height} is outside {MIN_HEIGHT}..={MAX_HEIGHT}"
            )));
        }
        Ok(MapSize {
            width: width as u16,
            height: height as u16,
        })
    }

    /// A named size or a `"<W>x<H>"` string; `None` if `name` has neither form.
    pub fn from_name(name: &str) -> Option<Result<MapSize, MapError>> {
        if let Some(&(_, w, h)) = NAMED_MAPS.iter().find(|(n, _, _)| *n == name) {
            return Some(Ok(MapSize {
                width: w,
                height: h,
            }));
        }
        let (w, h) = name.split_once('x')?;
        let (w, h) = (w.parse::<i64>().ok()?, h.parse::<i64>().ok()?);
        Some(MapSize::new(w, h).map_err(|e| MapError(format!("map `{name}`: {e}"))))
    }

    /// Parse the text of a map file named `file`: a JSON object with integer `width` and
    /// `height` and optionally a `name` string; nothing else.
    pub fn from_file_text(file: &str, text: &str) -> Result<MapSize, MapError> {
        let err = |what: String| MapError(format!("map file `{file}`: {what}"));
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err(format!("not JSON: {e}")))?;
        let obj = v
            .as_object()
            .ok_or_else(|| err("the top level must be an object".into()))?;
        if let Some(k) = obj
            .keys()
            .find(|k| !["width", "height", "name"].contains(&k.as_str()))
        {
            return Err(err(format!(
                "unknown field `{k}` (known: width, height, name)"
            )));
        }
        let int = |field: &str| -> Result<i64, MapError> {
            match obj.get(field) {
                None => Err(err(format!("field `{field}` is missing"))),
                Some(x) => x
                    .as_i64()
                    .ok_or_else(|| err(format!("field `{field}` = {x} is not an integer"))),
            }
        };
        if let Some(n) = obj.get("name")
            && !n.is_string()
        {
            return Err(err(format!("field `name` = {n} is not a string")));
        }
        MapSize::new(int("width")?, int("height")?).map_err(|e| err(e.0))
    }

    /// Resolve the `map` option: a name, a `"<W>x<H>"` string, or a path to a map file.
    pub fn resolve(map: &str) -> Result<MapSize, MapError> {
        if let Some(r) = MapSize::from_name(map) {
            return r;
        }
        let looks_like_file = map.ends_with(".json") || map.contains('/');
        if !looks_like_file {
            let names: Vec<&str> = NAMED_MAPS.iter().map(|(n, _, _)| *n).collect();
            return Err(MapError(format!(
                "unknown map `{map}` (named maps: {}; or \"<W>x<H>\", or a .json map file)",
                names.join(", ")
            )));
        }
        let text = std::fs::read_to_string(map)
            .map_err(|e| MapError(format!("map file `{map}`: cannot read it: {e}")))?;
        MapSize::from_file_text(map, &text)
    }

    /// The mid column(s) `(lo, hi)`: `W/2 - 1` and `W/2` for even W, `floor(W/2)` for odd.
    pub fn mid_columns(self) -> (i32, i32) {
        let w = self.width as i32;
        if w % 2 == 0 {
            (w / 2 - 1, w / 2)
        } else {
            (w / 2, w / 2)
        }
    }

    pub fn cells(self) -> usize {
        self.width as usize * self.height as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_sizes_and_files() {
        assert_eq!(MapSize::resolve("30x11").unwrap(), MapSize::DEFAULT);
        assert_eq!(
            MapSize::resolve("17x9").unwrap(),
            MapSize {
                width: 17,
                height: 9
            }
        );
        let e = MapSize::resolve("3x11").unwrap_err().0;
        assert!(e.contains("width 3"), "{e}");
        let e = MapSize::resolve("huge").unwrap_err().0;
        assert!(
            e.contains("unknown map `huge`") && e.contains("64x64"),
            "{e}"
        );
        let e = MapSize::from_file_text("m.json", r#"{"width": 12}"#)
            .unwrap_err()
            .0;
        assert!(
            e.contains("m.json") && e.contains("`height` is missing"),
            "{e}"
        );
        let e = MapSize::from_file_text("m.json", r#"{"width": 12, "height": "x"}"#)
            .unwrap_err()
            .0;
        assert!(e.contains("`height` = \"x\""), "{e}");
        let e = MapSize::from_file_text("m.json", r#"{"width": 12, "height": 1}"#)
            .unwrap_err()
            .0;
        assert!(e.contains("m.json") && e.contains("height 1"), "{e}");
        let e = MapSize::from_file_text("m.json", r#"{"width": 12, "height": 5, "w": 1}"#)
            .unwrap_err()
            .0;
        assert!(e.contains("unknown field `w`"), "{e}");
        let e = MapSize::resolve("/nonexistent/dir/m.json").unwrap_err().0;
        assert!(e.contains("cannot read"), "{e}");
    }

    #[test]
    fn mid_columns_follow_the_original() {
        assert_eq!(MapSize::DEFAULT.mid_columns(), (14, 15));
        assert_eq!(MapSize::new(11, 11).unwrap().mid_columns(), (5, 5));
    }
}
