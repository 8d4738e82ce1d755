//! The gym-microrts-style adapter (spec §2; DESIGN "common observation/action adapter"):
//! per-cell u8 one-hot feature planes, the GridNet per-cell action space
//! `[6, 4, 4, 4, 4, 7, 49]` with exact legality masks, and a small feature vector.

use crate::actions::{self, DX, DY, PlayerAction, UnitAction};
use crate::state::GameState;
use crate::units::NUM_TYPES;

/// GridNet components: action type, move dir, harvest dir, return dir, produce dir, produce
/// type, relative attack cell in a 7x7 window centred on the unit.
pub const NVEC: [u32; 7] = [6, 4, 4, 4, 4, NUM_TYPES as u32, 49];
/// Logits per cell.
pub const CELL_LOGITS: usize = 6 + 4 + 4 + 4 + 4 + NUM_TYPES + 49;
/// Side of the attack window, and its centre.
pub const ATTACK_SIDE: i32 = 7;
const CENTRE: i32 = ATTACK_SIDE / 2;

/// Plane groups: hit points 0..=4,>=5 (5), resources 0..=4,>=5 (5), owner none/own/enemy (3),
/// unit type none+7 (8), current action none+5 (6), wall (1), visible (1).
pub const CHANNELS: usize = 5 + 5 + 3 + 8 + 6 + 1 + 1;

/// Plane names, in channel order.
pub fn plane_names() -> Vec<String> {
    let mut v = Vec::with_capacity(CHANNELS);
    for i in 0..5 {
        v.push(format!(
            "hp_{}",
            if i == 4 { ">=4".into() } else { i.to_string() }
        ));
    }
    for i in 0..5 {
        v.push(format!(
            "resources_{}",
            if i == 4 { ">=4".into() } else { i.to_string() }
        ));
    }
    for n in ["owner_none", "owner_own", "owner_enemy"] {
        v.push(n.into());
    }
    v.push("type_none".into());
    for n in crate::units::TYPE_NAMES {
        v.push(format!("type_{n}"));
    }
    for n in [
        "action_none",
        "action_move",
        "action_harvest",
        "action_return",
    ] {
        v.push(n.into());
    }
    v.push("action_produce".into());
    v.push("action_attack".into());
    v.push("wall".into());
    v.push("visible".into());
    v
}

/// Whether (x, y) is within the sight radius of one of `player`'s units.
pub fn visible(gs: &GameState, player: i32, x: i32, y: i32) -> bool {
    gs.units.iter().any(|u| {
        u.player == player && {
            let r = gs.unit_type(u).sight_radius;
            let (dx, dy) = (u.x - x, u.y - y);
            dx * dx + dy * dy <= r * r
        }
    })
}

/// Write the planes of `player` into `planes` (`[C, H, W]`), hiding what its units cannot see
/// when `partial` is set.
pub fn write_planes(gs: &GameState, player: i32, partial: bool, planes: &mut [u8]) {
    planes.fill(0);
    let hw = (gs.width * gs.height) as usize;
    let mut set = |ch: usize, cell: usize| planes[ch * hw + cell] = 1;
    for cell in 0..hw {
        let (x, y) = (cell as i32 % gs.width, cell as i32 / gs.width);
        let seen = !partial || visible(gs, player, x, y);
        if gs.walls[cell] {
            set(27, cell);
        }
        if seen {
            set(28, cell);
        }
        match gs.unit_at(x, y).filter(|_| seen) {
            None => {
                set(0, cell);
                set(5, cell);
                set(10, cell);
                set(13, cell);
                set(21, cell);
            }
            Some(u) => {
                set(u.hp.clamp(0, 4) as usize, cell);
                set(5 + u.resources.clamp(0, 4) as usize, cell);
                let owner = match u.player {
                    -1 => 0,
                    p if p == player => 1,
                    _ => 2,
                };
                set(10 + owner, cell);
                set(14 + u.type_id as usize, cell);
                let kind = gs.assignment(u.id).map_or(0, |a| a.action.kind as usize);
                set(21 + kind, cell);
            }
        }
    }
}

