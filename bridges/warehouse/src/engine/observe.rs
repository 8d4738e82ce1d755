//! Observations of one taxi (§14): the `StateFull` planes (own cell, other taxis, current
//! target; BUG-6 fixed: taxis off the grid are skipped) as a (C, H, W) u8 tensor plus optional
//! extra planes, and the `State0`/`State1` vectors (12/16 floats, f64 as the original computes
//! them) with optional extra features.
//!
//! Writers fill caller-owned slices and never allocate.

use super::{Action, State, World};

/// Plane names of the `state_full` set (the original's three), then the `extended` extras.
pub const PLANE_NAMES: [&str; 5] = [
    "self",
    "other_taxis",
    "target",
    "delivery_points",
    "coagents_next",
];

/// The `State1` names: `State0`'s 12 and the four proximity sensors.
pub const STATE1_NAMES: [&str; 16] = [
    "x",
    "y",
    "target_x",
    "target_y",
    "hint_x",
    "hint_y",
    "border_left",
    "border_right",
    "border_up",
    "border_down",
    "state",
    "thrust",
    "sensor_left",
    "sensor_right",
    "sensor_up",
    "sensor_down",
];

/// Extra features of the `extended` vector: the heading one-hot and "carrying goods".
pub const EXTRA_NAMES: [&str; 5] = [
    "heading_left",
    "heading_right",
    "heading_up",
    "heading_down",
    "carrying",
];

/// Bounds of the `State1` features (the sensors report 1, 2 or -1).
pub const STATE1_LOW: [f32; 16] = [
    0.0, 0.0, 0.0, 0.0, -0.1, -0.1, -1.0, -1.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, -1.0, -1.0,
];
pub const STATE1_HIGH: [f32; 16] = [
    1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0,
];

/// Write the planes of taxi `me` into `out` (`channels * H * W` bytes, (C, H, W) order: the
/// original's x-major `cell.i = x*H + y` vector viewed as (3, W, H) and transposed).
/// `channels` is 3 (`state_full`) or 5 (`extended`).
pub fn write_planes(world: &World, me: usize, channels: usize, out: &mut [u8]) {
    let (w, h) = (world.width() as usize, world.height() as usize);
    let plane = w * h;
    out.fill(0);
    let idx = |x: i32, y: i32| y as usize * w + x as usize;
    let taxis = world.taxis();
    let t = &taxis[me];
    if let Some((x, y)) = t.cell() {
        out[idx(x, y)] = 1;
    }
    for (i, o) in taxis.iter().enumerate() {
        if i != me && o.on_grid {
            out[plane + idx(o.x, o.y)] = 1;
        }
    }
    if let Some(task) = &t.task {
        let (x, y) = task.target();
        out[2 * plane + idx(x, y)] = 1;
    }
    if channels > 3 {
        for &(x, y) in &world.config().delivery_points {
            out[3 * plane + idx(x, y)] = 1;
        }
        for (i, o) in taxis.iter().enumerate() {
            if i == me || !o.on_grid {
                continue;
            }
            if let Some((x, y)) = world.predict(i, world.manhattan_action(i)) {
                out[4 * plane + idx(x, y)] = 1;
            }
        }
    }
}

/// `State0` (12 floats) of taxi `me`, exactly as the original computes them.
pub fn state0(world: &World, me: usize) -> [f64; 12] {
    let (w, h) = (world.width() as f64, world.height() as f64);
    let t = world.taxi(me);
    let mut s = [0.0f64; 12];
    if let Some((x, y)) = t.cell() {
        s[0] = x as f64 / w;
        s[1] = y as f64 / h;
    }
    if let Some(task) = &t.task {
        let (tx, ty) = task.target();
        s[2] = tx as f64 / w;
        s[3] = ty as f64 / h;
        // A taxi with an order is on the grid; the original would crash otherwise.
        let hint = |d: i32| match d.signum() {
            -1 => -0.1,
            0 => 0.1,
            _ => 1.0,
        };
        if t.on_grid {
            s[4] = hint(t.x - tx);
            s[5] = hint(t.y - ty);
        }
    }
    match t.cell() {
        Some((x, y)) => {
            s[6] = x as f64 / w;
            s[7] = (w - x as f64) / w;
            s[8] = y as f64 / h;
            s[9] = (h - y as f64) / h;
        }
        None => s[6..10].fill(-1.0),
    }
    s[10] = t.state as u8 as f64 / 5.0;
    s[11] = t.thrust;
    s
}

