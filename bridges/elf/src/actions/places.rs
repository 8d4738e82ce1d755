//! Where units go: kiting for HIT_AND_RUN and the barracks site (docs/games.md §3.4;
//! `engine/rule_actor.cc:hit_and_run`, `engine/game_env.cc:FindClosestPlaceWithDistance`,
//! `FindEmptyPlaceNearby`).

use super::{ListRef, RuleActor, closest};
use crate::game::{Game, Order};
use crate::geom::{Coord, PointF};
use crate::units::UnitType;

const HIT_AND_RUN_CLOSE: f32 = 4.0;
const HIT_AND_RUN_FAR: f32 = 6.0;
const HIT_AND_RUN_KEEP_AWAY: i32 = 10;
const BARRACKS_RADIUS: i32 = 3;
const BARRACKS_MARGIN: i32 = 2;

impl RuleActor {
    pub(super) fn hit_and_run_all(&mut self, game: &Game) {
        let e = |t: UnitType| self.pre.enemy_count(t);
        let only_workers =
            e(UnitType::Melee) == 0 && e(UnitType::Range) == 0 && e(UnitType::Worker) > 0;
        let has_melee = e(UnitType::Melee) > 0;
        let first_range = self.pre.enemy[UnitType::Range.index()].first().copied();
        for (cond, targets) in [
            (only_workers, UnitType::Worker),
            (has_melee, UnitType::Melee),
        ] {
            if cond {
                for k in 0..self.pre.count(UnitType::Range) {
                    let u = self.pre.my[UnitType::Range.index()][k];
                    self.hit_and_run(game, u, targets);
                }
            }
        }
        if let Some(t) = first_range {
            let o = Order::Attack(game.units()[t as usize].id);
            self.batch(game.units(), ListRef::My(UnitType::Melee), o, false);
            self.batch(game.units(), ListRef::My(UnitType::Range), o, false);
        }
    }

    /// Kite: attack when farther than dist^2 6, run to a cell 10 steps from every target when
    /// closer than dist^2 4 (`RuleActor::hit_and_run`).
    fn hit_and_run(&mut self, game: &Game, me: u16, targets: UnitType) {
        let units = game.units();
        let u = units[me as usize];
        let list = std::mem::take(&mut self.pre.enemy[targets.index()]);
        if let Some(t) = closest(units, &list, u.pos, f32::MAX) {
            let d = units[t as usize].pos.l2_sqr(u.pos);
            let tid = units[t as usize].id;
            if d > HIT_AND_RUN_FAR {
                self.store(&u, Order::Attack(tid));
            }
            if d < HIT_AND_RUN_CLOSE {
                match self.place_at_distance(game, u.pos, HIT_AND_RUN_KEEP_AWAY, &list) {
                    Some(p) => self.store(&u, Order::Move(p)),
                    None => self.store(&u, Order::Attack(tid)),
                }
            }
        }
        self.pre.enemy[targets.index()] = list;
    }

    /// `GameEnv::FindClosestPlaceWithDistance`: a breadth-first wave of `dist` steps from the
    /// targets' cells over free cells; of the last wave, the cell nearest to `p`.
    fn place_at_distance(
        &mut self,
        game: &Game,
        p: PointF,
        dist: i32,
        targets: &[u16],
    ) -> Option<PointF> {
        let m = &game.map;
        self.dist.clear();
        self.dist.resize(m.cells(), 0);
        self.current.clear();
        for &t in targets {
            let c = game.units()[t as usize].pos.to_coord();
            if m.is_in(c) {
                self.dist[m.loc(c)] = 0;
                self.current.push(m.loc(c));
            }
        }
        const DX: [i32; 4] = [1, 0, -1, 0];
        const DY: [i32; 4] = [0, 1, 0, -1];
        for d in 1..=dist {
            self.next.clear();
            for k in 0..self.current.len() {
                let c = m.coord(self.current[k]);
                for i in 0..4 {
                    let n = Coord::new(c.x + DX[i], c.y + DY[i]);
                    if m.can_pass_cell(n, None, true) {
                        let l = m.loc(n);
                        if self.dist[l] == 0 || self.dist[l] > d {
                            self.next.push(l);
                            self.dist[l] = d;
                        }
                    }
                }
            }
            std::mem::swap(&mut self.current, &mut self.next);
        }
        let mut best = (m.width * m.height) as f32;
        let mut out = None;
        for &l in &self.current {
            let q = PointF::from_coord(m.coord(l));
            let d = q.l2_sqr(p);
            if best > d {
                best = d;
                out = Some(q);
            }
        }
        out
    }
}

/// `GameEnv::FindEmptyPlaceNearby`: scan the square of radius 3 around `p` for a free point at
/// least 2 from the edge. Each axis is scanned starting from the side of the map centre: a base
/// left of the centre (`x < width / 2`, integer halves as in ELF) tries `x + 3` first and ends
/// at `x - 3`, a base right of it the reverse; the same for `y` (inner loop).
pub fn find_empty_place_nearby(game: &Game, p: PointF) -> Option<PointF> {
    let r = BARRACKS_RADIUS;
    let toward_centre = |v: f32, size: i32| if v < (size / 2) as f32 { -1 } else { 1 };
    let sx = toward_centre(p.x, game.map.width);
    let sy = toward_centre(p.y, game.map.height);
    let mut dx = -sx * r;
    while dx != sx * r + sx {
        let mut dy = -sy * r;
        while dy != sy * r + sy {
            let q = p.offset(dx as f32, dy as f32);
            if game.map.can_pass(q, None) && game.map.is_in_margin(q.to_coord(), BARRACKS_MARGIN) {
                return Some(q);
            }
            dy += sy;
        }
        dx += sx;
    }
    None
}
