//! The Deep Warehouse engine: plain Rust, no SDK types, faithful to `cair/deep-warehouse`
//! (the rules are `docs/warehouse.md`, cited here as §n).
//!
//! A [`World`] is one warehouse: a W x H grid (x the column, y the row, row 0 at the top; walls
//! only outside the border), taxis that occupy one cell each, delivery points and one order per
//! taxi. [`World::tick`] is the original's `Environment.update()`: every taxi in insertion order
//! runs its heuristic (co-agents), its motion and collisions, then its task evaluation or task
//! request. Taxi 0 is the learner: the caller gives it an action with [`World::act`] before the
//! tick. Spawn cells and orders come from a [`Source`]: one seeded generator, or a recorded
//! script (lockstep replay of traces of the original).
//!
//! The engine never panics on what a caller can pass (actions are a typed enum, configs are
//! checked by [`World::new`]), never allocates in a tick once warmed up, and never draws
//! randomness from anywhere but its [`Source`] and its own seeded side-step stream.

pub mod map;
pub mod mt;
pub mod observe;
pub mod render;
pub mod source;

pub use map::{Map, MapError, SpawnStrategy};
pub use source::{OrderDraw, Script, Source};

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// The most taxis one world holds (occupants are stored as `u16`).
pub const MAX_TAXIS: usize = 65_000;

/// `Agent.MAX_SPEED` (`agent.py:11`): it cancels out of the motion formula, but the formula
/// keeps its operation order for bit-compatibility.
const MAX_SPEED: f64 = 750.0;

/// The five actions (`action_space.py:5-16`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Action {
    Left = 0,
    Right = 1,
    Up = 2,
    Down = 3,
    Noop = 4,
}

impl Action {
    pub const ALL: [Action; 5] = [
        Action::Left,
        Action::Right,
        Action::Up,
        Action::Down,
        Action::Noop,
    ];
    pub const DIRECTIONS: [Action; 4] = [Action::Left, Action::Right, Action::Up, Action::Down];
    pub const NAMES: [&'static str; 5] = ["left", "right", "up", "down", "noop"];

    /// The action of index `i` (0..=4), `None` otherwise (BUG-1 fixed: there is no action 5).
    pub fn from_index(i: i64) -> Option<Action> {
        Action::ALL.get(usize::try_from(i).ok()?).copied()
    }

    pub fn index(self) -> usize {
        self as usize
    }

    /// The grid step of a direction: UP is y - 1 (row 0 at the top); NOOP is (0, 0).
    pub fn delta(self) -> (i32, i32) {
        match self {
            Action::Left => (-1, 0),
            Action::Right => (1, 0),
            Action::Up => (0, -1),
            Action::Down => (0, 1),
            Action::Noop => (0, 0),
        }
    }
}

/// Taxi states (`agent.py:14-23`), with the original's numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum State {
    Idle = 0,
    Moving = 1,
    Pickup = 2,
    Delivery = 3,
    Destroyed = 4,
    Inactive = 5,
}

impl State {
    /// DESTROYED or INACTIVE: off the grid, ignores actions, gets no task.
    pub fn is_down(self) -> bool {
        matches!(self, State::Destroyed | State::Inactive)
    }
}

/// `taxi_control` (`agent.py:51-60`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Acceleration 1.0, deceleration 1.0.
    Constant,
    /// Acceleration 0.33, deceleration 0.25: taxis coast.
    ConstantAcceleration,
}

