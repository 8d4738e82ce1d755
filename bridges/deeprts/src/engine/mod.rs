//! The native Deep RTS engine (docs/games.md §1): a plain Rust module that knows nothing about the
//! plugin SDK's bridge side, so benchmarks and tests drive it directly.
//!
//! One [`Game::update`] is one tick: every live unit runs its state, then lava burns, then the
//! defeat rule is evaluated. Everything a game needs is allocated in [`Game::new`]; ticks,
//! actions and resets never allocate.

pub mod actions;
pub mod combat;
pub mod config;
mod economy;
pub mod events;
mod lifecycle;
pub mod map;
mod movement;
pub mod pathfinding;
pub mod player;
pub mod terrain;
pub mod units;

use bot_host_sdk::Rng;

pub use actions::{Action, ActionSet};
pub use config::GameConfig;
pub use events::{EventLog, GameEvent};
pub use map::{Map, MapError, TILE_KINDS, TileKind};
pub use pathfinding::PathFinder;
pub use player::{Player, PlayerStats};
pub use terrain::Terrain;
pub use units::{Goal, NONE, Unit, UnitKind, UnitState};

/// Most players a game supports.
pub const MAX_PLAYERS: usize = 8;

/// Events kept per [`Game::clear_events`] period; more are counted as dropped.
pub const EVENT_CAPACITY: usize = 256;

/// One game: map, units, players and the random stream of its combat rolls.
///
/// Not `Clone` on purpose: a cloned `Vec` keeps its length but not its capacity, and a game
/// must never allocate while it plays; build every game with [`Game::new`].
#[derive(Debug)]
pub struct Game {
    pub(crate) config: GameConfig,
    pub(crate) map: Map,
    pub(crate) terrain: Terrain,
    pub(crate) units: Vec<Unit>,
    /// Live unit slots in creation order (the update order).
    pub(crate) live: Vec<u16>,
    pub(crate) free: Vec<u16>,
    pub(crate) players: Vec<Player>,
    pub(crate) rng: Rng,
    /// Damage rolls of the lockstep peer instead of `rng` (`Game::use_peer_rolls`).
    pub(crate) peer_rolls: Option<combat::PeerRolls>,
    pub(crate) path: PathFinder,
    pub(crate) events: EventLog,
    /// Build lists per unit kind, compacted by the unit toggles (§1.1).
    pub(crate) build_lists: [[Option<UnitKind>; 3]; 6],
    /// Something that can defeat a player happened (a death, a purchase, outside access): the
    /// defeat rule is evaluated at the end of the tick only then.
    pub(crate) defeat_check: bool,
    /// Lava damage per tick, 0 when the map has no lava (the check is skipped then).
    lava_damage: i32,
    /// Ticks a walking unit waits on a tile, indexed by its walk modifier in halves (0, 1, 2).
    pub(crate) walk_ticks: [u32; 3],
    next_uid: u32,
    ticks: u64,
    terminal: bool,
    winner: Option<usize>,
}

impl Game {
    /// A game of `players` players on `map` (which needs at least that many spawn tiles), reset
    /// with `seed`.
    pub fn new(map: &Map, config: GameConfig, players: usize, seed: u64) -> Result<Game, String> {
        config.validate()?;
        if players == 0 || players > MAX_PLAYERS {
            return Err(format!("{players} players: a game has 1..={MAX_PLAYERS}"));
        }
        if map.spawns.len() < players {
            return Err(format!(
                "{}: {} spawn tile(s) but {players} players",
                map.name,
                map.spawns.len()
            ));
        }
        let tiles = map.tiles.len();
        // Every live unit stands on its own tile, except workers inside constructions and
        // units in training (at most one per building), so twice the tile count is enough.
        let max_units = 2 * tiles + 4 * players;
        let combat = config.combat_interval();
        let mut g = Game {
            build_lists: build_lists(&config),
            terrain: Terrain::new(map),
            map: map.clone(),
            units: vec![Unit::new(0, UnitKind::Peasant, 0, combat); max_units],
            live: Vec::with_capacity(max_units),
            free: Vec::with_capacity(max_units),
            players: (0..players).map(|_| Player::new(max_units)).collect(),
            rng: Rng::seed(seed),
            peer_rolls: None,
            path: PathFinder::new(tiles),
            events: EventLog::with_capacity(EVENT_CAPACITY),
            lava_damage: if map.tiles.contains(&TileKind::Lava) {
                config.lava_damage()
            } else {
                0
            },
            walk_ticks: [0, 1, 2].map(|halves| config.walk_interval(halves)),
            defeat_check: true,
            config,
            next_uid: 0,
            ticks: 0,
            terminal: false,
            winner: None,
        };
        g.reset(seed);
        Ok(g)
    }

