//! The game state and its tick loop (docs/games.md 2.1; `Game.update`, `Player.update`).
//!
//! One tick updates player 1 then player 2. A player's update, in the original's order: income,
//! one spawn-queue entry, its towers fire at the opponent's units, then its units march (units
//! flagged for removal are removed instead). Health checks follow the original: player 2 is
//! checked right after player 1's update (so player 2 does not update in a tick it lost), player
//! 1 after both; the tick limit is checked first and decides on health, a tie going to player 1.

use std::collections::VecDeque;

use super::combat::Tower;
use super::events::{EventKind, EventLog, GameEvent};
use super::map::MapSize;
use super::rng::GameRng;
use super::rules::Rules;
use super::units::Unit;

/// Queued purchases per player are capped (a purchase beyond it is refused); the original's
/// queue is unbounded, but a full column plus 256 waiting units never occurs in practice.
pub const QUEUE_CAP: usize = 256;

/// Everything that fixes one game: rules, map, tick limit and the event log's capacity.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GameConfig {
    pub rules: Rules,
    pub map: MapSize,
    /// Ticks after which the game is decided on health; 0 = no limit. Default 6000
    /// (600 game-seconds at 10 ticks per second).
    pub tick_limit: u32,
    /// Events kept per [`EventLog::clear`]; 0 records none.
    pub event_capacity: usize,
}

impl GameConfig {
    pub fn new(rules: Rules) -> GameConfig {
        GameConfig {
            rules,
            map: MapSize::DEFAULT,
            tick_limit: 6000,
            event_capacity: 0,
        }
    }

    /// The tick at which the limit ends the game (one later with `compat_tick_limit`).
    pub fn effective_tick_limit(&self) -> Option<u32> {
        match self.tick_limit {
            0 => None,
            l => Some(l + self.rules.compat.tick_limit as u32),
        }
    }
}

/// One player's state. Coordinates are absolute; player 2 (index 1) marches toward x = 0.
#[derive(Debug, Clone)]
pub struct Player {
    pub health: i32,
    pub gold: i64,
    pub income: i64,
    /// Ticks until the next income payment.
    pub income_counter: u32,
    /// Units in the order they were created (towers target the oldest first).
    pub units: Vec<Unit>,
    pub towers: Vec<Tower>,
    /// Purchased units waiting for a free spawn row (unit types).
    pub queue: VecDeque<u8>,
    pub cursor_x: i32,
    pub cursor_y: i32,
    /// Statistics: units placed on the map, kills, health lost.
    pub units_sent: u32,
    pub kills: u32,
    pub health_lost: i32,
}

impl Player {
    fn new(cells: usize) -> Player {
        Player {
            health: 0,
            gold: 0,
            income: 0,
            income_counter: 0,
            units: Vec::with_capacity(256),
            towers: Vec::with_capacity(cells),
            queue: VecDeque::with_capacity(QUEUE_CAP),
            cursor_x: 0,
            cursor_y: 0,
            units_sent: 0,
            kills: 0,
            health_lost: 0,
        }
    }

    /// Units still on the map (neither dead nor through the goal).
    pub fn live_units(&self) -> impl Iterator<Item = &Unit> {
        self.units.iter().filter(|u| !u.despawn)
    }
}

/// How a game ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    pub winner: usize,
    /// Decided on health at the tick limit rather than by a player reaching 0 health.
    pub by_tick_limit: bool,
}

/// A Deep Line Wars game between player 0 (marching right) and player 1 (marching left).
#[derive(Debug, Clone)]
pub struct Game {
    pub(crate) cfg: GameConfig,
    pub(crate) w: i32,
    pub(crate) h: i32,
    pub(crate) mid: (i32, i32),
    pub(crate) tick: u32,
    pub(crate) players: [Player; 2],
    /// Per cell (`y * W + x`): 0 = empty, else `1 + owner * TOWER_COUNT + tower type`.
    pub(crate) tower_grid: Vec<u8>,
    /// `compat_spawn_grid`: the original's one-unit-per-cell layer (`map[1]`), nonzero = taken.
    pub(crate) unit_grid: Vec<u8>,
    /// The largest column distance within tower range (3).
    pub(crate) range_columns: i32,
    /// Scratch for `towers_fire`: the targetable enemy units as (x, y, index), rebuilt on
    /// every call (no state: kept only so that the tick never allocates).
    pub(crate) targets: Vec<(i32, i32, u32)>,
    pub(crate) outcome: Option<Outcome>,
    pub(crate) rng: GameRng,
    pub events: EventLog,
}

/// Mutable references to player `p` and its opponent.
pub(crate) fn pair_mut(players: &mut [Player; 2], p: usize) -> (&mut Player, &mut Player) {
    let (a, b) = players.split_at_mut(1);
    if p == 0 {
        (&mut a[0], &mut b[0])
    } else {
        (&mut b[0], &mut a[0])
    }
}

impl Game {
    /// A game ready to [`Game::reset`].
    pub fn new(cfg: GameConfig) -> Game {
        let map = cfg.map;
        let cells = map.cells();
        let mut g = Game {
            w: map.width as i32,
            h: map.height as i32,
            mid: map.mid_columns(),
            tick: 0,
            players: [Player::new(cells), Player::new(cells)],
            tower_grid: vec![0; cells],
            unit_grid: vec![0; cells],
            range_columns: super::combat::range_columns(cfg.rules.range_sq),
            targets: Vec::new(),
            outcome: None,
            rng: GameRng::new(0),
            events: EventLog::new(cfg.event_capacity),
            cfg,
        };
        g.reset(0);
        g
    }