impl Control {
    pub const NAMES: [&'static str; 2] = ["constant", "constant_acceleration"];

    pub fn from_name(s: &str) -> Option<Control> {
        match s {
            "constant" => Some(Control::Constant),
            "constant_acceleration" => Some(Control::ConstantAcceleration),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Control::NAMES[self as usize]
    }

    /// (acceleration, deceleration).
    pub fn rates(self) -> (f64, f64) {
        match self {
            Control::Constant => (1.0, 1.0),
            Control::ConstantAcceleration => (0.33, 0.25),
        }
    }
}

/// Who decides for a taxi inside the engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaxiKind {
    /// A plain `Agent`: acts only through [`World::act`] (the learner, taxi 0).
    Plain,
    /// A `ManhattanAgent`: picks its own action in each tick (§12).
    Manhattan,
}

/// The original's behaviour where it is a bug (§20); `false` everywhere is the corrected rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Compat {
    /// BUG-5: proximity sensors wrap around at negative offsets (NumPy indexing).
    pub sensor_wrap: bool,
    /// BUG-7: a reset keeps every taxi's order, picked-up progress included.
    pub keep_tasks_on_reset: bool,
    /// BUG-8: a (re)spawn keeps the fractional motion progress.
    pub keep_progress_on_spawn: bool,
    /// BUG-18: with no heading, PICKUP/DELIVERY is never cleared (the +1-every-tick exploit).
    pub pickup_exploit: bool,
}

impl Compat {
    pub const NONE: Compat = Compat {
        sensor_wrap: false,
        keep_tasks_on_reset: false,
        keep_progress_on_spawn: false,
        pickup_exploit: false,
    };
    pub const ALL: Compat = Compat {
        sensor_wrap: true,
        keep_tasks_on_reset: true,
        keep_progress_on_spawn: true,
        pickup_exploit: true,
    };
}

/// Everything a world is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub width: i32,
    pub height: i32,
    /// Non-empty, inside the grid; the scheduler samples uniformly from this list.
    pub delivery_points: Vec<(i32, i32)>,
    pub spawn: SpawnStrategy,
    /// All taxis: taxi 0 is the plain learner, taxis 1.. are Manhattan co-agents.
    pub taxis: usize,
    /// Ticks per second (the motion ratio is 1/tps).
    pub tps: u32,
    pub control: Control,
    /// Destroyed co-agents come back on a free spawn cell, with a fresh order, at the end of
    /// the tick (the original stores `taxi_respawn` and never reads it, BUG-14).
    pub respawn: bool,
    /// Co-agents wait (NOOP) instead of driving into an occupied cell, and side-step after
    /// [`BLOCKED_TICKS`] blocked ticks (not in the original, §21).
    pub wait_if_blocked: bool,
    /// Proximity sensors report the border as an obstacle (instead of "empty").
    pub sensor_walls: bool,
    pub compat: Compat,
}

/// Blocked ticks after which a waiting co-agent side-steps.
pub const BLOCKED_TICKS: u8 = 3;

impl Config {
    /// A config of `map` with `taxis` taxis and the corrected rules.
    pub fn new(map: &Map, taxis: usize) -> Config {
        Config {
            width: map.width,
            height: map.height,
            delivery_points: map.delivery_points.clone(),
            spawn: map.spawn,
            taxis,
            tps: 1,
            control: Control::Constant,
            respawn: false,
            wait_if_blocked: false,
            sensor_walls: false,
            compat: Compat::NONE,
        }
    }

    /// Spawn cells of this config's strategy.
    pub fn spawn_cells(&self) -> usize {
        match self.spawn {
            SpawnStrategy::Random => (self.width * self.height) as usize,
            SpawnStrategy::Location => self.width as usize * if self.height > 1 { 2 } else { 1 },
        }
    }

