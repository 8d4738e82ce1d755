//! An RGB picture of the whole map in absolute coordinates (player 1 on the left, red; player
//! 2 on the right, blue): `scale` pixels per cell, row-major, 3 bytes per pixel.

use super::game::Game;

const GRASS: [u8; 3] = [34, 85, 34];
const MID: [u8; 3] = [96, 96, 96];
const SPAWN: [[u8; 3]; 2] = [[110, 40, 40], [40, 40, 110]];
const TOWER: [[[u8; 3]; 3]; 2] = [
    [[200, 120, 120], [230, 80, 80], [255, 30, 30]],
    [[120, 120, 200], [80, 80, 230], [30, 30, 255]],
];
const UNIT: [[[u8; 3]; 4]; 2] = [
    [
        [255, 200, 160],
        [255, 170, 90],
        [255, 140, 20],
        [255, 255, 60],
    ],
    [
        [160, 220, 255],
        [90, 190, 255],
        [20, 160, 255],
        [60, 255, 255],
    ],
];
const CURSOR: [[u8; 3]; 2] = [[255, 255, 0], [0, 255, 255]];

/// Bytes of a frame of `game` at `scale` pixels per cell.
pub fn frame_len(game: &Game, scale: usize) -> usize {
    game.w as usize * scale * game.h as usize * scale * 3
}

fn fill(rgb: &mut [u8], stride: usize, x0: usize, y0: usize, size: usize, c: [u8; 3]) {
    for y in y0..y0 + size {
        for x in x0..x0 + size {
            let i = (y * stride + x) * 3;
            rgb[i..i + 3].copy_from_slice(&c);
        }
    }
}

/// Draw `game` into `rgb` (`frame_len` bytes).
pub fn render(game: &Game, scale: usize, rgb: &mut [u8]) {
    let (w, h) = (game.w as usize, game.h as usize);
    let stride = w * scale;
    for y in 0..h {
        for x in 0..w {
            let c = if x == 0 {
                SPAWN[0]
            } else if x == w - 1 {
                SPAWN[1]
            } else if x as i32 == game.mid.0 || x as i32 == game.mid.1 {
                MID
            } else {
                GRASS
            };
            fill(rgb, stride, x * scale, y * scale, scale, c);
        }
    }
    let inset = scale / 4;
    for (p, pl) in game.players.iter().enumerate() {
        for t in &pl.towers {
            let c = TOWER[p][t.kind as usize];
            let b = 1.min(scale / 2);
            fill(
                rgb,
                stride,
                t.x as usize * scale + b,
                t.y as usize * scale + b,
                scale - 2 * b,
                c,
            );
        }
        for u in pl.live_units() {
            let c = UNIT[p][u.kind as usize];
            let size = (scale - 2 * inset).max(1);
            fill(
                rgb,
                stride,
                u.x as usize * scale + inset,
                u.y as usize * scale + inset,
                size,
                c,
            );
        }
    }
    for (p, pl) in game.players.iter().enumerate() {
        let (cx, cy) = (pl.cursor_x as usize * scale, pl.cursor_y as usize * scale);
        for k in 0..scale {
            for (x, y) in [
                (cx + k, cy),
                (cx + k, cy + scale - 1),
                (cx, cy + k),
                (cx + scale - 1, cy + k),
            ] {
                let i = (y * stride + x) * 3;
                rgb[i..i + 3].copy_from_slice(&CURSOR[p]);
            }
        }
    }
}
