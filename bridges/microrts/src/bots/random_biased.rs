//! `randombiased`: a random legal action for every idle unit, with attack, harvest and return
//! five times as likely as the others (the engine's RandomBiasedAI idea).

use bot_host_sdk::Rng;

use crate::actions::{self, DX, DY, PlayerAction, UnitAction};
use crate::state::GameState;

/// Weight of the preferred action kinds.
const PREFERRED: u32 = 5;

pub fn act(gs: &GameState, player: i32, rng: &mut Rng, pa: &mut PlayerAction) {
    let mut claimed = [-1i32; 64];
    let mut nclaimed = 0usize;
    let mut spent = gs.committed(player);
    for u in &gs.units {
        if u.player != player || gs.busy(u.id) {
            continue;
        }
        let t = gs.unit_type(u);
        // Candidates: (action, weight); at most 4 moves + 4 harvest/return + 4*3 produce +
        // attacks in range + none.
        let mut cand: [(UnitAction, u32); 64] = [(UnitAction::none(10), 1); 64];
        let mut n = 1usize;
        let mut add = |a: UnitAction, w: u32, n: &mut usize| {
            if *n < cand.len() {
                cand[*n] = (a, w);
                *n += 1;
            }
        };
        let free = |x: i32, y: i32, claimed: &[i32]| {
            gs.free(x, y) && !claimed.contains(&(y * gs.width + x))
        };
        for d in 0..4 {
            let (x, y) = (u.x + DX[d], u.y + DY[d]);
            if t.can_move && free(x, y, &claimed[..nclaimed]) {
                add(UnitAction::dir(actions::MOVE, d as i32), 1, &mut n);
            }
            let m = UnitAction::dir(actions::HARVEST, d as i32);
            if gs.can_execute(u, &m) {
                add(m, PREFERRED, &mut n);
            }
            let r = UnitAction::dir(actions::RETURN, d as i32);
            if gs.can_execute(u, &r) {
                add(r, PREFERRED, &mut n);
            }
            for p in 0..crate::units::NUM_TYPES as u8 {
                if t.produces(p)
                    && gs.resources[player as usize] - spent >= gs.utt.get(p).cost
                    && free(x, y, &claimed[..nclaimed])
                {
                    add(UnitAction::produce(d as i32, p), 1, &mut n);
                }
            }
        }
        if t.can_attack {
            let r = t.attack_range;
            for dy in -r..=r {
                for dx in -r..=r {
                    let a = UnitAction::attack(u.x + dx, u.y + dy);
                    if gs.can_execute(u, &a) {
                        add(a, PREFERRED, &mut n);
                    }
                }
            }
        }
        let total: u32 = cand[..n].iter().map(|c| c.1).sum();
        let mut pick = rng.below(total as usize) as u32;
        let mut chosen = cand[0].0;
        for c in &cand[..n] {
            if pick < c.1 {
                chosen = c.0;
                break;
            }
            pick -= c.1;
        }
        if let Some((x, y)) = chosen.target_cell(u.x, u.y)
            && nclaimed < claimed.len()
        {
            claimed[nclaimed] = y * gs.width + x;
            nclaimed += 1;
        }
        if chosen.kind == actions::PRODUCE {
            spent += gs.utt.get(chosen.unit_type).cost;
        }
        pa.push(u.id, chosen);
    }
}
