//! An RGB picture of a game state, in the colours of the Java engine's viewer: a strip on top
//! with each player's stockpile, then the board at [`CELL_PX`] pixels a cell: walls, resource
//! patches with what is left, and units in their type's colour with their owner's border and a
//! hit-point bar. With a fog player, cells none of its units can see are drawn at a third of
//! their brightness (units there included: the picture is the whole state, the fog marks what
//! that player's observation hides).

use crate::state::GameState;

/// Pixels per board cell.
pub const CELL_PX: usize = 16;
/// Height of the stockpile strip above the board.
pub const STRIP_PX: usize = 9;

/// The picture's (width, height) for a `width` x `height` map.
pub fn size(width: usize, height: usize) -> (usize, usize) {
    (width * CELL_PX, height * CELL_PX + STRIP_PX)
}

const FLOOR: [u8; 3] = [0, 0, 0];
const GRID: [u8; 3] = [40, 40, 40];
const WALL: [u8; 3] = [0, 86, 0];
const RESOURCE: [u8; 3] = [0, 200, 0];
const PLAYER: [[u8; 3]; 2] = [[60, 90, 255], [255, 50, 50]];
/// By type id: resource, base, barracks, worker, light, heavy, ranged.
const TYPE: [[u8; 3]; 7] = [
    RESOURCE,
    [255, 255, 255],
    [150, 150, 150],
    [128, 128, 128],
    [255, 128, 0],
    [255, 255, 0],
    [0, 255, 255],
];
const HP_FULL: [u8; 3] = [0, 220, 0];
const HP_LOST: [u8; 3] = [200, 0, 0];

/// 3x5 digits, one row of three bits each, top row first.
const DIGITS: [[u8; 5]; 10] = [
    [7, 5, 5, 5, 7],
    [2, 6, 2, 2, 7],
    [7, 1, 7, 4, 7],
    [7, 1, 7, 1, 7],
    [5, 5, 7, 1, 1],
    [7, 4, 7, 1, 7],
    [7, 4, 7, 5, 7],
    [7, 1, 1, 1, 1],
    [7, 5, 7, 5, 7],
    [7, 5, 7, 1, 7],
];

struct Canvas<'a> {
    rgb: &'a mut [u8],
    width: usize,
    height: usize,
}

impl Canvas<'_> {
    fn fill(&mut self, x0: usize, y0: usize, x1: usize, y1: usize, c: [u8; 3]) {
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                let o = (y * self.width + x) * 3;
                self.rgb[o..o + 3].copy_from_slice(&c);
            }
        }
    }

    /// `n` in the digit font, its top-left corner at (x, y); each digit 4 pixels wide.
    fn number(&mut self, x: usize, y: usize, n: i32, c: [u8; 3]) {
        for (i, d) in n.max(0).to_string().bytes().enumerate() {
            let glyph = DIGITS[(d - b'0') as usize];
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..3 {
                    if bits >> (2 - col) & 1 == 1 {
                        let px = x + i * 4 + col;
                        self.fill(px, y + row, px + 1, y + row + 1, c);
                    }
                }
            }
        }
    }
}

