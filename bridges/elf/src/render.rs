//! An RGB picture of the whole game (no fog): terrain, units by owner and type with a
//! hit-point bar, and bullets.

use crate::game::{BulletState, Game};
use crate::units::UnitType;

/// Pixels per map cell.
pub const CELL_PX: usize = 16;

pub fn frame_size(game: &Game) -> (usize, usize) {
    (
        game.map.width as usize * CELL_PX,
        game.map.height as usize * CELL_PX,
    )
}

const GROUND: [u8; 3] = [34, 40, 30];
const WALL: [u8; 3] = [90, 90, 90];
const PLAYER: [[u8; 3]; 2] = [[60, 120, 255], [235, 70, 60]];
const RESOURCE: [u8; 3] = [240, 200, 40];
const BULLET: [u8; 3] = [255, 255, 255];
const HP_BAR: [u8; 3] = [80, 230, 80];

struct Canvas<'a> {
    rgb: &'a mut [u8],
    w: usize,
    h: usize,
}

impl Canvas<'_> {
    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        let x0 = x0.clamp(0, self.w as i64) as usize;
        let x1 = x1.clamp(0, self.w as i64) as usize;
        let y0 = y0.clamp(0, self.h as i64) as usize;
        let y1 = y1.clamp(0, self.h as i64) as usize;
        for y in y0..y1 {
            for x in x0..x1 {
                let i = (y * self.w + x) * 3;
                self.rgb[i..i + 3].copy_from_slice(&c);
            }
        }
    }
}

/// Draw `game` into `rgb` (`height * width * 3` bytes, see [`frame_size`]).
pub fn draw(game: &Game, rgb: &mut [u8]) -> Result<(), String> {
    let (w, h) = frame_size(game);
    if rgb.len() != w * h * 3 {
        return Err(format!(
            "render buffer has {} bytes, the frame needs {}",
            rgb.len(),
            w * h * 3
        ));
    }
    let mut cv = Canvas { rgb, w, h };
    let px = CELL_PX as i64;
    for y in 0..game.map.height {
        for x in 0..game.map.width {
            let wall = game.map.is_wall(crate::geom::Coord::new(x, y));
            let (x, y) = (x as i64 * px, y as i64 * px);
            cv.rect(x, y, x + px, y + px, if wall { WALL } else { GROUND });
        }
    }
    for u in game.units() {
        // Cell (i, j) is centred on (i, j); its picture spans [i - 0.5, i + 0.5) cells.
        let cx = ((u.pos.x + 0.5) * CELL_PX as f32) as i64;
        let cy = ((u.pos.y + 0.5) * CELL_PX as f32) as i64;
        let color = if u.ty == UnitType::Resource {
            RESOURCE
        } else {
            PLAYER[u.player as usize % 2]
        };
        let half = match u.ty {
            UnitType::Base => 7,
            UnitType::Barracks => 6,
            UnitType::Resource => 5,
            UnitType::Melee | UnitType::Range => 4,
            UnitType::Worker => 3,
        };
        cv.rect(cx - half, cy - half, cx + half, cy + half, color);
        match u.ty {
            UnitType::Barracks => cv.rect(cx - 2, cy - 2, cx + 2, cy + 2, GROUND),
            UnitType::Range => cv.rect(cx - 1, cy - 4, cx + 1, cy + 4, GROUND),
            _ => {}
        }
        let frac = u.hp.max(0) as f32 / u.max_hp.max(1) as f32;
        let bar = (frac * (2 * half) as f32) as i64;
        cv.rect(
            cx - half,
            cy - half - 2,
            cx - half + bar,
            cy - half - 1,
            HP_BAR,
        );
    }
    for b in &game.bullets {
        let cx = ((b.p.x + 0.5) * CELL_PX as f32) as i64;
        let cy = ((b.p.y + 0.5) * CELL_PX as f32) as i64;
        let r = if b.state == BulletState::Flying { 1 } else { 2 };
        cv.rect(cx - r, cy - r, cx + r + 1, cy + r + 1, BULLET);
    }
    Ok(())
}