    /// Check the config; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        let (w, h) = (self.width, self.height);
        if !(map::MIN_WIDTH..=map::MAX_SIDE).contains(&w) {
            return Err(format!(
                "width {w} is outside {}..={}",
                map::MIN_WIDTH,
                map::MAX_SIDE
            ));
        }
        if !(map::MIN_HEIGHT..=map::MAX_SIDE).contains(&h) {
            return Err(format!(
                "height {h} is outside {}..={} (orders need rows 2..H-1)",
                map::MIN_HEIGHT,
                map::MAX_SIDE
            ));
        }
        if self.delivery_points.is_empty() {
            return Err("no delivery points".into());
        }
        if let Some((i, p)) = self
            .delivery_points
            .iter()
            .enumerate()
            .find(|(_, p)| p.0 < 0 || p.1 < 0 || p.0 >= w || p.1 >= h)
        {
            return Err(format!(
                "delivery point {i} ({}, {}) is outside the {w}x{h} grid",
                p.0, p.1
            ));
        }
        if self.taxis == 0 {
            return Err("taxis is 0 (at least the learner)".into());
        }
        if self.taxis > MAX_TAXIS {
            return Err(format!("taxis {} is more than {MAX_TAXIS}", self.taxis));
        }
        let cells = self.spawn_cells();
        if self.taxis > cells {
            return Err(format!(
                "{} taxis do not fit the {} spawn cells of the {} strategy on {w}x{h} \
                 (the original raises \"There is no available spawn points!\", BUG-4)",
                self.taxis,
                cells,
                self.spawn.name()
            ));
        }
        if self.tps == 0 {
            return Err("tps is 0".into());
        }
        Ok(())
    }
}

/// One order: pick up at (x0, y0), deliver at (x1, y1) (`scheduler.py:10-94`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Order {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    pub picked_up: bool,
}

impl Order {
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Order {
        Order {
            x0,
            y0,
            x1,
            y1,
            picked_up: false,
        }
    }

    /// The current target: the delivery point once picked up, the pickup point before.
    pub fn target(&self) -> (i32, i32) {
        if self.picked_up {
            (self.x1, self.y1)
        } else {
            (self.x0, self.y0)
        }
    }
}

/// One taxi (`agent.py`).
#[derive(Debug, Clone, PartialEq)]
pub struct Taxi {
    pub kind: TaxiKind,
    /// The cell, meaningful only while `on_grid`.
    pub x: i32,
    pub y: i32,
    pub on_grid: bool,
    pub state: State,
    /// The current heading (`action`), a direction or `None`.
    pub heading: Option<Action>,
    /// `action_intensity`, 0..=1.
    pub thrust: f64,
    /// `action_progress`, the fractional progress towards the next cell.
    pub progress: f64,
    pub task: Option<Order>,
    pub total_pickups: u32,
    pub total_deliveries: u32,
    pub total_actions: u64,
    blocked: u8,
    /// A side-step in progress: the direction and the presses left.
    sidestep: Option<(Action, u8)>,
}

impl Taxi {
    fn new(kind: TaxiKind) -> Taxi {
        Taxi {
            kind,
            x: -1,
            y: -1,
            on_grid: false,
            state: State::Inactive,
            heading: None,
            thrust: 0.0,
            progress: 0.0,
            task: None,
            total_pickups: 0,
            total_deliveries: 0,
            total_actions: 0,
            blocked: 0,
            sidestep: None,
        }
    }

    /// The cell, if on the grid.
    pub fn cell(&self) -> Option<(i32, i32)> {
        self.on_grid.then_some((self.x, self.y))
    }
}

/// Why a taxi was destroyed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cause {
    /// It drove out of the grid.
    Wall,
    /// It drove into taxi `.0` (both are destroyed).
    Rammed(usize),
    /// Taxi `.0` drove into it.
    RammedBy(usize),
}

/// What happened in the last tick (or reset), in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// Taxi picked up its order at (x, y).
    Pickup { taxi: usize, x: i32, y: i32 },
    /// Taxi delivered its order at (x, y).
    Delivery { taxi: usize, x: i32, y: i32 },
    /// Taxi was destroyed: at its own cell (wall, rammed by), or entering (x, y) (rammed).
    Crash {
        taxi: usize,
        cause: Cause,
        x: i32,
        y: i32,
    },
    /// Taxi was handed a fresh order.
    Order { taxi: usize },
    /// A destroyed co-agent came back at (x, y).
    Respawn { taxi: usize, x: i32, y: i32 },
}

/// A reset that cannot deploy every taxi (a script named a bad cell, or no free cell is left).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpawnError(pub String);

