//! The rush scripts (spec §4 "WorkerRush, LightRush, HeavyRush, RangedRush"): bases train
//! workers, a few workers harvest and the rest fight; with an army type other than Worker, the
//! first harvester builds a barracks and the barracks trains that type without pause. Every
//! fighter attacks an enemy in range, else walks toward the nearest cell in range of one.

use super::path::PathFinder;
use crate::actions::{self, DX, DY, PlayerAction, UnitAction};
use crate::state::{GameState, Unit};
use crate::units::{BARRACKS, BASE, TypeId, WORKER};

/// What one rush bot does.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    pub army: TypeId,
    pub harvesters: usize,
    /// Prefer the weakest enemy in range, and hold fighters near the base until
    /// `HOLD_UNTIL` are gathered or an enemy comes close.
    pub careful: bool,
}

pub fn act(
    gs: &GameState,
    player: i32,
    plan: Plan,
    paths: &mut PathFinder,
    workers: &mut Vec<i64>,
    pa: &mut PlayerAction,
) {
    let p = player as usize;
    let mut avail = gs.resources[p] - gs.committed(player);
    let own = |u: &Unit| u.player == player;
    let count = |t: TypeId| gs.units.iter().filter(|u| own(u) && u.type_id == t).count();
    let pending = |t: TypeId| {
        gs.actions
            .iter()
            .filter(|a| a.player == player && a.action.kind == actions::PRODUCE)
            .filter(|a| a.action.unit_type == t)
            .count()
    };
    let nworkers = count(WORKER) + pending(WORKER);
    let has_barracks = count(BARRACKS) + pending(BARRACKS) > 0;
    let base_pos: Option<(i32, i32)> = gs
        .units
        .iter()
        .find(|u| own(u) && u.type_id == BASE)
        .map(|u| (u.x, u.y));

    // Buildings.
    for u in gs.units.iter().filter(|u| own(u) && !gs.busy(u.id)) {
        let t = gs.unit_type(u);
        let want = if u.type_id == BASE {
            let wcost = gs.utt.get(WORKER).cost;
            (plan.army == WORKER || nworkers < plan.harvesters).then_some((WORKER, wcost))
        } else if u.type_id == BARRACKS {
            Some((plan.army, gs.utt.get(plan.army).cost))
        } else {
            None
        };
        let Some((product, cost)) = want else {
            continue;
        };
        if !t.produces(product) || avail < cost {
            continue;
        }
        if let Some(d) = open_dir(gs, paths, u) {
            order(gs, paths, pa, u, UnitAction::produce(d, product));
            avail -= cost;
        }
    }

    // Workers: the ones nearest the base harvest.
    workers.clear();
    workers.extend(
        gs.units
            .iter()
            .filter(|u| own(u) && u.type_id == WORKER)
            .map(|u| u.id),
    );
    if let Some((bx, by)) = base_pos {
        workers.sort_by_key(|id| {
            let u = gs.unit(*id).expect("own worker");
            (u.x - bx).abs() + (u.y - by).abs()
        });
    }
    let any_resource = gs.units.iter().any(|u| gs.unit_type(u).is_resource);
    let nharvest = if base_pos.is_some() && any_resource {
        plan.harvesters.min(workers.len())
    } else {
        0
    };
    // Careful plans hold their fighters near the base until enough are gathered or an enemy
    // comes close.
    let fighters = workers.len().saturating_sub(nharvest)
        + gs.units
            .iter()
            .filter(|u| own(u) && u.type_id != WORKER && gs.unit_type(u).can_move)
            .count();
    let threat = base_pos.is_some_and(|(bx, by)| {
        gs.units.iter().any(|e| {
            e.player >= 0
                && e.player != player
                && (e.x - bx).abs() + (e.y - by).abs() <= HOLD_RADIUS + 2
        })
    });
    let hold = if plan.careful && !threat && fighters < HOLD_UNTIL {
        base_pos
    } else {
        None
    };
    let mut building = false;
    for (rank, &id) in workers.iter().enumerate() {
        let Some(u) = gs.unit(id) else { continue };
        if gs.busy(id) || pa.has(id) {
            continue;
        }
        if rank >= nharvest {
            fight(gs, paths, pa, u, plan.careful, hold);
            continue;
        }
        if let Some(a) = attack_in_range(gs, u, plan.careful) {
            order(gs, paths, pa, u, a);
            continue;
        }
        let barracks_cost = gs.utt.get(BARRACKS).cost;
        if rank == 0 && plan.army != WORKER && !has_barracks && !building && avail >= barracks_cost
        {
            building = true;
            if let Some(d) = build_dir(gs, paths, u) {
                order(gs, paths, pa, u, UnitAction::produce(d, BARRACKS));
                avail -= barracks_cost;
                continue;
            }
        }
        harvest(gs, paths, pa, u);
    }

    // Combat units.
    for u in gs.units.iter().filter(|u| own(u) && !gs.busy(u.id)) {
        let t = gs.unit_type(u);
        if t.can_attack && t.can_move && u.type_id != WORKER && !pa.has(u.id) {
            fight(gs, paths, pa, u, plan.careful, hold);
        }
    }
}

