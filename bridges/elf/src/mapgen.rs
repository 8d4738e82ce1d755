//! Starting positions: ELF's generated map and fixed map specs (docs/games.md §3.1;
//! `engine/map.cc:GenerateMap`, `game_MC/cmd_specific.cc:CmdGenerateUnit`).

use bot_host_sdk::Rng;

use crate::game::{Game, NUM_PLAYERS};
use crate::geom::{Coord, PointF};
use crate::units::UnitType;

/// The generated map is 20x20 with no obstacles and 200 starting resource per player.
pub const GEN_SIZE: i32 = 20;
pub const GEN_INIT_RESOURCE: i32 = 200;
const RESOURCE_SPREAD: i32 = 4;
const MAX_TRIALS: usize = 100;

/// A fixed starting position (from a map file or a test).
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    pub width: i32,
    pub height: i32,
    pub walls: Vec<Coord>,
    pub resource: [i32; NUM_PLAYERS],
    /// Units in creation order: owner, type, position, hit points (None = full).
    pub units: Vec<(u8, UnitType, PointF, Option<i32>)>,
}

impl MapSpec {
    pub fn new(width: i32, height: i32) -> Self {
        MapSpec {
            width,
            height,
            walls: Vec::new(),
            resource: [0; NUM_PLAYERS],
            units: Vec::new(),
        }
    }

    pub fn unit(mut self, player: u8, ty: UnitType, x: f32, y: f32) -> Self {
        self.units.push((player, ty, PointF::new(x, y), None));
        self
    }

    pub fn resources(mut self, p0: i32, p1: i32) -> Self {
        self.resource = [p0, p1];
        self
    }
}

impl Game {
    /// Start from a fixed position. Units that do not fit (occupied spot) are skipped.
    pub fn setup(&mut self, spec: &MapSpec) {
        self.clear();
        for &w in &spec.walls {
            if self.map.is_in(w) {
                self.map.set_wall(w, true);
            }
        }
        for (p, r) in spec.resource.iter().enumerate() {
            self.players[p].resource = *r;
        }
        for &(player, ty, pos, hp) in &spec.units {
            if let Some(id) = self.add_unit(ty, pos, player)
                && let (Some(hp), Some(u)) = (hp, self.unit_mut(id))
            {
                u.hp = hp.clamp(1, u.max_hp);
            }
        }
        crate::fog::compute(self);
    }

    /// ELF's random start: bases in opposite corners, a resource within 4 cells of each base,
    /// the whole layout flipped left-right and/or up-down at random, and, when
    /// `starting_units`, up to 3 workers (p = 0.5 each), barracks (p = 0.2), a melee and a
    /// range unit (p = 0.5 each) per player. Draws happen in ELF's order.
    pub fn generate(&mut self, rng: &mut Rng, starting_units: bool) {
        self.clear();
        let mut f = |n: i32| rng.below(n as usize) as i32;
        let (w, h) = (self.map.width, self.map.height);
        let mut spots = [(Coord::default(), Coord::default()); NUM_PLAYERS];
        'retry: loop {
            for (i, spot) in spots.iter_mut().enumerate() {
                let mut found = None;
                for _ in 0..MAX_TRIALS {
                    let fi = i as f32;
                    let x1 = (f(w) as f32 / 3.0 + fi * w as f32 / 3.0 * 2.0) as i32;
                    let y1 = (f(h) as f32 / 3.0 + fi * h as f32 / 3.0 * 2.0) as i32;
                    let c1 = Coord::new(x1, y1);
                    if !self.map.can_pass_cell(c1, None, true) {
                        continue;
                    }
                    let span = 2 * RESOURCE_SPREAD + 1;
                    let c2 = Coord::new(
                        f(span) - RESOURCE_SPREAD + x1,
                        f(span) - RESOURCE_SPREAD + y1,
                    );
                    if self.map.can_pass_cell(c2, None, true) && c1 != c2 {
                        found = Some((c1, c2));
                        break;
                    }
                }
                match found {
                    Some(s) => *spot = s,
                    None => continue 'retry,
                }
            }
            break;
        }
        let flip_lr = f(2) == 0;
        let flip_ud = f(2) == 0;
        let flip = |x: i32, y: i32| {
            PointF::new(
                if flip_lr {
                    (w - 1 - x) as f32
                } else {
                    x as f32
                },
                if flip_ud {
                    (h - 1 - y) as f32
                } else {
                    y as f32
                },
            )
        };
        for (p, (base, res)) in spots.iter().enumerate() {
            self.add_unit(UnitType::Base, flip(base.x, base.y), p as u8);
            self.add_unit(UnitType::Resource, flip(res.x, res.y), p as u8);
            self.players[p].resource += GEN_INIT_RESOURCE;
        }
        if starting_units {
            for p in 0..NUM_PLAYERS as i32 {
                let place = |game: &mut Game, f: &mut dyn FnMut(i32) -> i32, ty| {
                    let x = f(6) + p * 10 + 2;
                    let y = f(6) + p * 10 + 2;
                    game.add_unit(ty, flip(x, y), p as u8);
                };
                for _ in 0..3 {
                    if f(10) >= 5 {
                        place(self, &mut f, UnitType::Worker);
                    }
                }
                if f(10) >= 8 {
                    place(self, &mut f, UnitType::Barracks);
                }
                if f(10) >= 5 {
                    place(self, &mut f, UnitType::Melee);
                }
                if f(10) >= 5 {
                    place(self, &mut f, UnitType::Range);
                }
            }
        }
        crate::fog::compute(self);
    }
}