impl std::fmt::Display for SpawnError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SpawnError {}

const EMPTY: u16 = 0;

/// One warehouse.
#[derive(Debug, Clone)]
pub struct World {
    cfg: Config,
    ratio: f64,
    acc: f64,
    decel: f64,
    /// Per cell `y*W + x`: 0 when empty, else taxi index + 1.
    occ: Vec<u16>,
    /// Spawn cells (flat indices) in the original's order; `is_spawn` per cell.
    spawn_cells: Vec<u32>,
    is_spawn: Vec<bool>,
    taxis: Vec<Taxi>,
    on_grid: usize,
    ticks: u64,
    source: Source,
    /// The side-step stream of waiting co-agents (never touches `source`).
    aux: Pcg64Mcg,
    events: Vec<Event>,
}

impl World {
    /// A world of `cfg`, every taxi off the grid until [`World::reset`].
    pub fn new(cfg: Config) -> Result<World, String> {
        cfg.validate()?;
        let (acc, decel) = cfg.control.rates();
        let cells = (cfg.width * cfg.height) as usize;
        let spawn_cells = cfg.spawn.cells(cfg.width, cfg.height);
        let mut is_spawn = vec![false; cells];
        for &c in &spawn_cells {
            is_spawn[c as usize] = true;
        }
        let taxis = (0..cfg.taxis)
            .map(|i| {
                Taxi::new(if i == 0 {
                    TaxiKind::Plain
                } else {
                    TaxiKind::Manhattan
                })
            })
            .collect();
        Ok(World {
            ratio: 1.0 / cfg.tps as f64,
            acc,
            decel,
            occ: vec![EMPTY; cells],
            spawn_cells,
            is_spawn,
            taxis,
            on_grid: 0,
            ticks: 0,
            source: Source::seeded(0),
            aux: Pcg64Mcg::seed_from_u64(0),
            events: Vec::with_capacity(4 * cfg.taxis + 8),
            cfg,
        })
    }

    pub fn config(&self) -> &Config {
        &self.cfg
    }

    pub fn width(&self) -> i32 {
        self.cfg.width
    }

    pub fn height(&self) -> i32 {
        self.cfg.height
    }

    /// Ticks since the last reset (BUG-22 fixed: per world, reset by `reset`).
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    pub fn taxis(&self) -> &[Taxi] {
        &self.taxis
    }

    pub fn taxi(&self, i: usize) -> &Taxi {
        &self.taxis[i]
    }

    /// Taxis on the grid.
    pub fn on_grid(&self) -> usize {
        self.on_grid
    }

    pub fn events(&self) -> &[Event] {
        &self.events
    }

    pub fn source(&self) -> &Source {
        &self.source
    }

    pub fn source_mut(&mut self) -> &mut Source {
        &mut self.source
    }

    /// The taxi on (x, y), if any (`None` outside the grid too).
    #[inline]
    pub fn occupant(&self, x: i32, y: i32) -> Option<usize> {
        if x < 0 || y < 0 || x >= self.cfg.width || y >= self.cfg.height {
            return None;
        }
        match self.occ[(y * self.cfg.width + x) as usize] {
            EMPTY => None,
            o => Some(o as usize - 1),
        }
    }

    /// The original's `Environment.is_terminal()`: any taxi DESTROYED or INACTIVE (BUG-13).
    pub fn any_down(&self) -> bool {
        self.taxis.iter().any(|t| t.state.is_down())
    }

    /// Start an episode with the seeded source: the spawn cells, orders and side-steps of the
    /// episode follow from `seed` alone.
    pub fn reset(&mut self, seed: u64) -> Result<(), SpawnError> {
        self.source.reseed(seed);
        self.aux = Pcg64Mcg::seed_from_u64(seed ^ 0x5EED_51DE_57E9);
        self.reset_inner()
    }