/// Issue `a` for `u`, claiming the cell it targets.
fn order(gs: &GameState, paths: &mut PathFinder, pa: &mut PlayerAction, u: &Unit, a: UnitAction) {
    if let Some((x, y)) = a.target_cell(u.x, u.y) {
        paths.claimed.push(y * gs.width + x);
    }
    pa.push(u.id, a);
}

fn open_dir(gs: &GameState, paths: &PathFinder, u: &Unit) -> Option<i32> {
    (0..4)
        .find(|&d| paths.open(gs, u.x + DX[d], u.y + DY[d]))
        .map(|d| d as i32)
}

/// A cell for a barracks: open, and not next to a resource or a base (to keep paths clear).
fn build_dir(gs: &GameState, paths: &PathFinder, u: &Unit) -> Option<i32> {
    let crowded = |x: i32, y: i32| {
        (0..4).any(|d| {
            gs.unit_at(x + DX[d], y + DY[d])
                .is_some_and(|o| o.id != u.id && !gs.unit_type(o).can_move)
        })
    };
    let open = |d: usize| paths.open(gs, u.x + DX[d], u.y + DY[d]);
    (0..4)
        .find(|&d| open(d) && !crowded(u.x + DX[d], u.y + DY[d]))
        .or_else(|| (0..4).find(|&d| open(d)))
        .map(|d| d as i32)
}

/// An attack on an enemy in range: the first found, or (careful) the one with least hp.
fn attack_in_range(gs: &GameState, u: &Unit, careful: bool) -> Option<UnitAction> {
    let t = gs.unit_type(u);
    if !t.can_attack {
        return None;
    }
    gs.units
        .iter()
        .filter(|e| e.player >= 0 && e.player != u.player && gs.in_range(u, t, e.x, e.y))
        .min_by_key(|e| if careful { e.hp } else { 0 })
        .map(|e| UnitAction::attack(e.x, e.y))
}

/// A careful plan gathers this many fighters before it attacks.
const HOLD_UNTIL: usize = 4;
/// How far from the base held fighters may stand.
const HOLD_RADIUS: i32 = 3;

fn fight(
    gs: &GameState,
    paths: &mut PathFinder,
    pa: &mut PlayerAction,
    u: &Unit,
    careful: bool,
    hold: Option<(i32, i32)>,
) {
    if let Some(a) = attack_in_range(gs, u, careful) {
        order(gs, paths, pa, u, a);
        return;
    }
    if let Some((bx, by)) = hold {
        let near = |x: i32, y: i32| (x - bx).abs() + (y - by).abs() <= HOLD_RADIUS;
        if !near(u.x, u.y)
            && let Some((d, _)) = paths.step_toward(gs, u.x, u.y, near)
        {
            order(gs, paths, pa, u, UnitAction::dir(actions::MOVE, d));
        }
        return;
    }
    let t = *gs.unit_type(u);
    let player = u.player;
    let in_reach = |x: i32, y: i32| {
        let probe = Unit { x, y, ..*u };
        gs.units
            .iter()
            .any(|e| e.player >= 0 && e.player != player && gs.in_range(&probe, &t, e.x, e.y))
    };
    if let Some((d, _)) = paths.step_toward(gs, u.x, u.y, in_reach) {
        order(gs, paths, pa, u, UnitAction::dir(actions::MOVE, d));
    }
}

fn harvest(gs: &GameState, paths: &mut PathFinder, pa: &mut PlayerAction, u: &Unit) {
    let player = u.player;
    let next_to = |x: i32, y: i32, want: &dyn Fn(&Unit) -> bool| {
        (0..4).find(|&d| gs.unit_at(x + DX[d], y + DY[d]).is_some_and(want))
    };
    let is_base = |o: &Unit| o.player == player && gs.unit_type(o).is_stockpile;
    let is_res = |o: &Unit| gs.unit_type(o).is_resource;
    if u.resources > 0 {
        if let Some(d) = next_to(u.x, u.y, &is_base) {
            order(gs, paths, pa, u, UnitAction::dir(actions::RETURN, d as i32));
        } else if let Some((d, _)) =
            paths.step_toward(gs, u.x, u.y, |x, y| next_to(x, y, &is_base).is_some())
        {
            order(gs, paths, pa, u, UnitAction::dir(actions::MOVE, d));
        }
    } else if let Some(d) = next_to(u.x, u.y, &is_res) {
        order(
            gs,
            paths,
            pa,
            u,
            UnitAction::dir(actions::HARVEST, d as i32),
        );
    } else if let Some((d, _)) =
        paths.step_toward(gs, u.x, u.y, |x, y| next_to(x, y, &is_res).is_some())
    {
        order(gs, paths, pa, u, UnitAction::dir(actions::MOVE, d));
    }
}
