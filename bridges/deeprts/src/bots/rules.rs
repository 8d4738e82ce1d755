//! `rules`: a scripted player that harvests, builds, trains and attacks through the 16 actions.
//!
//! Every step it picks the unit that needs an order (the selected one first), cycles the
//! selection toward it with Next/Previous, and then gives the order: one Move at a time along a
//! lava-free shortest path, Harvest or Attack when next to the target, Build when the spot is
//! right. Its spending follows a fixed priority: Town Hall, Barracks, food, a first soldier,
//! workers, then soldiers. It is deterministic and keeps its own search buffers.

use crate::engine::terrain::NEIGHBOURS;
use crate::engine::{Action, Game, NONE, PathFinder, TileKind, UnitKind, UnitState};

/// What to spend on next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Want {
    Nothing,
    Structure(UnitKind),
    Train(UnitKind),
}

const MOVES: [Action; 8] = [
    Action::MoveLeft,
    Action::MoveRight,
    Action::MoveUp,
    Action::MoveDown,
    Action::MoveUpLeft,
    Action::MoveUpRight,
    Action::MoveDownLeft,
    Action::MoveDownRight,
];

#[derive(Debug)]
pub struct RulesBot {
    finder: PathFinder,
}

impl RulesBot {
    pub fn new(tiles: usize) -> RulesBot {
        RulesBot {
            finder: PathFinder::new(tiles),
        }
    }

    pub fn act(&mut self, g: &Game, me: usize) -> Action {
        let want = self.want(g, me);
        let p = g.player(me);
        if p.selected != NONE
            && self.needs_order(g, me, p.selected, want)
            && let Some(a) = self.order(g, me, p.selected, want)
        {
            return a;
        }
        let target = p
            .units
            .iter()
            .copied()
            .find(|&s| s != p.selected && self.needs_order(g, me, s, want));
        match target {
            Some(s) => select_toward(g, me, s),
            None => Action::NoAction,
        }
    }

    /// The spending priority: a Town Hall, a second worker, Barracks, food, then soldiers with
    /// a third worker once three soldiers stand.
    fn want(&self, g: &Game, me: usize) -> Want {
        let p = g.player(me);
        let c = g.config();
        let count = |k| p.count(k);
        let soldier = if c.footman {
            Some(UnitKind::Footman)
        } else if c.archer {
            Some(UnitKind::Archer)
        } else {
            None
        };
        let soldiers = count(UnitKind::Footman) + count(UnitKind::Archer);
        let peasants = count(UnitKind::Peasant);
        let food_short = c.food_limit > 0 && p.food_used >= p.food_cap(c.food_limit);
        if count(UnitKind::TownHall) == 0 {
            return Want::Structure(UnitKind::TownHall);
        }
        if peasants < 2 && !food_short {
            return Want::Train(UnitKind::Peasant);
        }
        if c.barracks && soldier.is_some() && count(UnitKind::Barracks) == 0 {
            return Want::Structure(UnitKind::Barracks);
        }
        if food_short {
            if c.farm && !building_in_progress(g, me, UnitKind::Farm) {
                return Want::Structure(UnitKind::Farm);
            }
            return Want::Nothing;
        }
        match soldier {
            Some(_) if soldiers >= 3 && peasants < 3 => Want::Train(UnitKind::Peasant),
            Some(s) if count(UnitKind::Barracks) > 0 => Want::Train(s),
            _ if peasants < 3 => Want::Train(UnitKind::Peasant),
            _ => Want::Nothing,
        }
    }

    /// Whether unit `s` should get an order now (cheap: no search).
    fn needs_order(&self, g: &Game, me: usize, s: u16, want: Want) -> bool {
        let u = g.unit(s);
        if !u.placed {
            return false;
        }
        if u.stats().mobile && !fighting_soldier(g, s) && enemy_adjacent(g, me, s).is_some() {
            return true;
        }
        match u.kind {
            UnitKind::TownHall | UnitKind::Barracks => match want {
                Want::Train(k) => {
                    affordable(g, me, k)
                        && build_index(g, u.kind, k)
                            .is_some_and(|i| g.can_build(s, i, false).is_some())
                }
                _ => false,
            },
            UnitKind::Peasant => {
                let builder = match want {
                    Want::Structure(k) => affordable(g, me, k) && builder_of(g, me) == Some(s),
                    _ => false,
                };
                if builder {
                    matches!(u.state, UnitState::Idle | UnitState::Harvesting)
                } else {
                    u.state == UnitState::Idle
                }
            }
            UnitKind::Farm => false,
            UnitKind::Footman | UnitKind::Archer => u.state == UnitState::Idle,
        }
    }