    /// Start an episode drawing from `source` (a script replays a recorded episode).
    pub fn reset_with(&mut self, source: Source) -> Result<(), SpawnError> {
        self.source = source;
        self.reset_inner()
    }

    /// The original's `reset()` (§13): despawn every taxi, deploy every INACTIVE one in order,
    /// then hand an order to every live taxi without one.
    fn reset_inner(&mut self) -> Result<(), SpawnError> {
        self.ticks = 0;
        self.events.clear();
        let keep_tasks = self.cfg.compat.keep_tasks_on_reset;
        self.occ.fill(EMPTY);
        self.on_grid = 0;
        for t in &mut self.taxis {
            t.on_grid = false;
            t.x = -1;
            t.y = -1;
            t.state = State::Inactive;
            t.heading = None;
            t.thrust = 0.0;
            t.blocked = 0;
            t.sidestep = None;
            if !keep_tasks {
                t.task = None;
            }
        }
        for i in 0..self.taxis.len() {
            let cell = self.draw_spawn(i)?;
            self.spawn(i, cell);
            let t = &mut self.taxis[i];
            t.total_pickups = 0;
            t.total_deliveries = 0;
            t.total_actions = 0;
        }
        for i in 0..self.taxis.len() {
            if self.taxis[i].task.is_none() {
                self.give_task(i);
            }
        }
        Ok(())
    }

    /// Put taxi `i` on `cell` (free), IDLE.
    fn spawn(&mut self, i: usize, cell: u32) {
        let w = self.cfg.width;
        let keep = self.cfg.compat.keep_progress_on_spawn;
        let t = &mut self.taxis[i];
        t.x = cell as i32 % w;
        t.y = cell as i32 / w;
        t.on_grid = true;
        t.state = State::Idle;
        t.heading = None;
        t.thrust = 0.0;
        t.blocked = 0;
        t.sidestep = None;
        if !keep {
            t.progress = 0.0;
        }
        self.occ[cell as usize] = i as u16 + 1;
        self.on_grid += 1;
    }

    /// A free spawn cell for taxi `i`, from the source.
    fn draw_spawn(&mut self, i: usize) -> Result<u32, SpawnError> {
        let free = self.free_spawn_cells();
        if free == 0 {
            return Err(SpawnError(format!(
                "no free spawn cell for taxi {i} (\"There is no available spawn points!\")"
            )));
        }
        let w = self.cfg.width;
        match &mut self.source {
            Source::Seeded(rng) => {
                let n = self.spawn_cells.len();
                // Rejection while at least a quarter of the spawn cells are free: uniform over
                // the free cells, with no list built; else the k-th free cell.
                if free * 4 >= n {
                    loop {
                        let c = self.spawn_cells[source::below(rng, n)];
                        if self.occ[c as usize] == EMPTY {
                            return Ok(c);
                        }
                    }
                }
                let mut k = source::below(rng, free);
                for &c in &self.spawn_cells {
                    if self.occ[c as usize] == EMPTY {
                        if k == 0 {
                            return Ok(c);
                        }
                        k -= 1;
                    }
                }
                Err(SpawnError("spawn cell count out of step".into()))
            }
            Source::Script(s) => {
                let Some((x, y)) = s.next_spawn() else {
                    return Err(SpawnError(format!(
                        "the script has no spawn cell left for taxi {i}"
                    )));
                };
                if x < 0 || y < 0 || x >= w || y >= self.cfg.height {
                    return Err(SpawnError(format!(
                        "script spawn cell ({x}, {y}) of taxi {i} is outside the grid"
                    )));
                }
                let c = (y * w + x) as u32;
                if !self.is_spawn[c as usize] {
                    return Err(SpawnError(format!(
                        "script spawn cell ({x}, {y}) of taxi {i} is not a spawn cell of the {} \
                         strategy",
                        self.cfg.spawn.name()
                    )));
                }
                if self.occ[c as usize] != EMPTY {
                    return Err(SpawnError(format!(
                        "script spawn cell ({x}, {y}) of taxi {i} is occupied"
                    )));
                }
                Ok(c)
            }
        }
    }

