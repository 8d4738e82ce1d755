//! Observations (docs/games.md §1.6) from one player's point of view: `f32` planes `[C, H, W]` built
//! from the original's 10 channels, one-hot where categorical and normalised otherwise (or the
//! 10 raw channels), plus a feature vector. Everything is written into the host's buffers.

use crate::engine::units::CARRY_CAPACITY;
use crate::engine::{Game, NONE, TileKind, UnitKind, UnitState};

/// Plane layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneLayout {
    /// 32 channels in `[0, 1]`: tile kind one-hot (9), own / enemy (2), building / unit (2),
    /// unit type one-hot (6), hp ratio, unit state one-hot (8), carry, attack score, armour,
    /// selected unit. Owner channels are relative to the observing player.
    OneHot,
    /// The original's 10 channels with their raw values (tile code, owner id, is building, is
    /// unit, type id, hp ratio, state id, carry, attack score, armour); empty cells are −1 in
    /// channels 1..=9 (the original leaves 0 after a unit moves away; we keep −1).
    Original,
}

const ONEHOT_NAMES: [&str; 32] = [
    "tile_spawn",
    "tile_grass",
    "tile_wall",
    "tile_desert",
    "tile_water",
    "tile_lumber",
    "tile_gold",
    "tile_stone",
    "tile_lava",
    "own",
    "enemy",
    "building",
    "mobile",
    "type_peasant",
    "type_town_hall",
    "type_barracks",
    "type_footman",
    "type_farm",
    "type_archer",
    "hp_ratio",
    "state_spawning",
    "state_walking",
    "state_despawned",
    "state_harvesting",
    "state_building",
    "state_combat",
    "state_dead",
    "state_idle",
    "carry",
    "attack_score",
    "armour",
    "selected",
];

const ORIGINAL_NAMES: [&str; 10] = [
    "tile_code",
    "owner_id",
    "is_building",
    "is_unit",
    "type_id",
    "hp_ratio",
    "state_id",
    "carry",
    "attack_score",
    "armour",
];

/// Attack score (`dmgMin + dmgMax + pierce`) of the strongest unit, for normalising.
const MAX_ATTACK: f32 = 15.0;
const MAX_ARMOUR: f32 = 20.0;

/// Names of the vector features; all are normalised into `[0, 1]`.
pub const VECTOR_NAMES: [&str; 17] = [
    "gold",
    "lumber",
    "stone",
    "food_used",
    "food",
    "own_mobile",
    "own_buildings",
    "enemy_mobile",
    "enemy_buildings",
    "has_selection",
    "selected_x",
    "selected_y",
    "selected_hp",
    "selected_is_building",
    "selected_carry",
    "selected_idle",
    "episode_progress",
];

impl PlaneLayout {
    pub fn names(self) -> Vec<String> {
        match self {
            PlaneLayout::OneHot => ONEHOT_NAMES.iter().map(|s| (*s).to_owned()).collect(),
            PlaneLayout::Original => ORIGINAL_NAMES.iter().map(|s| (*s).to_owned()).collect(),
        }
    }

    pub fn channels(self) -> usize {
        match self {
            PlaneLayout::OneHot => ONEHOT_NAMES.len(),
            PlaneLayout::Original => ORIGINAL_NAMES.len(),
        }
    }

    /// Inclusive bounds of every plane value.
    pub fn bounds(self) -> (f32, f32) {
        match self {
            PlaneLayout::OneHot => (0.0, 1.0),
            PlaneLayout::Original => (-1.0, 20.0),
        }
    }
}

/// Carry normalisation: a worker can overshoot the capacity by one yield (at most 10).
fn carry_norm(carry: i32) -> f32 {
    (carry as f32 / CARRY_CAPACITY as f32).min(1.0)
}

/// Write player `me`'s planes into `out` (`channels × H × W`).
pub fn write_planes(game: &Game, me: usize, layout: PlaneLayout, out: &mut [f32]) {
    let t = game.terrain();
    let hw = t.len();
    let plane = |c: usize, i: usize| c * hw + i;
    match layout {
        PlaneLayout::OneHot => {
            // The tile kinds are kept one-hot by the terrain (a copy, not a pass over the
            // tiles); the unit planes start at zero.
            let kinds = t.kind_planes();
            out[..kinds.len()].copy_from_slice(kinds);
            out[kinds.len()..].fill(0.0);
        }
        PlaneLayout::Original => {
            out[..hw]
                .iter_mut()
                .zip(&t.kind)
                .for_each(|(o, k)| *o = k.code() as f32);
            out[hw..].fill(-1.0);
        }
    }
    let selected = game.player(me).selected;
    for &slot in game.live_units() {
        let u = game.unit(slot);
        if !u.placed {
            continue;
        }
        let s = u.stats();
        let hp = u.hp as f32 / u.hp_max() as f32;
        let attack = (s.damage_min + s.damage_max + s.pierce) as f32;
        let n = u.size();
        for y in u.y as i32..u.y as i32 + n {
            for x in u.x as i32..u.x as i32 + n {
                if !t.in_bounds(x, y) {
                    continue;
                }
                let i = t.idx(x, y) as usize;
                match layout {
                    PlaneLayout::OneHot => {
                        out[plane(if u.owner as usize == me { 9 } else { 10 }, i)] = 1.0;
                        out[plane(if s.mobile { 12 } else { 11 }, i)] = 1.0;
                        out[plane(13 + u.kind.index(), i)] = 1.0;
                        out[plane(19, i)] = hp;
                        out[plane(19 + u.state.id() as usize, i)] = 1.0;
                        out[plane(28, i)] = carry_norm(u.carried());
                        out[plane(29, i)] = attack / MAX_ATTACK;
                        out[plane(30, i)] = s.armor as f32 / MAX_ARMOUR;
                        if slot == selected {
                            out[plane(31, i)] = 1.0;
                        }
                    }
                    PlaneLayout::Original => {
                        let vals = [
                            u.owner as f32,
                            (!s.mobile) as u8 as f32,
                            s.mobile as u8 as f32,
                            u.kind.type_id() as f32,
                            hp,
                            u.state.id() as f32,
                            (u.carried() as f32).min(20.0),
                            attack,
                            s.armor as f32,
                        ];
                        for (c, v) in vals.into_iter().enumerate() {
                            out[plane(c + 1, i)] = v;
                        }
                    }
                }
            }
        }
    }
}