/// Draw `gs` into `rgb` (`size(gs.width, gs.height)`, row-major RGB), under the fog of player
/// `fog` if given.
pub fn draw(gs: &GameState, fog: Option<i32>, rgb: &mut [u8]) {
    let (width, height) = size(gs.width as usize, gs.height as usize);
    let mut c = Canvas { rgb, width, height };
    c.fill(0, 0, width, height, FLOOR);
    for (p, colour) in PLAYER.iter().enumerate() {
        let x = 2 + p * width / 2;
        c.fill(x, 2, x + 5, 7, *colour);
        c.number(x + 7, 2, gs.resources[p], *colour);
    }
    let (w, h) = (gs.width as usize, gs.height as usize);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x * CELL_PX, STRIP_PX + y * CELL_PX);
            let wall = gs.walls[y * w + x];
            c.fill(px, py, px + CELL_PX, py + CELL_PX, GRID);
            let inside = if wall { WALL } else { FLOOR };
            c.fill(px + 1, py + 1, px + CELL_PX, py + CELL_PX, inside);
        }
    }
    for u in &gs.units {
        let t = gs.unit_type(u);
        let (px, py) = (u.x as usize * CELL_PX, STRIP_PX + u.y as usize * CELL_PX);
        let colour = TYPE[t.id as usize % TYPE.len()];
        if t.is_resource {
            c.fill(px + 2, py + 2, px + CELL_PX - 1, py + CELL_PX - 1, colour);
            c.number(px + 3, py + 5, u.resources, [0, 0, 0]);
            continue;
        }
        let owner = PLAYER[(u.player.clamp(0, 1)) as usize];
        let (inset, border) = if t.can_move { (4, 1) } else { (2, 2) };
        c.fill(
            px + inset,
            py + inset,
            px + CELL_PX - inset + 1,
            py + CELL_PX - inset + 1,
            owner,
        );
        c.fill(
            px + inset + border,
            py + inset + border,
            px + CELL_PX - inset - border + 1,
            py + CELL_PX - inset - border + 1,
            colour,
        );
        // What a worker carries (a base's stockpile is in the strip).
        if u.resources > 0 {
            c.number(px + 6, py + 6, u.resources, [0, 0, 0]);
        }
        // Hit points: a bar along the cell's bottom edge, green for what is left.
        let bar = CELL_PX - 4;
        let left = (bar as i64 * i64::from(u.hp.max(0)) / i64::from(t.hp.max(1))) as usize;
        let y = py + CELL_PX - 2;
        c.fill(px + 2, y, px + 2 + bar, y + 1, HP_LOST);
        c.fill(px + 2, y, px + 2 + left.min(bar), y + 1, HP_FULL);
    }
    if let Some(player) = fog {
        for cy in 0..h {
            for cx in 0..w {
                if crate::observation::visible(gs, player, cx as i32, cy as i32) {
                    continue;
                }
                let (px, py) = (cx * CELL_PX, STRIP_PX + cy * CELL_PX);
                for y in py..py + CELL_PX {
                    let row = (y * width + px) * 3;
                    c.rgb[row..row + CELL_PX * 3]
                        .iter_mut()
                        .for_each(|b| *b /= 3);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Map;
    use crate::units::UnitTypeTable;

    fn pixel(rgb: &[u8], width: usize, x: usize, y: usize) -> [u8; 3] {
        let o = (y * width + x) * 3;
        [rgb[o], rgb[o + 1], rgb[o + 2]]
    }

    #[test]
    fn a_map_draws_its_units_walls_resources_and_hit_points() {
        let utt = UnitTypeTable::new(2);
        let map = Map::load("bases8x8", &utt).expect("a shipped map");
        let mut gs = GameState::new(&map, &utt);
        let (w, h) = size(8, 8);
        let mut rgb = vec![0u8; w * h * 3];
        draw(&gs, None, &mut rgb);
        let centre = |u: &crate::state::Unit| {
            (
                u.x as usize * CELL_PX + CELL_PX / 2,
                STRIP_PX + u.y as usize * CELL_PX + CELL_PX / 2,
            )
        };
        for u in &gs.units {
            let (x, y) = centre(u);
            let t = gs.unit_type(u);
            if !t.is_resource {
                assert_eq!(pixel(&rgb, w, x, y), TYPE[t.id as usize], "{}", t.name());
                let bar_end = u.x as usize * CELL_PX + CELL_PX - 3;
                assert_eq!(
                    pixel(&rgb, w, bar_end, STRIP_PX + u.y as usize * CELL_PX + 14),
                    HP_FULL
                );
            }
        }
        // A unit that lost hit points shows red at the bar's end.
        let i = gs
            .units
            .iter()
            .position(|u| gs.unit_type(u).can_move)
            .unwrap();
        gs.units[i].hp = 0;
        draw(&gs, None, &mut rgb);
        let u = gs.units[i];
        let bar_end = u.x as usize * CELL_PX + CELL_PX - 3;
        assert_eq!(
            pixel(&rgb, w, bar_end, STRIP_PX + u.y as usize * CELL_PX + 14),
            HP_LOST
        );
    }

    #[test]
    fn the_fog_dims_what_the_player_cannot_see_and_nothing_else() {
        let utt = UnitTypeTable::new(2);
        let map = Map::load("bases8x8", &utt).expect("a shipped map");
        let gs = GameState::new(&map, &utt);
        let (w, h) = size(8, 8);
        let (mut clear, mut fogged) = (vec![0u8; w * h * 3], vec![0u8; w * h * 3]);
        draw(&gs, None, &mut clear);
        draw(&gs, Some(0), &mut fogged);
        let (mut seen, mut hidden) = (0, 0);
        for cy in 0..8 {
            for cx in 0..8 {
                let (x, y) = (cx * CELL_PX + 1, STRIP_PX + cy * CELL_PX + 1);
                let (a, b) = (pixel(&clear, w, x, y), pixel(&fogged, w, x, y));
                if crate::observation::visible(&gs, 0, cx as i32, cy as i32) {
                    assert_eq!(a, b);
                    seen += 1;
                } else {
                    assert_eq!(b, a.map(|v| v / 3));
                    hidden += 1;
                }
            }
        }
        assert!(
            seen > 0 && hidden > 0,
            "the start has cells both sides of the fog"
        );
        let strip = STRIP_PX * w * 3;
        assert_eq!(clear[..strip], fogged[..strip], "the strip is clear");
    }
}
