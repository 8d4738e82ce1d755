//! The 2017 hand-coded expert (`deep-line-wars@5f3a679:rl/hard_code_1/Main.py`; docs/games.md 2.1).
//!
//! Called every 10 ticks, it alternates two modes:
//! - *build*: tower type = `floor(builds / 10)` among the towers of the player's level (level 0:
//!   basic, fast; an index past the end takes the last), if affordable. The site snakes from
//!   (1, 0): y moves by +-1, and when y reaches an edge (0 or H-1) x grows by 2 and the
//!   direction flips; mirrored in x for player 2. A successful build advances the snake; then,
//!   success or not, it switches to *spend*. If the tower is not affordable it stays in build.
//! - *spend*: on every 4th call (a call counter shared by both modes), buy unit type
//!   `floor(buys / 10)` (capped at the last type). If it is not affordable, reset the buy count
//!   and switch to build (that call does not advance the call counter). After every 5th buy,
//!   switch to build.
//!
//! A build site that is taken (by the opponent's tower, say) or off the map fails forever, as
//! in the original; the original would raise `IndexError` for an x past the map edge (player 1)
//! or wrap to column W-1 (player 2, numpy's negative index), here that build simply fails.

use crate::engine::{Command, Game, rules::TOWER_COUNT};

const BUILDINGS_PER_LEVEL: u32 = 10;
const SPAWNS_PER_UNIT_TYPE: u32 = 10;
const SPAWN_DELAY: u32 = 4;
const BUYS_PER_SPEND: u32 = 5;

/// The expert's state (reset every episode).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Expert {
    spending: bool,
    build_successes: u32,
    spawn_counter: u32,
    iteration: u32,
    /// The snake position for `build_successes` builds, advanced on each success.
    snake_x: i32,
    snake_y: i32,
    snake_sign: i32,
}

impl Default for Expert {
    fn default() -> Self {
        Expert::new()
    }
}

impl Expert {
    pub fn new() -> Expert {
        Expert {
            spending: false,
            build_successes: 0,
            spawn_counter: 0,
            iteration: 0,
            snake_x: 1,
            snake_y: 0,
            snake_sign: 1,
        }
    }

    pub fn reset(&mut self) {
        *self = Expert::new();
    }

    /// Towers built so far.
    pub fn builds(&self) -> u32 {
        self.build_successes
    }

    /// The tower type of the `idx`-th level among those of level 0 (`get_building_idx`).
    fn tower_kind(game: &Game, idx: usize) -> usize {
        let towers = &game.rules().towers;
        let available = towers.iter().filter(|t| t.level == 0).count().max(1);
        let pick = idx.min(available - 1);
        (0..TOWER_COUNT)
            .filter(|&k| towers[k].level == 0)
            .nth(pick)
            .unwrap_or(0)
    }

    /// The site of the expert's `n`-th tower in its own frame, for a map `height` rows high
    /// (the original's loop: start at (1, 0), `n` snake steps).
    pub fn snake_site(n: u32, height: i32) -> (i32, i32) {
        let mut e = Expert::new();
        for _ in 0..n {
            e.advance_snake(height);
        }
        (e.snake_x, e.snake_y)
    }

    fn advance_snake(&mut self, height: i32) {
        self.snake_y += self.snake_sign;
        if self.snake_y >= height - 1 || self.snake_y <= 0 {
            self.snake_x += 2;
            self.snake_sign = -self.snake_sign;
        }
    }

    /// One call of the expert for player `p` (the bridge calls it every 10 ticks). Returns the
    /// order it carried out, if any: a tower built (at its snake site, not at the cursor) or
    /// a unit bought.
    pub fn act(&mut self, game: &mut Game, p: usize) -> Option<Command> {
        let mut done = None;
        if !self.spending {
            let kind =
                Self::tower_kind(game, (self.build_successes / BUILDINGS_PER_LEVEL) as usize);
            let cost = game.rules().towers[kind].cost;
            if game.rules().affords(game.player(p).gold, cost) {
                let x = game.rel_x(p, self.snake_x);
                if game.build_tower(p, kind, x, self.snake_y) {
                    self.build_successes += 1;
                    self.advance_snake(game.height());
                    done = Some(Command::BuildTower(kind as u8));
                }
                self.spending = true;
            }
        } else if self.iteration.is_multiple_of(SPAWN_DELAY) {
            // All unit types are level 0, so `available_units()` is the whole shop.
            let units = game.rules().units.len() as u32;
            let kind = (self.spawn_counter / SPAWNS_PER_UNIT_TYPE).min(units - 1) as usize;
            if !game.can_buy_unit(p, kind) {
                self.spending = false;
                self.spawn_counter = 0;
                return None;
            }
            self.spawn_counter += 1;
            game.buy_unit(p, kind);
            done = Some(Command::BuyUnit(kind as u8));
            if self.spawn_counter.is_multiple_of(BUYS_PER_SPEND) {
                self.spending = false;
            }
        }
        self.iteration += 1;
        done
    }
}