    /// The order for the selected unit `s`, if one can be found.
    fn order(&mut self, g: &Game, me: usize, s: u16, want: Want) -> Option<Action> {
        let u = g.unit(s);
        if u.stats().mobile
            && !fighting_soldier(g, s)
            && let Some(enemy) = enemy_adjacent(g, me, s)
        {
            return Some(attack_action(g, s, enemy));
        }
        match (u.kind, want) {
            (UnitKind::TownHall | UnitKind::Barracks, Want::Train(k)) => {
                build_action(build_index(g, u.kind, k)?)
            }
            (UnitKind::Peasant, Want::Structure(k))
                if affordable(g, me, k) && builder_of(g, me) == Some(s) =>
            {
                self.order_build(g, s, k)
                    .or_else(|| self.order_harvest(g, me, s))
            }
            (UnitKind::Peasant, _) => self.order_harvest(g, me, s),
            (UnitKind::Footman | UnitKind::Archer, _) => self.order_attack(g, me, s),
            _ => None,
        }
    }

    /// Walk to the nearest spot where `kind` can be placed (preferring spots that leave
    /// resources and halls free), then build it.
    fn order_build(&mut self, g: &Game, s: u16, kind: UnitKind) -> Option<Action> {
        let u = g.unit(s);
        let idx = build_index(g, UnitKind::Peasant, kind)?;
        let here = g.terrain().idx(u.x as i32, u.y as i32);
        let idle = u.state == UnitState::Idle;
        for strict in [true, false] {
            let spot = |x: i32, y: i32, i: u16| {
                (idle || i != here) && placeable(g, kind, x, y, here, strict)
            };
            if let Some(a) = self.step_toward(g, s, spot) {
                return Some(if a == Action::NoAction {
                    build_action(idx)?
                } else {
                    a
                });
            }
        }
        None
    }

    /// Harvest gold (lumber when it runs short): walk to a tile where Harvest picks that
    /// resource, then Harvest.
    fn order_harvest(&mut self, g: &Game, me: usize, s: u16) -> Option<Action> {
        let p = g.player(me);
        let first = if p.lumber < 250 && p.gold >= 700 {
            TileKind::Lumber
        } else {
            TileKind::Gold
        };
        let second = if first == TileKind::Gold {
            TileKind::Lumber
        } else {
            TileKind::Gold
        };
        for kind in [first, second] {
            for near_hall in [true, false] {
                let t = g.terrain();
                let spot = |x: i32, y: i32, _| {
                    t.last_neighbour(x, y, |i| t.harvestable(i))
                        .is_some_and(|i| t.kind[i as usize] == kind)
                        && (!near_hall || delivers_from(g, me, x, y))
                };
                if let Some(a) = self.step_toward(g, s, spot) {
                    return Some(if a == Action::NoAction {
                        Action::Harvest
                    } else {
                        a
                    });
                }
            }
        }
        None
    }

    /// Attack an adjacent enemy, else walk toward the nearest enemy (soldiers first).
    fn order_attack(&mut self, g: &Game, me: usize, s: u16) -> Option<Action> {
        let t = g.terrain();
        let enemy_at = |i: u16, mobile_only: bool| {
            let o = t.occupant[i as usize];
            o != NONE && {
                let v = g.unit(o);
                v.owner as usize != me && (!mobile_only || v.stats().mobile)
            }
        };
        for mobile_only in [true, false] {
            let spot = |x: i32, y: i32, _| {
                t.last_neighbour(x, y, |i| enemy_at(i, mobile_only))
                    .is_some()
            };
            if let Some(a) = self.step_toward(g, s, spot) {
                return Some(if a == Action::NoAction {
                    Action::Attack
                } else {
                    a
                });
            }
        }
        None
    }

    /// `NoAction` if unit `s` already stands where `goal` holds, else the Move of the first step
    /// of a lava-free shortest path there; `None` if there is no such path.
    fn step_toward(
        &mut self,
        g: &Game,
        s: u16,
        goal: impl Fn(i32, i32, u16) -> bool,
    ) -> Option<Action> {
        let u = g.unit(s);
        let t = g.terrain();
        let start = t.idx(u.x as i32, u.y as i32);
        let mut first = [NONE; 1];
        let passable = |i: u16| t.walkable(i) && t.kind[i as usize] != TileKind::Lava;
        let found = self.finder.search(t, start, passable, goal, &mut first)?;
        if found.steps == 0 {
            return Some(Action::NoAction);
        }
        let (nx, ny) = t.xy(first[0]);
        let d = (nx - u.x as i32, ny - u.y as i32);
        let swapped = g.config().compat_swapped_diagonals;
        MOVES.into_iter().find(|m| m.delta(swapped) == Some(d))
    }
}