/// The proximity sensors [left, right, up, down] of taxi `me` (`agent.py:204-241`): the nearest
/// occupied cell at distance 1 or 2 in that direction, else -1; all -1 off the grid.
///
/// Corrected (default): a cell outside the grid is empty, or an obstacle with `sensor_walls`.
/// `compat.sensor_wrap` (BUG-5): negative coordinates wrap around NumPy style (x = -1 reads
/// column W-1), coordinates past the right or bottom edge read as empty.
pub fn sensors(world: &World, me: usize) -> [f64; 4] {
    let t = world.taxi(me);
    let mut out = [-1.0f64; 4];
    let Some((x, y)) = t.cell() else {
        return out;
    };
    let cfg = world.config();
    let (w, h) = (cfg.width, cfg.height);
    let wrap = cfg.compat.sensor_wrap;
    let occupied = |cx: i32, cy: i32| -> bool {
        if wrap {
            // NumPy: -dim <= i < dim is valid, negatives count from the end; else IndexError,
            // which the original reads as "no occupant".
            let fix = |v: i32, dim: i32| -> Option<i32> {
                if v >= dim || v < -dim {
                    None
                } else if v < 0 {
                    Some(v + dim)
                } else {
                    Some(v)
                }
            };
            match (fix(cx, w), fix(cy, h)) {
                (Some(a), Some(b)) => world.occupant(a, b).is_some(),
                _ => false,
            }
        } else if cx < 0 || cy < 0 || cx >= w || cy >= h {
            cfg.sensor_walls
        } else {
            world.occupant(cx, cy).is_some()
        }
    };
    for (k, d) in Action::DIRECTIONS.iter().enumerate() {
        let (dx, dy) = d.delta();
        for dist in 1..=2 {
            if occupied(x + dx * dist, y + dy * dist) {
                out[k] = dist as f64;
                break;
            }
        }
    }
    out
}

/// `State1` (16 floats): `State0` then the sensors.
pub fn state1(world: &World, me: usize) -> [f64; 16] {
    let mut s = [0.0f64; 16];
    s[..12].copy_from_slice(&state0(world, me));
    s[12..].copy_from_slice(&sensors(world, me));
    s
}

/// Write the vector of taxi `me`: `State1`, then with `extended` the heading one-hot and
/// "carrying" (the order is picked up).
pub fn write_vector(world: &World, me: usize, extended: bool, out: &mut [f32]) {
    let s = state1(world, me);
    for (o, v) in out.iter_mut().zip(s) {
        *o = v as f32;
    }
    if extended && out.len() >= 21 {
        let t = world.taxi(me);
        out[16..21].fill(0.0);
        if let Some(hd) = t.heading {
            out[16 + hd.index()] = 1.0;
        }
        out[20] = t.task.is_some_and(|o| o.picked_up) as u8 as f32;
    }
}

/// Whether `a` changes anything for taxi `me` this step under the rules: NOOP always "counts";
/// a direction is ignored when the taxi is down, or when it differs from the heading while the
/// taxi is not IDLE (the original's BUG-9 design).
pub fn is_effective(world: &World, me: usize, a: Action) -> bool {
    let t = world.taxi(me);
    if a == Action::Noop {
        return true;
    }
    if t.state.is_down() {
        return false;
    }
    match t.heading {
        None => true,
        Some(h) => h == a || t.state == State::Idle,
    }
}