/// Write the legality mask of `player` (`cells * CELL_LOGITS` bytes). Cells without an idle
/// unit of `player` allow only NONE (and value 0 of every other component).
pub fn write_mask(gs: &GameState, player: i32, mask: &mut [u8]) {
    mask.fill(0);
    let hw = (gs.width * gs.height) as usize;
    for cell in 0..hw {
        let m = &mut mask[cell * CELL_LOGITS..(cell + 1) * CELL_LOGITS];
        m[0] = 1;
        let (x, y) = (cell as i32 % gs.width, cell as i32 / gs.width);
        let unit = gs
            .unit_at(x, y)
            .filter(|u| u.player == player && !gs.busy(u.id));
        if let Some(u) = unit {
            for d in 0..4 {
                let di = d as i32;
                if gs.can_execute(u, &UnitAction::dir(actions::MOVE, di))
                    && gs.free(u.x + DX[d], u.y + DY[d])
                {
                    m[1] = 1;
                    m[6 + d] = 1;
                }
                if gs.can_execute(u, &UnitAction::dir(actions::HARVEST, di)) {
                    m[2] = 1;
                    m[10 + d] = 1;
                }
                if gs.can_execute(u, &UnitAction::dir(actions::RETURN, di)) {
                    m[3] = 1;
                    m[14 + d] = 1;
                }
                for t in 0..NUM_TYPES as u8 {
                    let a = UnitAction::produce(di, t);
                    if gs.can_execute(u, &a)
                        && gs.free(u.x + DX[d], u.y + DY[d])
                        && gs.resources[player as usize] - gs.committed(player)
                            >= gs.utt.get(t).cost
                    {
                        m[4] = 1;
                        m[18 + d] = 1;
                        m[22 + t as usize] = 1;
                    }
                }
            }
            for dy in -CENTRE..=CENTRE {
                for dx in -CENTRE..=CENTRE {
                    if gs.can_execute(u, &UnitAction::attack(u.x + dx, u.y + dy)) {
                        m[5] = 1;
                        m[29 + ((CENTRE + dy) * ATTACK_SIDE + CENTRE + dx) as usize] = 1;
                    }
                }
            }
        }
        // At least one legal value per component.
        let mut off = 0;
        for &n in &NVEC {
            let part = &mut m[off..off + n as usize];
            if part.iter().all(|&b| b == 0) {
                part[0] = 1;
            }
            off += n as usize;
        }
    }
}

/// The GridNet row (`cells * NVEC.len()` values) a host agent would send for the orders `pa`,
/// the inverse of [`decode`]: each ordered unit's cell holds its action type and the one
/// component that parameterises it; every other value is 0 (NONE).
///
/// Orders with no exact host encoding become the closest host value: a NONE of any duration is
/// NONE (the host's NONE lasts one cycle, and a unit waiting longer is idle again only later),
/// and an order with a direction out of 0..4 or an attack outside the 7x7 window (no bot gives
/// either; the engine would turn them into NONE) is NONE.
pub fn encode(gs: &GameState, pa: &PlayerAction, row: &mut [i32]) {
    row.fill(0);
    let n = NVEC.len();
    for &(id, a) in &pa.orders {
        let Some(u) = gs.unit(id) else {
            continue;
        };
        let cell = (u.y * gs.width + u.x) as usize;
        let Some(c) = row.get_mut(cell * n..(cell + 1) * n) else {
            continue;
        };
        let dir = (0..4).contains(&a.param);
        match a.kind {
            actions::MOVE | actions::HARVEST | actions::RETURN if dir => {
                c[0] = a.kind as i32;
                c[a.kind as usize] = a.param;
            }
            actions::PRODUCE if dir && (a.unit_type as usize) < NUM_TYPES => {
                c[0] = actions::PRODUCE as i32;
                c[4] = a.param;
                c[5] = a.unit_type as i32;
            }
            actions::ATTACK => {
                let (dx, dy) = (a.x - u.x, a.y - u.y);
                if dx.abs() <= CENTRE && dy.abs() <= CENTRE {
                    c[0] = actions::ATTACK as i32;
                    c[6] = (CENTRE + dy) * ATTACK_SIDE + CENTRE + dx;
                }
            }
            _ => {}
        }
    }
}

/// Turn one host slot's GridNet action row into orders for `player`'s idle units, in unit
/// order; idle units whose cell says NONE (or an order that does not fit) get a one-cycle NONE.
pub fn decode(gs: &GameState, player: i32, row: &[i32], pa: &mut PlayerAction) {
    pa.clear();
    let n = NVEC.len();
    for u in &gs.units {
        if u.player != player || gs.busy(u.id) {
            continue;
        }
        let cell = (u.y * gs.width + u.x) as usize;
        let a = &row[cell * n..(cell + 1) * n];
        let order = match a[0] as u8 {
            actions::MOVE => UnitAction::dir(actions::MOVE, a[1]),
            actions::HARVEST => UnitAction::dir(actions::HARVEST, a[2]),
            actions::RETURN => UnitAction::dir(actions::RETURN, a[3]),
            actions::PRODUCE => UnitAction::produce(a[4], a[5] as u8),
            actions::ATTACK => UnitAction::attack(
                u.x + a[6] % ATTACK_SIDE - CENTRE,
                u.y + a[6] / ATTACK_SIDE - CENTRE,
            ),
            _ => UnitAction::none(1),
        };
        let order = if gs.can_execute(u, &order) {
            order
        } else {
            UnitAction::none(1)
        };
        pa.push(u.id, order);
    }
}