    /// Move player `p`'s spawn to tile (`x`, `y`) for the next [`Game::reset`] (the lava maze's
    /// start along its route). The caller picks a walkable tile; the map itself is unchanged.
    pub fn set_spawn(&mut self, p: usize, x: i32, y: i32) {
        if let Some(s) = self.map.spawns.get_mut(p) {
            *s = (x, y);
        }
    }

    /// Start a new episode: fresh terrain, one Peasant per player on its spawn tile, and a free
    /// Town Hall when `instant_town_hall` is on (§1.4).
    pub fn reset(&mut self, seed: u64) {
        self.rng = Rng::seed(seed);
        self.terrain.reset(&self.map);
        if self.config.compat_zero_resource_tiles_deplete {
            for i in 0..self.terrain.kind.len() {
                let k = match self.terrain.kind[i] {
                    TileKind::Spawn | TileKind::Desert => TileKind::Grass,
                    TileKind::Water => TileKind::Desert,
                    k => k,
                };
                self.terrain.set_kind(i, k);
            }
        }
        self.live.clear();
        self.free.clear();
        self.free.extend((0..self.units.len() as u16).rev());
        self.next_uid = 0;
        self.ticks = 0;
        self.terminal = false;
        self.winner = None;
        self.defeat_check = true;
        self.events.clear();
        let c = &self.config;
        let (g, l, s, f) = (c.start_gold, c.start_lumber, c.start_stone, c.start_food);
        for p in &mut self.players {
            p.reset(g, l, s, f);
        }
        for p in 0..self.players.len() {
            let (x, y) = self.map.spawns[p];
            let Some(slot) = self.create_unit(UnitKind::Peasant, p) else {
                continue;
            };
            self.players[p].food_used += 1;
            let tile = self.terrain.idx(x, y);
            self.place(slot, tile);
            self.units[slot as usize].state = UnitState::Idle;
            self.players[p].selected = slot;
            if self.config.instant_town_hall {
                self.build(slot, 0, true);
            }
        }
        self.events.clear();
    }

    /// One tick (`Game::update()` of the original, without its wall-clock throttle).
    pub fn update(&mut self) {
        if self.terminal {
            return;
        }
        let lava = self.lava_damage;
        let mut i = 0;
        loop {
            // Skip idle units without touching anything else: on a map without lava they
            // have nothing to do this tick, and most units are idle most of the time.
            if lava == 0 {
                let (live, units) = (&self.live, &self.units);
                while i < live.len() && units[live[i] as usize].state == UnitState::Idle {
                    i += 1;
                }
            }
            let Some(&slot) = self.live.get(i) else {
                break;
            };
            let state = self.units[slot as usize].state;
            if state != UnitState::Idle {
                self.update_unit(slot, state);
            }
            if lava > 0 {
                self.burn(slot, lava);
            }
            // A death removes a slot from `live`; only step on if ours is still at `i`.
            if self.live.get(i) == Some(&slot) {
                i += 1;
            }
        }
        self.ticks += 1;
        if self.defeat_check {
            // Outside changes (scenario setup through `player_mut`); in play the defeat rule
            // runs only at a death, as in the original.
            self.defeat_check = false;
            for p in 0..self.players.len() {
                self.evaluate_player(p);
            }
        }
    }

    /// Lava burns a unit whose anchor tile is lava (§1.2, `Tile.cpp`).
    fn burn(&mut self, slot: u16, lava: i32) {
        let u = &self.units[slot as usize];
        if u.state != UnitState::Dead && u.placed {
            let anchor = self.terrain.idx(u.x as i32, u.y as i32);
            if self.terrain.kind[anchor as usize] == TileKind::Lava {
                self.apply_damage(slot, lava, None);
            }
        }
    }

    fn update_unit(&mut self, slot: u16, state: UnitState) {
        match state {
            UnitState::Idle | UnitState::Despawned => {}
            UnitState::Dead => self.kill(slot),
            UnitState::Spawning => self.update_spawning(slot),
            UnitState::Walking => self.update_walking(slot),
            UnitState::Harvesting => self.update_harvesting(slot),
            UnitState::Building => self.update_building(slot),
            UnitState::Combat => self.update_combat(slot),
        }
    }

