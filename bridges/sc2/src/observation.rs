//! The observation adapter: SC2 observations -> PySC2-style planes `[C, R, R]` (u8) and a
//! small vector (docs/sc2.md §2.5).
//!
//! In the feature-layer interface the planes are decoded from `ObservationFeatureLayer`
//! (`renders` for the screen, `minimap_renders` for the minimap); in the raw interface they are
//! rasterised from `raw_data.units` over the playable area (screen and minimap then show the same
//! area). Categorical layers are one-hot; every value is within [0, 255].

use crate::proto::{ImageData, Observation, Unit};

/// Plane names, in channel order.
pub const PLANES: &[&str] = &[
    "screen_player_relative_self",
    "screen_player_relative_ally",
    "screen_player_relative_neutral",
    "screen_player_relative_enemy",
    "screen_selected",
    "screen_visible",
    "screen_unit_type_clamped",
    "screen_hit_points_ratio",
    "screen_unit_density",
    "minimap_player_relative_self",
    "minimap_player_relative_ally",
    "minimap_player_relative_neutral",
    "minimap_player_relative_enemy",
    "minimap_selected",
    "minimap_visible",
    "minimap_camera",
];

pub const CH_SELF: usize = 0;
pub const CH_NEUTRAL: usize = 2;
pub const CH_ENEMY: usize = 3;
pub const CH_SELECTED: usize = 4;
const MINIMAP: usize = 9;

/// Vector feature names with their bounds.
pub const VECTOR: &[(&str, f32, f32)] = &[
    ("game_loop", 0.0, 1e9),
    ("minerals", 0.0, 1e9),
    ("vespene", 0.0, 1e9),
    ("food_used", 0.0, 1e4),
    ("food_cap", 0.0, 1e4),
    ("army_count", 0.0, 1e6),
    ("score", -1e9, 1e9),
    ("selected_pixels", 0.0, 1e6),
];

/// Read pixel `(x, y)` of a layer scaled to `r x r` (nearest neighbour); 1-, 8-, 16- and 32-bit
/// layers as the API encodes them (1-bit MSB first, wider little-endian).
pub fn pixel(img: &ImageData, r: usize, x: usize, y: usize) -> i32 {
    let Some(size) = img.size else { return 0 };
    let (w, h) = (
        size.x.unwrap_or(0).max(0) as usize,
        size.y.unwrap_or(0).max(0) as usize,
    );
    if w == 0 || h == 0 {
        return 0;
    }
    let (sx, sy) = (x * w / r, y * h / r);
    let i = sy * w + sx;
    let d = img.data.as_deref().unwrap_or(&[]);
    match img.bits_per_pixel.unwrap_or(8) {
        1 => d.get(i / 8).map_or(0, |b| ((b >> (7 - i % 8)) & 1) as i32),
        16 => d
            .get(i * 2..i * 2 + 2)
            .map_or(0, |b| i16::from_le_bytes([b[0], b[1]]) as i32),
        32 => d
            .get(i * 4..i * 4 + 4)
            .map_or(0, |b| i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        _ => d.get(i).map_or(0, |&b| b as i32),
    }
}

/// One-hot `player_relative` (1..=4) into four channels from `base`.
fn relative(planes: &mut [u8], r: usize, base: usize, img: Option<&ImageData>) {
    let Some(img) = img else { return };
    for y in 0..r {
        for x in 0..r {
            let v = pixel(img, r, x, y);
            if (1..=4).contains(&v) {
                planes[(base + v as usize - 1) * r * r + y * r + x] = 1;
            }
        }
    }
}

fn layer(planes: &mut [u8], r: usize, ch: usize, img: Option<&ImageData>, f: impl Fn(i32) -> u8) {
    let Some(img) = img else { return };
    for y in 0..r {
        for x in 0..r {
            planes[ch * r * r + y * r + x] = f(pixel(img, r, x, y));
        }
    }
}

/// Fill `planes` from the feature layers of `obs`.
pub fn features(planes: &mut [u8], r: usize, obs: &Observation) {
    planes.fill(0);
    let Some(fl) = &obs.feature_layer_data else {
        return;
    };
    if let Some(s) = &fl.renders {
        relative(planes, r, 0, s.player_relative.as_ref());
        layer(planes, r, CH_SELECTED, s.selected.as_ref(), |v| {
            (v != 0) as u8
        });
        layer(planes, r, 5, s.visibility_map.as_ref(), |v| (v == 2) as u8);
        layer(planes, r, 6, s.unit_type.as_ref(), |v| {
            v.clamp(0, 255) as u8
        });
        layer(planes, r, 7, s.unit_hit_points_ratio.as_ref(), |v| {
            v.clamp(0, 255) as u8
        });
        layer(planes, r, 8, s.unit_density.as_ref(), |v| {
            v.clamp(0, 255) as u8
        });
    }
    if let Some(m) = &fl.minimap_renders {
        relative(planes, r, MINIMAP, m.player_relative.as_ref());
        layer(planes, r, MINIMAP + 4, m.selected.as_ref(), |v| {
            (v != 0) as u8
        });
        layer(planes, r, MINIMAP + 5, m.visibility_map.as_ref(), |v| {
            (v == 2) as u8
        });
        layer(planes, r, MINIMAP + 6, m.camera.as_ref(), |v| {
            (v != 0) as u8
        });
    }
}

/// The playable area `[x0, y0, x1, y1]` in world units; grid cell `(gx, gy)` covers world
/// x in `x0 + gx*w/r`, with row 0 at the top (largest y), as the screen layers are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Area {
    pub x0: f32,
    pub y0: f32,
    pub x1: f32,
    pub y1: f32,
}