    fn free_spawn_cells(&self) -> usize {
        match self.cfg.spawn {
            SpawnStrategy::Random => self.occ.len() - self.on_grid,
            SpawnStrategy::Location => self
                .spawn_cells
                .iter()
                .filter(|&&c| self.occ[c as usize] == EMPTY)
                .count(),
        }
    }

    /// Hand taxi `i` a fresh order (the OnDemandScheduler, BUG-11 replaced: always fresh).
    fn give_task(&mut self, i: usize) {
        let o = self
            .source
            .order(self.cfg.width, self.cfg.height, &self.cfg.delivery_points);
        self.taxis[i].task = Some(o);
        self.events.push(Event::Order { taxi: i });
    }

    /// Give taxi `i` exactly `order` (tools and lockstep replay of a recorded reset).
    pub fn assign_order(&mut self, i: usize, order: Order) {
        self.taxis[i].task = Some(order);
    }

    /// `do_action` (§8): count it; ignore it when down or NOOP; a first press sets the
    /// heading; a different direction turns only while IDLE (no thrust that tick); the same
    /// direction adds thrust.
    pub fn act(&mut self, i: usize, a: Action) {
        let acc = self.acc;
        let t = &mut self.taxis[i];
        t.total_actions += 1;
        if t.state.is_down() || a == Action::Noop {
            return;
        }
        let heading = *t.heading.get_or_insert(a);
        if a != heading {
            if t.state == State::Idle {
                t.heading = Some(a);
            }
        } else {
            let v = t.thrust + acc;
            t.thrust = if v < 1.0 { v } else { 1.0 };
        }
    }

    /// The Manhattan heuristic for taxi `i` (§12): no order, NOOP; else correct x first
    /// (LEFT/RIGHT), then y (UP/DOWN), else NOOP.
    pub fn manhattan_action(&self, i: usize) -> Action {
        let t = &self.taxis[i];
        let (Some(task), true) = (&t.task, t.on_grid) else {
            return Action::Noop;
        };
        let (tx, ty) = task.target();
        let (dx, dy) = (t.x - tx, t.y - ty);
        if dx != 0 {
            if dx > 0 { Action::Left } else { Action::Right }
        } else if dy != 0 {
            if dy > 0 { Action::Up } else { Action::Down }
        } else {
            Action::Noop
        }
    }

    /// A co-agent's choice: the heuristic, or with `wait_if_blocked` NOOP in front of an
    /// occupied cell and a side-step to a free side after [`BLOCKED_TICKS`] blocked ticks.
    fn coagent_action(&mut self, i: usize) -> Action {
        let a = self.manhattan_action(i);
        if !self.cfg.wait_if_blocked {
            return a;
        }
        let (x, y) = (self.taxis[i].x, self.taxis[i].y);
        let free = |w: &World, d: Action| {
            let (dx, dy) = d.delta();
            let (nx, ny) = (x + dx, y + dy);
            nx >= 0
                && ny >= 0
                && nx < w.cfg.width
                && ny < w.cfg.height
                && w.occ[(ny * w.cfg.width + nx) as usize] == EMPTY
        };
        if let Some((d, left)) = self.taxis[i].sidestep {
            self.taxis[i].sidestep = None;
            if free(self, d) {
                if left > 1 {
                    self.taxis[i].sidestep = Some((d, left - 1));
                }
                return d;
            }
        }
        if a == Action::Noop || free(self, a) {
            self.taxis[i].blocked = 0;
            return a;
        }
        let t = &mut self.taxis[i];
        t.blocked = t.blocked.saturating_add(1);
        if t.blocked < BLOCKED_TICKS {
            return Action::Noop;
        }
        t.blocked = 0;
        let sides = match a {
            Action::Left | Action::Right => [Action::Up, Action::Down],
            _ => [Action::Left, Action::Right],
        };
        let open = [free(self, sides[0]), free(self, sides[1])];
        let d = match open {
            [true, true] => sides[source::below(&mut self.aux, 2)],
            [true, false] => sides[0],
            [false, true] => sides[1],
            [false, false] => return Action::Noop,
        };
        // A press in a new direction only turns (one tick), the next one moves.
        let presses = if self.taxis[i].heading == Some(d) {
            1
        } else {
            2
        };
        if presses > 1 {
            self.taxis[i].sidestep = Some((d, presses - 1));
        }
        d
    }

