//! Durative orders: move, attack, gather, build (docs/games.md §3.3; `engine/cmd_specific.cc`).
//!
//! They read the game and queue immediate effects; nothing changes until those apply.

use crate::game::{DurCmd, Game, Imm, Order};
use crate::geom::PointF;
use crate::pathing::{self, Step};
use crate::units::{Cd, UnitId};

/// A gatherer arrives when its squared distance drops below this (`kGatherDist`).
pub const GATHER_DIST_SQR: f32 = 1.0;
/// A builder arrives at the site below this squared distance (`kBuildDist`).
pub const BUILD_DIST_SQR: f32 = 1.0;

const NEARBY: [(f32, f32); 12] = [
    (-1.0, 0.0),
    (1.0, 0.0),
    (0.0, -1.0),
    (0.0, 1.0),
    (-1.0, -1.0),
    (-1.0, 1.0),
    (1.0, -1.0),
    (1.0, 1.0),
    (-2.0, 0.0),
    (2.0, 0.0),
    (0.0, -2.0),
    (0.0, 2.0),
];

const MOVE_TO: u8 = 0;
const AT_WORK: u8 = 1;
const RETURNING: u8 = 2;

impl Game {
    /// The first free spot among the 12 around `p`: sides, diagonals, then two cells away.
    pub fn find_nearby_empty_place(&self, p: PointF) -> Option<PointF> {
        NEARBY
            .iter()
            .map(|&(dx, dy)| p.offset(dx, dy))
            .find(|&q| self.map.can_pass(q, None))
    }

    /// One path-planned step toward `target`; returns the squared distance *before* moving.
    /// `tick` is the running order's own tick (see [`Game::run_order`]).
    pub(crate) fn micro_move(&mut self, id: UnitId, target: PointF, tick: i32) -> f32 {
        let Some(u) = self.unit(id) else {
            return f32::MAX;
        };
        let (curr, player, speed) = (u.pos, u.player as usize, u.stats().speed);
        let dist_sqr = target.l2_sqr(curr);
        if !u.cd_passed(Cd::Move, tick) {
            return dist_sqr;
        }
        let mut waypoint = target;
        if dist_sqr > 1.0 {
            let (ok, first) = pathing::plan(
                &self.map,
                &mut self.players[player].paths,
                &mut self.scratch,
                tick,
                id,
                curr,
                target,
            );
            if ok && let Some(c) = first {
                waypoint = PointF::from_coord(c);
            }
        }
        match pathing::move_toward(&self.map, speed, id, curr, waypoint) {
            Step::To(to) => self.imm.push(Imm::Move { unit: id, to }),
            Step::Blocked => self.record_failed_move(tick),
            Step::Arrived | Step::Invalid => {}
        }
        dist_sqr
    }

    /// Run one order. `tick` is the order's own tick (ELF's `CmdBase::_tick`), which its
    /// cooldown tests, path cache and failed-move count use: the current tick, except for an
    /// order issued by an effect (a counter-attack), whose first run comes in the next tick
    /// but still carries the tick it was issued in, as in ELF.
    pub(crate) fn run_order(&mut self, c: &mut DurCmd, tick: i32) {
        match c.order {
            Order::Move(p) => {
                if self.micro_move(c.unit, p, tick) < pathing::DIST_EPS {
                    c.done = true;
                }
            }
            Order::Attack(target) => self.run_attack(c, target, tick),
            Order::Gather { base, resource } => self.run_gather(c, base, resource, tick),
            Order::Build { ty, at } => self.run_build(c, ty, at, tick),
        }
    }

    fn run_attack(&mut self, c: &mut DurCmd, target: UnitId, tick: i32) {
        let (Some(u), Some(t)) = (self.unit(c.unit), self.unit(target)) else {
            c.done = true;
            return;
        };
        if !self.rules.know_all && !self.sees(u.player, t) {
            c.done = true;
            return;
        }
        let st = u.stats();
        let (curr, target_p) = (u.pos, t.pos);
        let mut d = curr.l2_sqr(target_p);
        if self.rules.int_range_check {
            d = (d as i32) as f32;
        }
        let r = st.att_range as f32;
        let in_range = d <= r * r;
        if in_range && u.cd_passed(Cd::Attack, tick) {
            if st.att_range <= 1 {
                self.imm.push(Imm::Melee {
                    from: Some(c.unit),
                    target,
                    att: st.att,
                });
            } else {
                self.imm.push(Imm::Bullet {
                    from: c.unit,
                    target,
                    p: curr,
                    att: st.att,
                });
            }
            self.imm.push(Imm::CdStart {
                unit: c.unit,
                cd: Cd::Attack,
            });
        } else if !in_range {
            self.micro_move(c.unit, target_p, tick);
        }
    }

    fn run_gather(&mut self, c: &mut DurCmd, base: UnitId, resource: UnitId, tick: i32) {
        let (Some(b), Some(r)) = (self.unit(base), self.unit(resource)) else {
            c.done = true;
            return;
        };
        let (base_p, res_p) = (b.pos, r.pos);
        match c.state {
            MOVE_TO => {
                if self.micro_move(c.unit, res_p, tick) < GATHER_DIST_SQR {
                    self.imm.push(Imm::CdStart {
                        unit: c.unit,
                        cd: Cd::Gather,
                    });
                    c.state = AT_WORK;
                }
            }
            AT_WORK => {
                if self
                    .unit(c.unit)
                    .is_some_and(|u| u.cd_passed(Cd::Gather, tick))
                {
                    self.imm.push(Imm::Harvest {
                        resource,
                        amount: 5,
                    });
                    c.state = RETURNING;
                }
            }
            _ => {
                if self.micro_move(c.unit, base_p, tick) < GATHER_DIST_SQR {
                    let player = self.unit(c.unit).map_or(0, |u| u.player);
                    self.imm.push(Imm::Resource {
                        unit: c.unit,
                        player,
                        delta: 5,
                    });
                    c.state = MOVE_TO;
                }
            }
        }
    }

    fn run_build(
        &mut self,
        c: &mut DurCmd,
        ty: crate::units::UnitType,
        at: Option<PointF>,
        tick: i32,
    ) {
        let Some(u) = self.unit(c.unit) else {
            c.done = true;
            return;
        };
        let (curr, player) = (u.pos, u.player);
        let cost = ty.stats().cost;
        if c.state == MOVE_TO {
            let arrived = at.is_none_or(|p| curr.l2_sqr(p) < BUILD_DIST_SQR);
            if arrived {
                // Paying fails (and cancels this order) when the player cannot afford it.
                self.imm.push(Imm::Resource {
                    unit: c.unit,
                    player,
                    delta: -cost,
                });
                self.imm.push(Imm::CdStart {
                    unit: c.unit,
                    cd: Cd::Build,
                });
                c.state = AT_WORK;
            } else if let Some(p) = at
                && self.find_nearby_empty_place(p).is_some()
            {
                self.micro_move(c.unit, p, tick);
            }
        } else if u.cd_passed(Cd::Build, tick) {
            let spot = match at {
                Some(p) => Some(p),
                None => self.find_nearby_empty_place(curr),
            };
            if let Some(p) = spot {
                self.imm.push(Imm::Create {
                    ty,
                    p,
                    player,
                    cost,
                    built: true,
                });
                c.done = true;
            }
        }
    }
}
