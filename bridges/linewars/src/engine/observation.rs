//! Observations from one player's perspective. Player 2's view is mirrored in x, so every
//! agent sees its own spawn column at x = 0 and marches right.
//!
//! Planes (u8, 0 or 1), `[C, H, W]`, see [`PLANE_NAMES`]: terrain (own spawn column, enemy
//! spawn column = own goal, mid columns), own units by type, enemy units by type, own towers by
//! type, enemy towers by type, own cursor. Units that died or scored (awaiting removal) are not
//! shown. The vector (f32, every feature in `[0, 1]`) is listed in [`VECTOR_NAMES`]; unbounded
//! quantities are squashed as `v / (v + scale)`.

use super::game::Game;
use super::rules::{TOWER_COUNT, UNIT_COUNT};

/// Plane channels, in order.
pub const PLANE_NAMES: [&str; 18] = [
    "own_spawn_column",
    "enemy_spawn_column",
    "mid_columns",
    "own_militia",
    "own_footman",
    "own_grunt",
    "own_armored_grunt",
    "enemy_militia",
    "enemy_footman",
    "enemy_grunt",
    "enemy_armored_grunt",
    "own_basic_tower",
    "own_fast_tower",
    "own_faster_tower",
    "enemy_basic_tower",
    "enemy_fast_tower",
    "enemy_faster_tower",
    "own_cursor",
];

pub const CHANNELS: usize = PLANE_NAMES.len();
const OWN_UNITS: usize = 3;
const ENEMY_UNITS: usize = OWN_UNITS + UNIT_COUNT;
const OWN_TOWERS: usize = ENEMY_UNITS + UNIT_COUNT;
const ENEMY_TOWERS: usize = OWN_TOWERS + TOWER_COUNT;
const CURSOR: usize = ENEMY_TOWERS + TOWER_COUNT;

/// Vector features, in order; each is in `[0, 1]`.
pub const VECTOR_NAMES: [&str; 15] = [
    "own_health",       // health / start health, clamped at 0
    "enemy_health",     // the same for the opponent
    "own_gold",         // gold / (gold + 100)
    "enemy_gold",       // the same
    "own_income",       // income / (income + 100)
    "enemy_income",     // the same
    "tick_fraction",    // ticks / effective tick limit (0 without a limit)
    "cursor_x",         // own-frame x / (W - 1)
    "cursor_y",         // y / (H - 1)
    "own_units",        // live units / (units + 10)
    "enemy_units",      // the same
    "own_towers",       // towers / cells
    "enemy_towers",     // the same
    "own_queue",        // queued units / (queued + 10)
    "income_countdown", // ticks to the next income / income period
];

pub const FEATURES: usize = VECTOR_NAMES.len();

#[inline]
fn squash(v: f32, scale: f32) -> f32 {
    let v = v.max(0.0);
    v / (v + scale)
}

/// Write player `p`'s planes (`CHANNELS * H * W` bytes) into `out`.
pub fn write_planes(game: &Game, p: usize, out: &mut [u8]) {
    let (w, h) = (game.w as usize, game.h as usize);
    let hw = w * h;
    out[..CHANNELS * hw].fill(0);
    let rel = |x: i32| game.rel_x(p, x) as usize;
    for y in 0..h {
        out[y * w] = 1;
        out[hw + y * w + (w - 1)] = 1;
        out[2 * hw + y * w + game.mid.0 as usize] = 1;
        out[2 * hw + y * w + game.mid.1 as usize] = 1;
    }
    for (who, base_u, base_t) in [
        (p, OWN_UNITS, OWN_TOWERS),
        (1 - p, ENEMY_UNITS, ENEMY_TOWERS),
    ] {
        let pl = &game.players[who];
        for u in pl.live_units() {
            let c = base_u + u.kind as usize;
            out[c * hw + u.y as usize * w + rel(u.x as i32)] = 1;
        }
        for t in &pl.towers {
            let c = base_t + t.kind as usize;
            out[c * hw + t.y as usize * w + rel(t.x as i32)] = 1;
        }
    }
    let pl = &game.players[p];
    out[CURSOR * hw + pl.cursor_y as usize * w + rel(pl.cursor_x)] = 1;
}

/// Write player `p`'s feature vector (`FEATURES` floats) into `out`.
pub fn write_vector(game: &Game, p: usize, out: &mut [f32]) {
    let me = &game.players[p];
    let op = &game.players[1 - p];
    let r = &game.cfg.rules;
    let start = r.start_health.max(1) as f32;
    let health = |h: i32| (h.max(0) as f32 / start).min(1.0);
    let cells = (game.w * game.h) as f32;
    let live = |pl: &super::game::Player| pl.live_units().count() as f32;
    let tick_fraction = match game.cfg.effective_tick_limit() {
        Some(l) => (game.tick as f32 / l as f32).min(1.0),
        None => 0.0,
    };
    let v: [f32; FEATURES] = [
        health(me.health),
        health(op.health),
        squash(me.gold as f32, 100.0),
        squash(op.gold as f32, 100.0),
        squash(me.income as f32, 100.0),
        squash(op.income as f32, 100.0),
        tick_fraction,
        game.rel_x(p, me.cursor_x) as f32 / (game.w - 1) as f32,
        me.cursor_y as f32 / (game.h - 1) as f32,
        squash(live(me), 10.0),
        squash(live(op), 10.0),
        me.towers.len() as f32 / cells,
        op.towers.len() as f32 / cells,
        squash(me.queue.len() as f32, 10.0),
        me.income_counter as f32 / r.income_period as f32,
    ];
    out[..FEATURES].copy_from_slice(&v);
}