    /// One `Environment.update()` (§0): every taxi in order runs automate (co-agents), update
    /// (motion, collisions) and its task evaluation or request; then destroyed co-agents
    /// respawn if the config says so.
    pub fn tick(&mut self) {
        self.ticks += 1;
        self.events.clear();
        for i in 0..self.taxis.len() {
            if self.taxis[i].kind == TaxiKind::Manhattan {
                let a = self.coagent_action(i);
                self.act(i, a);
            }
            self.update(i);
            if self.taxis[i].task.is_some() {
                self.evaluate(i);
            } else if !self.taxis[i].state.is_down() {
                self.give_task(i);
            }
        }
        if self.cfg.respawn {
            self.respawn_coagents();
        }
    }

    fn respawn_coagents(&mut self) {
        for i in 1..self.taxis.len() {
            if !self.taxis[i].state.is_down() {
                continue;
            }
            // No free cell: it stays down and tries again after the next tick.
            let Ok(cell) = self.draw_spawn(i) else {
                return;
            };
            self.spawn(i, cell);
            let t = &self.taxis[i];
            self.events.push(Event::Respawn {
                taxi: i,
                x: t.x,
                y: t.y,
            });
            if self.taxis[i].task.is_none() {
                self.give_task(i);
            }
        }
    }

    /// `Agent.update()` (§9): housekeeping, motion with the original's f64 operation order,
    /// and collisions (§10).
    fn update(&mut self, i: usize) {
        let pickup_exploit = self.cfg.compat.pickup_exploit;
        let (w, h) = (self.cfg.width, self.cfg.height);
        let t = &mut self.taxis[i];
        // BUG-18 fixed: a live taxi leaves PICKUP/DELIVERY at its next update.
        if !pickup_exploit && matches!(t.state, State::Pickup | State::Delivery) {
            t.state = State::Idle;
        }
        match t.state {
            State::Inactive => return,
            State::Destroyed => {
                t.state = State::Inactive;
                return;
            }
            _ => {}
        }
        let Some(heading) = t.heading else {
            return;
        };
        t.progress += ((t.thrust * MAX_SPEED) / MAX_SPEED) * self.ratio;
        // `int()` truncates; progress is never negative.
        let steps = t.progress as i64;
        t.progress -= steps as f64;
        let (dx, dy) = heading.delta();
        let steps = steps.min(i32::MAX as i64) as i32;
        let (nx, ny) = (
            t.x.saturating_add(dx.saturating_mul(steps)),
            t.y.saturating_add(dy.saturating_mul(steps)),
        );
        t.state = State::Moving;
        if nx < 0 || ny < 0 || nx >= w || ny >= h {
            let (x, y) = (t.x, t.y);
            self.crash(i, Cause::Wall, x, y);
            return;
        }
        let target = (ny * w + nx) as usize;
        let o = self.occ[target];
        if o != EMPTY && o as usize - 1 != i {
            let j = o as usize - 1;
            // The occupant first, then the mover (`agent.py:184-189`).
            self.crash(j, Cause::RammedBy(i), nx, ny);
            self.crash(i, Cause::Rammed(j), nx, ny);
            return;
        }
        let from = (t.y * w + t.x) as usize;
        self.occ[from] = EMPTY;
        self.occ[target] = i as u16 + 1;
        t.x = nx;
        t.y = ny;
        let v = t.thrust - self.decel;
        t.thrust = if v > 0.0 { v } else { 0.0 };
        if t.thrust == 0.0 {
            t.state = State::Idle;
        }
    }