/// Next or Previous, whichever reaches unit `s` in fewer presses.
fn select_toward(g: &Game, me: usize, s: u16) -> Action {
    let p = g.player(me);
    let n = p.units.len() as i64;
    let Some(to) = p.units.iter().position(|&u| u == s) else {
        return Action::NoAction;
    };
    let to = to as i64;
    let (fwd, back) = match p.units.iter().position(|&u| u == p.selected) {
        Some(from) => (
            (to - from as i64).rem_euclid(n),
            (from as i64 - to).rem_euclid(n),
        ),
        None => (to + 1, n - to),
    };
    if fwd <= back {
        Action::NextUnit
    } else {
        Action::PreviousUnit
    }
}

/// Whether buying `kind` is affordable and keeps 400 gold in the bank while a Town Hall stands,
/// so the defeat rule cannot catch the player (§1.4).
fn affordable(g: &Game, me: usize, kind: UnitKind) -> bool {
    let p = g.player(me);
    // Without mobile units, a new one is what protects the player, so no reserve then.
    let exposed = p.mobile_units() == 0 && kind.stats().mobile;
    let reserve = if p.count(UnitKind::TownHall) > 0 && !exposed {
        400
    } else {
        0
    };
    p.can_afford(kind) && p.gold - kind.stats().gold >= reserve
}

/// The tile of an enemy mobile unit next to unit `s`, if any.
fn enemy_adjacent(g: &Game, me: usize, s: u16) -> Option<u16> {
    let u = g.unit(s);
    let t = g.terrain();
    t.last_neighbour(u.x as i32, u.y as i32, |i| {
        let o = t.occupant[i as usize];
        o != NONE && g.unit(o).owner as usize != me && g.unit(o).stats().mobile
    })
}

/// Whether unit `s` is already fighting a mobile unit (no need to re-target).
fn fighting_soldier(g: &Game, s: u16) -> bool {
    g.unit(s)
        .combat_target()
        .is_some_and(|t| g.unit(t).stats().mobile)
}

/// Attack the enemy on the neighbouring tile `tile`: a Move into it (auto-attack picks exactly
/// that target), or Attack when auto-attack is off.
fn attack_action(g: &Game, s: u16, tile: u16) -> Action {
    if !g.config().auto_attack {
        return Action::Attack;
    }
    let u = g.unit(s);
    let (x, y) = g.terrain().xy(tile);
    let d = (x - u.x as i32, y - u.y as i32);
    let swapped = g.config().compat_swapped_diagonals;
    MOVES
        .into_iter()
        .find(|m| m.delta(swapped) == Some(d))
        .unwrap_or(Action::Attack)
}

/// Whether a worker on (x, y) can deliver to one of the player's complete Town Halls.
fn delivers_from(g: &Game, me: usize, x: i32, y: i32) -> bool {
    g.player(me).units.iter().any(|&h| {
        let h = g.unit(h);
        if h.kind != UnitKind::TownHall || !h.placed || h.state == UnitState::Spawning {
            return false;
        }
        let (cx, cy) = h.centre();
        crate::engine::units::distance_to(x, y, cx, cy) - h.size() / 2 <= 1
    })
}

fn build_index(g: &Game, builder: UnitKind, kind: UnitKind) -> Option<usize> {
    g.build_list(builder).iter().position(|k| *k == Some(kind))
}

fn build_action(idx: usize) -> Option<Action> {
    [Action::Build0, Action::Build1, Action::Build2]
        .get(idx)
        .copied()
}

/// The worker that builds: the first placed Peasant in creation order.
fn builder_of(g: &Game, me: usize) -> Option<u16> {
    g.player(me).units.iter().copied().find(|&s| {
        let u = g.unit(s);
        u.kind == UnitKind::Peasant && u.placed
    })
}

fn building_in_progress(g: &Game, me: usize, kind: UnitKind) -> bool {
    g.player(me).units.iter().any(|&s| {
        let u = g.unit(s);
        u.kind == kind && u.state == UnitState::Spawning
    })
}

/// Whether a worker standing on (x, y) (tile `here` is where it is now) could place `kind`:
/// the footprint is on the map, free and lava-free; `strict` also keeps it off tiles next to
/// resources so harvest lanes stay open.
fn placeable(g: &Game, kind: UnitKind, x: i32, y: i32, here: u16, strict: bool) -> bool {
    let t = g.terrain();
    let n = kind.stats().size;
    let (x0, y0) = (x - n / 2, y - n / 2);
    for yy in y0..y0 + n {
        for xx in x0..x0 + n {
            if !t.in_bounds(xx, yy) {
                return false;
            }
            let i = t.idx(xx, yy);
            let own_tile = (xx, yy) == (x, y);
            if t.kind[i as usize] == TileKind::Lava {
                return false;
            }
            if !own_tile && !t.walkable(i) && i != here {
                return false;
            }
            if strict {
                for (dx, dy) in NEIGHBOURS {
                    let (ax, ay) = (xx + dx, yy + dy);
                    if !t.in_bounds(ax, ay) {
                        continue;
                    }
                    if t.harvestable(t.idx(ax, ay)) {
                        return false;
                    }
                }
            }
        }
    }
    true
}