    /// After a death of one of `owner`'s units (the original's `Dead::update`): the defeat
    /// rule for that player (§1.4), then the terminal signal. The game ends once any player is
    /// defeated; the original ends it only when exactly one is, which misses simultaneous
    /// defeats (`compat_terminal_exactly_one` asks for that).
    pub(crate) fn evaluate_after_death(&mut self, owner: usize) {
        let p = &mut self.players[owner];
        if !p.defeated && !p.still_playing() {
            p.defeated = true;
        }
        self.evaluate_terminal();
    }

    fn evaluate_player(&mut self, p: usize) {
        let pl = &mut self.players[p];
        if !pl.defeated && !pl.still_playing() {
            pl.defeated = true;
        }
        self.evaluate_terminal();
    }

    fn evaluate_terminal(&mut self) {
        if !self.config.terminal_signal || self.terminal {
            return;
        }
        let lost = |p: &Player| p.defeated || !p.still_playing();
        let c = self.players.iter().filter(|p| lost(p)).count();
        let end = if self.config.compat_terminal_exactly_one {
            c == 1
        } else {
            c >= 1
        };
        if !end {
            return;
        }
        self.terminal = true;
        let mut best: Option<(usize, f64)> = None;
        let mut tie = false;
        for (i, p) in self.players.iter().enumerate().filter(|(_, p)| !lost(p)) {
            let s = p.score();
            match best {
                Some((_, b)) if s < b => {}
                Some((_, b)) if s == b => tie = true,
                _ => {
                    best = Some((i, s));
                    tie = false;
                }
            }
        }
        self.winner = if tie { None } else { best.map(|(i, _)| i) };
    }

    // ---- read access for scenarios, observations, bots and tests ----

    pub fn config(&self) -> &GameConfig {
        &self.config
    }

    pub fn map(&self) -> &Map {
        &self.map
    }

    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    pub fn width(&self) -> i32 {
        self.terrain.width
    }

    pub fn height(&self) -> i32 {
        self.terrain.height
    }

    pub fn players(&self) -> &[Player] {
        &self.players
    }

    pub fn player(&self, p: usize) -> &Player {
        &self.players[p]
    }

    /// Mutable player access for scenario setup and tests (resources, food).
    pub fn player_mut(&mut self, p: usize) -> &mut Player {
        self.defeat_check = true;
        &mut self.players[p]
    }

    pub fn unit(&self, slot: u16) -> &Unit {
        &self.units[slot as usize]
    }

    /// Live unit slots in creation (update) order.
    pub fn live_units(&self) -> &[u16] {
        &self.live
    }

    /// The unit standing on (x, y), if any.
    pub fn unit_at(&self, x: i32, y: i32) -> Option<u16> {
        if !self.terrain.in_bounds(x, y) {
            return None;
        }
        let o = self.terrain.occupant[self.terrain.idx(x, y) as usize];
        (o != NONE).then_some(o)
    }

    pub fn build_list(&self, kind: UnitKind) -> &[Option<UnitKind>; 3] {
        &self.build_lists[kind.index()]
    }

    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The terminal signal fired (a player was defeated).
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }

    /// The winner once terminal (`None`: no single winner).
    pub fn winner(&self) -> Option<usize> {
        self.winner
    }

    pub fn events(&self) -> &EventLog {
        &self.events
    }

    pub fn clear_events(&mut self) {
        self.events.clear();
    }
}

fn build_lists(c: &GameConfig) -> [[Option<UnitKind>; 3]; 6] {
    let mut lists = [[None; 3]; 6];
    let compact = |items: &[(UnitKind, bool)]| {
        let mut out = [None; 3];
        for (i, k) in items
            .iter()
            .filter(|(_, on)| *on)
            .map(|(k, _)| *k)
            .enumerate()
        {
            out[i] = Some(k);
        }
        out
    };
    lists[UnitKind::Peasant.index()] = compact(&[
        (UnitKind::TownHall, true),
        (UnitKind::Farm, c.farm),
        (UnitKind::Barracks, c.barracks),
    ]);
    lists[UnitKind::TownHall.index()] = compact(&[(UnitKind::Peasant, true)]);
    lists[UnitKind::Barracks.index()] =
        compact(&[(UnitKind::Footman, c.footman), (UnitKind::Archer, c.archer)]);
    lists
}