    /// `crash()`: abort the order, clear heading and thrust (not the progress, BUG-8), leave
    /// the grid, DESTROYED.
    fn crash(&mut self, i: usize, cause: Cause, x: i32, y: i32) {
        let w = self.cfg.width;
        let t = &mut self.taxis[i];
        t.task = None;
        t.heading = None;
        t.thrust = 0.0;
        t.blocked = 0;
        t.sidestep = None;
        if t.on_grid {
            self.occ[(t.y * w + t.x) as usize] = EMPTY;
            t.on_grid = false;
            t.x = -1;
            t.y = -1;
            self.on_grid -= 1;
        }
        t.state = State::Destroyed;
        self.events.push(Event::Crash {
            taxi: i,
            cause,
            x,
            y,
        });
    }

    /// `Order.evaluate()` (§11): at the pickup cell pick up (PICKUP), at the delivery cell with
    /// the goods deliver (DELIVERY, no order until the next tick's request).
    fn evaluate(&mut self, i: usize) {
        let t = &mut self.taxis[i];
        let Some(task) = &mut t.task else { return };
        if !t.on_grid || (t.x, t.y) != task.target() {
            return;
        }
        let (x, y) = (t.x, t.y);
        if task.picked_up {
            t.task = None;
            t.state = State::Delivery;
            t.total_deliveries += 1;
            self.events.push(Event::Delivery { taxi: i, x, y });
        } else {
            task.picked_up = true;
            t.state = State::Pickup;
            t.total_pickups += 1;
            self.events.push(Event::Pickup { taxi: i, x, y });
        }
    }

    /// The cell taxi `i` would be on after its next tick if it played `a` (NOOP for none) and
    /// nothing stood in its way: `None` if it is off the grid or would leave it.
    pub fn predict(&self, i: usize, a: Action) -> Option<(i32, i32)> {
        let t = &self.taxis[i];
        if !t.on_grid {
            return None;
        }
        let mut heading = t.heading;
        let mut thrust = t.thrust;
        if a != Action::Noop {
            let h = *heading.get_or_insert(a);
            if a != h {
                if t.state == State::Idle {
                    heading = Some(a);
                }
            } else {
                let v = thrust + self.acc;
                thrust = if v < 1.0 { v } else { 1.0 };
            }
        }
        let Some(h) = heading else {
            return Some((t.x, t.y));
        };
        let p = t.progress + ((thrust * MAX_SPEED) / MAX_SPEED) * self.ratio;
        let steps = (p as i64).min(i32::MAX as i64) as i32;
        let (dx, dy) = h.delta();
        let (nx, ny) = (t.x + dx * steps, t.y + dy * steps);
        (nx >= 0 && ny >= 0 && nx < self.cfg.width && ny < self.cfg.height).then_some((nx, ny))
    }
}

/// exp3 `Reward0` (§15): the learner's reward for its state after the tick, and whether that
/// state ends its episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rewards {
    pub idle: f64,
    pub moving: f64,
    pub pickup: f64,
    pub delivery: f64,
    pub crash: f64,
    pub inactive: f64,
}

impl Rewards {
    /// exp3 Reward0: -0.00001 idle, +0.00001 moving, +1 pickup, +5 delivery, -10 destroyed
    /// (terminal), 0 inactive (terminal).
    pub const REWARD0: Rewards = Rewards {
        idle: -0.00001,
        moving: 0.00001,
        pickup: 1.0,
        delivery: 5.0,
        crash: -10.0,
        inactive: 0.0,
    };

    pub fn of(&self, s: State) -> (f64, bool) {
        match s {
            State::Idle => (self.idle, false),
            State::Moving => (self.moving, false),
            State::Pickup => (self.pickup, false),
            State::Delivery => (self.delivery, false),
            State::Destroyed => (self.crash, true),
            State::Inactive => (self.inactive, true),
        }
    }
}