    /// Start a new game from `seed` and play the ticks before the first decision (10 in the
    /// 2017 rules, where agents first act after tick 10; none in HEAD).
    pub fn reset(&mut self, seed: u64) {
        let r = &self.cfg.rules;
        for p in 0..2 {
            let spawn = self.spawn_x(p);
            let start_y = if r.cursor_start_mid { self.h / 2 } else { 0 };
            let pl = &mut self.players[p];
            pl.health = r.start_health;
            pl.gold = r.start_gold;
            pl.income = r.start_income;
            pl.income_counter = r.income_period;
            pl.units.clear();
            pl.towers.clear();
            pl.queue.clear();
            pl.cursor_x = spawn;
            pl.cursor_y = start_y;
            pl.units_sent = 0;
            pl.kills = 0;
            pl.health_lost = 0;
        }
        self.tower_grid.fill(0);
        self.unit_grid.fill(0);
        self.tick = 0;
        self.outcome = None;
        self.rng = GameRng::new(seed);
        self.events.clear();
        for _ in 0..self.cfg.rules.first_decision_tick {
            self.tick();
        }
    }

    /// Advance one tick (a no-op once the game is over).
    pub fn tick(&mut self) {
        if self.outcome.is_some() {
            return;
        }
        self.tick += 1;
        self.update_player(0);
        if self.players[1].health <= 0 {
            self.finish(0, false);
            return;
        }
        self.update_player(1);
        if let Some(limit) = self.cfg.effective_tick_limit()
            && self.tick >= limit
        {
            // np.argmax over healths: the first maximum, so a tie goes to player 1.
            let winner = usize::from(self.players[1].health > self.players[0].health);
            self.finish(winner, true);
            return;
        }
        if self.players[0].health <= 0 {
            self.finish(1, false);
        }
    }

    fn update_player(&mut self, p: usize) {
        self.pay_income(p);
        self.process_queue(p);
        self.towers_fire(p);
        self.decay_towers(p);
        self.advance_units(p);
    }

    fn finish(&mut self, winner: usize, by_tick_limit: bool) {
        self.outcome = Some(Outcome {
            winner,
            by_tick_limit,
        });
        let e = GameEvent::new(EventKind::GameOver, winner).value(by_tick_limit as u8 as f32);
        self.events.push(e);
    }

    pub fn config(&self) -> &GameConfig {
        &self.cfg
    }

    pub fn rules(&self) -> &Rules {
        &self.cfg.rules
    }

    pub fn width(&self) -> i32 {
        self.w
    }

    pub fn height(&self) -> i32 {
        self.h
    }

    /// The mid column(s) `(lo, hi)`.
    pub fn mid_columns(&self) -> (i32, i32) {
        self.mid
    }

    /// Ticks played since the reset.
    pub fn ticks(&self) -> u32 {
        self.tick
    }

    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    pub fn is_over(&self) -> bool {
        self.outcome.is_some()
    }

    pub fn player(&self, p: usize) -> &Player {
        &self.players[p]
    }

    /// Mutable access for tests and scenario set-ups (rules are not re-checked).
    pub fn player_mut(&mut self, p: usize) -> &mut Player {
        &mut self.players[p]
    }

    /// Whether built-in bots act at the current tick (`ticks % 10 == 0`).
    pub fn bot_due(&self) -> bool {
        self.tick.is_multiple_of(self.cfg.rules.bot_period)
    }

    /// Column where player `p`'s units appear.
    #[inline]
    pub fn spawn_x(&self, p: usize) -> i32 {
        if p == 0 { 0 } else { self.w - 1 }
    }

    /// Column where player `p`'s units score.
    #[inline]
    pub fn goal_x(&self, p: usize) -> i32 {
        self.spawn_x(1 - p)
    }

    /// Player `p`'s marching direction.
    #[inline]
    pub fn direction(&self, p: usize) -> i32 {
        if p == 0 { 1 } else { -1 }
    }

    /// Absolute x to player `p`'s own frame (own spawn at 0) and back: mirrored for player 2.
    #[inline]
    pub fn rel_x(&self, p: usize, x: i32) -> i32 {
        if p == 0 { x } else { self.w - 1 - x }
    }

    #[inline]
    pub(crate) fn cell(&self, x: i32, y: i32) -> usize {
        (y * self.w + x) as usize
    }

    /// The tower at `(x, y)`: `(owner, type)`.
    pub fn tower_at(&self, x: i32, y: i32) -> Option<(usize, usize)> {
        if x < 0 || y < 0 || x >= self.w || y >= self.h {
            return None;
        }
        match self.tower_grid[self.cell(x, y)] {
            0 => None,
            v => {
                let v = (v - 1) as usize;
                Some((v / super::rules::TOWER_COUNT, v % super::rules::TOWER_COUNT))
            }
        }
    }

    /// Record an event from outside the engine (the bridge's refused orders).
    pub fn log_event(&mut self, e: GameEvent) {
        self.events.push(e);
    }
}
