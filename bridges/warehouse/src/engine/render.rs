//! An RGB picture of a world (the original's colours, §3, drawn RGB): `scale` pixels per cell,
//! row-major, 3 bytes per pixel, a one-pixel dark grid line around each cell. Floor white,
//! passive delivery points red, the delivery point of a started order magenta, its pickup
//! cell blue, taxis green, the learner (taxi 0) orange.

use super::World;

const FLOOR: [u8; 3] = [255, 255, 255];
const DELIVERY: [u8; 3] = [255, 0, 0];
const DELIVERY_ACTIVE: [u8; 3] = [255, 0, 255];
const PICKUP: [u8; 3] = [0, 0, 255];
const TAXI: [u8; 3] = [0, 255, 0];
const LEARNER: [u8; 3] = [255, 140, 0];
const LINE: [u8; 3] = [40, 40, 40];

/// Bytes of a frame of `world` at `scale` pixels per cell.
pub fn frame_len(world: &World, scale: usize) -> usize {
    world.width() as usize * scale * world.height() as usize * scale * 3
}

fn cell(rgb: &mut [u8], stride: usize, scale: usize, x: i32, y: i32, c: [u8; 3]) {
    let (x0, y0) = (x as usize * scale, y as usize * scale);
    for py in 0..scale {
        for px in 0..scale {
            let edge = scale > 2 && (px == 0 || py == 0);
            let i = ((y0 + py) * stride + x0 + px) * 3;
            rgb[i..i + 3].copy_from_slice(if edge { &LINE } else { &c });
        }
    }
}

/// Draw `world` into `rgb` (`frame_len` bytes; a shorter buffer is left as it is).
pub fn render(world: &World, scale: usize, rgb: &mut [u8]) {
    if rgb.len() != frame_len(world, scale) || scale == 0 {
        return;
    }
    let (w, h) = (world.width(), world.height());
    let stride = w as usize * scale;
    for y in 0..h {
        for x in 0..w {
            cell(rgb, stride, scale, x, y, FLOOR);
        }
    }
    for &(x, y) in &world.config().delivery_points {
        cell(rgb, stride, scale, x, y, DELIVERY);
    }
    for t in world.taxis() {
        if let Some(o) = &t.task {
            if !o.picked_up {
                cell(rgb, stride, scale, o.x0, o.y0, PICKUP);
            }
            cell(rgb, stride, scale, o.x1, o.y1, DELIVERY_ACTIVE);
        }
    }
    for (i, t) in world.taxis().iter().enumerate() {
        if let Some((x, y)) = t.cell() {
            cell(
                rgb,
                stride,
                scale,
                x,
                y,
                if i == 0 { LEARNER } else { TAXI },
            );
        }
    }
}

/// A text picture: `.` floor, `D` delivery point, `0` the learner, `o` other taxis, `P` the
/// learner's pickup cell, `T` its delivery target.
pub fn ascii(world: &World) -> String {
    let (w, h) = (world.width(), world.height());
    let mut grid = vec![b'.'; (w * h) as usize];
    for &(x, y) in &world.config().delivery_points {
        grid[(y * w + x) as usize] = b'D';
    }
    if let Some(o) = &world.taxi(0).task {
        if !o.picked_up {
            grid[(o.y0 * w + o.x0) as usize] = b'P';
        }
        grid[(o.y1 * w + o.x1) as usize] = b'T';
    }
    for (i, t) in world.taxis().iter().enumerate() {
        if let Some((x, y)) = t.cell() {
            grid[(y * w + x) as usize] = if i == 0 { b'0' } else { b'o' };
        }
    }
    let mut s = String::with_capacity(((w + 1) * h) as usize);
    for row in grid.chunks(w as usize) {
        s.extend(row.iter().map(|&b| b as char));
        s.push('\n');
    }
    s
}