/// Write player `me`'s feature vector ([`VECTOR_NAMES`]); `progress` is steps / max steps.
pub fn write_vector(game: &Game, me: usize, progress: f32, out: &mut [f32]) {
    let p = game.player(me);
    let res = |v: i32| (v.max(0) as f32 / 5000.0).min(1.0);
    let limit = game.config().food_limit;
    let food_den = if limit > 0 { limit as f32 } else { 200.0 };
    let count = |v: i32| (v.max(0) as f32 / 20.0).min(1.0);
    let (mut em, mut eb) = (0, 0);
    for (i, q) in game.players().iter().enumerate() {
        if i != me {
            em += q.mobile_units();
            eb += q.buildings();
        }
    }
    out[0] = res(p.gold);
    out[1] = res(p.lumber);
    out[2] = res(p.stone);
    out[3] = (p.food_used.max(0) as f32 / food_den).min(1.0);
    out[4] = (p.food.max(0) as f32 / food_den).min(1.0);
    out[5] = count(p.mobile_units());
    out[6] = count(p.buildings());
    out[7] = count(em);
    out[8] = count(eb);
    out[9..16].fill(0.0);
    if p.selected != NONE {
        let u = game.unit(p.selected);
        out[9] = 1.0;
        if u.placed {
            out[10] = u.x as f32 / (game.width() - 1).max(1) as f32;
            out[11] = u.y as f32 / (game.height() - 1).max(1) as f32;
        }
        out[12] = u.hp as f32 / u.hp_max() as f32;
        out[13] = (!u.stats().mobile) as u8 as f32;
        out[14] = carry_norm(u.carried());
        out[15] = (u.state == UnitState::Idle) as u8 as f32;
    }
    out[16] = progress.clamp(0.0, 1.0);
}

/// RGB colour of a tile kind for [`render`].
fn tile_colour(k: TileKind) -> [u8; 3] {
    match k {
        TileKind::Spawn => [120, 160, 90],
        TileKind::Grass => [70, 140, 60],
        TileKind::Wall => [90, 90, 90],
        TileKind::Desert => [210, 190, 120],
        TileKind::Water => [50, 90, 200],
        TileKind::Lumber => [20, 80, 30],
        TileKind::Gold => [230, 200, 40],
        TileKind::Stone => [150, 150, 160],
        TileKind::Lava => [230, 70, 20],
    }
}

const PLAYER_COLOURS: [[u8; 3]; 8] = [
    [220, 40, 40],
    [40, 80, 230],
    [240, 240, 240],
    [160, 40, 200],
    [240, 140, 0],
    [0, 200, 200],
    [240, 100, 180],
    [20, 20, 20],
];

/// Pixels per tile of [`render`].
pub const TILE_PIXELS: usize = 8;

/// Draw the game as RGB, `TILE_PIXELS` per tile: terrain, then units in their owner's colour
/// (buildings fill their footprint with a dark border, mobile units a centred square), each
/// with a hit-point bar along the bottom edge of its footprint (green left, red lost).
pub fn render(game: &Game, rgb: &mut [u8]) {
    let t = game.terrain();
    let (w, px) = (t.width as usize, TILE_PIXELS);
    let row = w * px * 3;
    let mut fill = |x0: usize, y0: usize, x1: usize, y1: usize, c: [u8; 3]| {
        for y in y0..y1 {
            for x in x0..x1 {
                let o = y * row + x * 3;
                rgb[o..o + 3].copy_from_slice(&c);
            }
        }
    };
    for (i, k) in t.kind.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        fill(x * px, y * px, (x + 1) * px, (y + 1) * px, tile_colour(*k));
    }
    for &slot in game.live_units() {
        let u = game.unit(slot);
        if !u.placed {
            continue;
        }
        let c = PLAYER_COLOURS[u.owner as usize % PLAYER_COLOURS.len()];
        let (x, y, n) = (u.x as usize, u.y as usize, u.size() as usize);
        if u.kind == UnitKind::Peasant || u.stats().mobile {
            fill(
                x * px + 2,
                y * px + 2,
                (x + 1) * px - 2,
                (y + 1) * px - 2,
                c,
            );
        } else {
            fill(x * px, y * px, (x + n) * px, (y + n) * px, [30, 30, 30]);
            fill(
                x * px + 1,
                y * px + 1,
                (x + n) * px - 1,
                (y + n) * px - 1,
                c,
            );
        }
        let bar = n * px - 2;
        let max = u.hp_max().max(1);
        let left = (bar as i64 * i64::from(u.hp.clamp(0, max)) / i64::from(max)) as usize;
        let y_bar = (y + n) * px - 1;
        fill(x * px + 1, y_bar, x * px + 1 + bar, y_bar + 1, HP_LOST);
        fill(x * px + 1, y_bar, x * px + 1 + left, y_bar + 1, HP_LEFT);
    }
}

/// The hit-point bar of [`render`]: what is left, what was lost.
pub const HP_LEFT: [u8; 3] = [0, 230, 0];
pub const HP_LOST: [u8; 3] = [210, 0, 0];