impl Area {
    /// The playable area a game's `ResponseGameInfo` gives (the whole 64x64 default where it
    /// says nothing), at least one unit wide and high.
    pub fn of_game(g: &crate::proto::ResponseGameInfo) -> Area {
        let sr = g.start_raw.as_ref();
        let size = sr.and_then(|s| s.map_size).unwrap_or_default();
        let pa = sr.and_then(|s| s.playable_area).unwrap_or_default();
        let (p0, p1) = (pa.p0.unwrap_or_default(), pa.p1.unwrap_or_default());
        let (x1, y1) = (
            p1.x.unwrap_or(size.x.unwrap_or(64)),
            p1.y.unwrap_or(size.y.unwrap_or(64)),
        );
        Area {
            x0: p0.x.unwrap_or(0) as f32,
            y0: p0.y.unwrap_or(0) as f32,
            x1: (x1 as f32).max(p0.x.unwrap_or(0) as f32 + 1.0),
            y1: (y1 as f32).max(p0.y.unwrap_or(0) as f32 + 1.0),
        }
    }

    /// The grid cell of a world position, clamped into the grid.
    pub fn cell(&self, r: usize, x: f32, y: f32) -> (usize, usize) {
        let fx = (x - self.x0) / (self.x1 - self.x0).max(1.0);
        let fy = (self.y1 - y) / (self.y1 - self.y0).max(1.0);
        let c = |f: f32| ((f * r as f32).floor().max(0.0) as usize).min(r - 1);
        (c(fx), c(fy))
    }

    /// The world position of a grid cell's centre.
    pub fn world(&self, r: usize, gx: usize, gy: usize) -> (f32, f32) {
        let w = (self.x1 - self.x0) / r as f32;
        let h = (self.y1 - self.y0) / r as f32;
        (
            self.x0 + (gx as f32 + 0.5) * w,
            self.y1 - (gy as f32 + 0.5) * h,
        )
    }
}

/// Fill `planes` by rasterising raw units (each a disc of its radius) over `area`;
/// `selected` says which units the raw-mode selection holds.
pub fn raw(planes: &mut [u8], r: usize, area: &Area, obs: &Observation, selected: &[u64]) {
    planes.fill(0);
    let Some(raw) = &obs.raw_data else { return };
    let cell_w = (area.x1 - area.x0).max(1.0) / r as f32;
    for u in &raw.units {
        let Some(p) = u.pos else { continue };
        let (x, y) = (p.x.unwrap_or(0.0), p.y.unwrap_or(0.0));
        // A disc of 2r cells covers the whole grid from any cell in it: a larger radius (a
        // server can send any float) changes nothing and must not cost more.
        let rad = ((u.radius.unwrap_or(0.5) / cell_w).ceil().max(0.0) as i64).min(2 * r as i64);
        let (cx, cy) = area.cell(r, x, y);
        let (cx, cy) = (cx as i64, cy as i64);
        let alliance = u.alliance.unwrap_or(0);
        let is_sel = selected.contains(&u.tag.unwrap_or(0));
        let last = r as i64 - 1;
        for gy in (cy - rad).max(0)..=(cy + rad).min(last) {
            for gx in (cx - rad).max(0)..=(cx + rad).min(last) {
                let (dx, dy) = (gx - cx, gy - cy);
                if dx * dx + dy * dy > rad * rad {
                    continue;
                }
                paint(
                    planes,
                    r,
                    gy as usize * r + gx as usize,
                    alliance,
                    is_sel,
                    u,
                );
            }
        }
    }
    let visible = r * r * 5..r * r * 6;
    planes[visible].fill(1);
    let (src, dst) = planes.split_at_mut(MINIMAP * r * r);
    dst[..7 * r * r].copy_from_slice(&src[..7 * r * r]);
}

fn paint(planes: &mut [u8], r: usize, i: usize, alliance: i32, selected: bool, u: &Unit) {
    let n = r * r;
    if (1..=4).contains(&alliance) {
        planes[(alliance as usize - 1) * n + i] = 1;
    }
    if selected {
        planes[CH_SELECTED * n + i] = 1;
    }
    planes[6 * n + i] = u.unit_type.unwrap_or(0).min(255) as u8;
    let max = u.health_max.unwrap_or(0.0);
    if max > 0.0 {
        planes[7 * n + i] = ((u.health.unwrap_or(0.0) / max).clamp(0.0, 1.0) * 255.0) as u8;
    }
    planes[8 * n + i] = planes[8 * n + i].saturating_add(1);
}

/// Fill the vector row from `obs`; `selected_pixels` counts the screen's selected channel.
pub fn vector(out: &mut [f32], obs: &Observation, planes: &[u8], r: usize) {
    let pc = obs.player_common.unwrap_or_default();
    let score = obs.score.as_ref().and_then(|s| s.score).unwrap_or(0) as f32;
    let sel = planes[CH_SELECTED * r * r..(CH_SELECTED + 1) * r * r]
        .iter()
        .filter(|&&v| v != 0)
        .count();
    let vals = [
        obs.game_loop.unwrap_or(0) as f32,
        pc.minerals.unwrap_or(0) as f32,
        pc.vespene.unwrap_or(0) as f32,
        pc.food_used.unwrap_or(0) as f32,
        pc.food_cap.unwrap_or(0) as f32,
        pc.army_count.unwrap_or(0) as f32,
        score,
        sel as f32,
    ];
    for ((o, v), (_, lo, hi)) in out.iter_mut().zip(vals).zip(VECTOR) {
        *o = v.clamp(*lo, *hi);
    }
}
