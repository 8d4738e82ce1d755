//! The game's config flags (docs/games.md §1.7) and the compatibility switches for the original's
//! bugs (docs/games.md §6).

use super::map::TileKind;

/// Engine flags. [`GameConfig::original_defaults`] is the original's `Config::defaults()`.
#[derive(Debug, Clone, PartialEq)]
pub struct GameConfig {
    /// Ticks per walked tile, per hit; harvesting takes half of it per resource unit.
    pub tick_modifier: u32,
    /// The first Peasant of every player builds a free Town Hall at reset.
    pub instant_town_hall: bool,
    /// Build and training times are 0.
    pub instant_building: bool,
    /// After a delivery the worker goes back to its resource; a move into a resource harvests it.
    pub harvest_forever: bool,
    /// A move into an enemy attacks it.
    pub auto_attack: bool,
    /// Cap on a player's food; 0 disables the food check entirely (§1.2).
    pub food_limit: i32,
    /// Unit toggles: compact the build lists (§1.1).
    pub farm: bool,
    pub barracks: bool,
    pub footman: bool,
    pub archer: bool,
    pub start_gold: i32,
    pub start_lumber: i32,
    pub start_stone: i32,
    pub start_food: i32,
    /// Resource units gained per harvest interval (the original's yield modifier, 0..=10).
    pub yield_modifier: i32,
    /// Lava damage per tick is `ceil(1 × tile_damage_modifier)`.
    pub tile_damage_modifier: f32,
    /// End the game when a player is defeated (§1.4).
    pub terminal_signal: bool,
    /// Compatibility: the original's swapped MoveUpRight / MoveDownLeft (§1.3).
    pub compat_swapped_diagonals: bool,
    /// The unit a build or training order creates becomes its player's selection. The original
    /// never does this (only its start Peasant is selected); the bridge turns it on for the
    /// `seed13` action set, which has no selection actions (`options.rs`).
    pub select_created_units: bool,
    /// Compatibility: PreviousUnit from the first unit (or from no selection) takes unit
    /// `(2^64 − 1) mod n` — the original's `-1 % size()` in unsigned arithmetic — instead of
    /// the last.
    pub compat_previous_unit_wrap: bool,
    /// Compatibility: a unit killed this tick, still on its tile until its next update, takes
    /// orders; an order replaces its Dead state and it stays in the game with 0 hp.
    pub compat_dead_units_take_orders: bool,
    /// Compatibility: the game ends only when exactly one player is defeated (two defeated at
    /// once never end it).
    pub compat_terminal_exactly_one: bool,
    /// Compatibility: a worker gathers from its remembered tile without checking that it is
    /// still a resource or still next to it (after a blocked walk it gathers from afar; a tile
    /// another worker depleted still yields its old resource).
    pub compat_harvest_unchecked: bool,
    /// Compatibility: a Peasant inside the structure it builds frees its food until it comes
    /// out, so training can take the player past its food.
    pub compat_builder_frees_food: bool,
    /// Compatibility: a structure supplies its food from the moment it is ordered, not when it
    /// is complete.
    pub compat_food_at_order: bool,
    /// Compatibility: a new order keeps the states the unit had queued behind a walk (a move
    /// ordered during a harvest walk resumes the harvest when it ends).
    pub compat_orders_keep_queue: bool,
    /// Compatibility: a walk keeps the steps a combat chase had left, so a later walk can stop
    /// after that many steps.
    pub compat_stale_walk_steps: bool,
    /// Compatibility: every tile without resources starts in its "depleted" form, as the
    /// original's `Tile` constructor and `Tile::reset` put it (`resources <= 0` →
    /// `setDepleted`): Spawn becomes Grass (walkable), Water becomes Desert (walkable, fast),
    /// Desert becomes Grass.
    pub compat_zero_resource_tiles_deplete: bool,
    /// Compatibility: walks plan their path with the original's Jump Point Search
    /// (`util/JPS.h`: step cost `max(|dx|, |dy|)`, a Manhattan estimate, which overestimates,
    /// a greedy straight try first), which among equally short paths picks other tiles than a
    /// breadth-first search and is not always shortest; by default a walk takes a shortest path.
    pub compat_jps_paths: bool,
    /// Compatibility: the free Town Hall of `instant_town_hall` is paid (500 gold, 250
    /// lumber): the original's `Unit::build(idx, ignoreCost)` skips only the check that the
    /// player can afford it, not the payment.
    pub compat_instant_town_hall_paid: bool,
}

impl GameConfig {
    /// The original's `Config::defaults()`.
    pub fn original_defaults() -> GameConfig {
        GameConfig {
            tick_modifier: 10,
            instant_town_hall: false,
            instant_building: true,
            harvest_forever: true,
            auto_attack: true,
            food_limit: 100,
            farm: true,
            barracks: false,
            footman: true,
            archer: false,
            start_gold: 1500,
            start_lumber: 750,
            start_stone: 0,
            start_food: 1,
            yield_modifier: 1,
            tile_damage_modifier: 1.0,
            terminal_signal: true,
            compat_swapped_diagonals: false,
            select_created_units: false,
            compat_previous_unit_wrap: false,
            compat_dead_units_take_orders: false,
            compat_terminal_exactly_one: false,
            compat_harvest_unchecked: false,
            compat_builder_frees_food: false,
            compat_food_at_order: false,
            compat_orders_keep_queue: false,
            compat_stale_walk_steps: false,
            compat_zero_resource_tiles_deplete: false,
            compat_jps_paths: false,
            compat_instant_town_hall_paid: false,
        }
    }

    /// This config with every `compat_*` switch on: the original's behaviour, bugs included
    /// (what the lockstep comparison with the original runs).
    pub fn with_original_bugs(mut self) -> GameConfig {
        self.compat_swapped_diagonals = true;
        self.compat_previous_unit_wrap = true;
        self.compat_dead_units_take_orders = true;
        self.compat_terminal_exactly_one = true;
        self.compat_harvest_unchecked = true;
        self.compat_builder_frees_food = true;
        self.compat_food_at_order = true;
        self.compat_orders_keep_queue = true;
        self.compat_stale_walk_steps = true;
        self.compat_zero_resource_tiles_deplete = true;
        self.compat_jps_paths = true;
        self.compat_instant_town_hall_paid = true;
        self
    }

    /// Ticks per harvested resource unit: `0.5 × tickModifier`, at least 1.
    pub fn harvest_interval(&self) -> u32 {
        self.tick_modifier.div_ceil(2).max(1)
    }

    /// Ticks per hit: `1 × tickModifier`, at least 1.
    pub fn combat_interval(&self) -> u32 {
        self.tick_modifier.max(1)
    }

    /// Ticks a walking unit waits on a tile whose walk modifier is `halves / 2` before it
    /// steps on: `ceil(tickModifier × modifier)` (the original's `Walking::update` counts
    /// `walking_timer` up while it is below `walking_interval × getWalkModifier()`), 0 for a
    /// modifier of 0.
    pub fn walk_interval(&self, halves: u32) -> u32 {
        (self.tick_modifier * halves).div_ceil(2)
    }

    /// Ticks from a walking unit's arrival on a tile of `kind` to its arrival on the next one:
    /// its wait ([`GameConfig::walk_interval`]) and the tick of the step. On grass that is
    /// `tickModifier + 1` (11 by default), on desert and lava `ceil(tickModifier / 2) + 1`, and
    /// 1 on the spawn tile (modifier 0).
    pub fn ticks_per_tile(&self, kind: TileKind) -> u32 {
        self.walk_interval(kind.walk_halves()) + 1
    }

    /// Lava damage per tick on lava.
    pub fn lava_damage(&self) -> i32 {
        self.tile_damage_modifier.max(0.0).ceil() as i32
    }

    /// Build or training time of a unit with `build_ticks` (§1.1).
    pub fn build_time(&self, build_ticks: u32) -> u32 {
        if self.instant_building {
            0
        } else {
            build_ticks * self.tick_modifier
        }
    }

    /// Check ranges; the message names the flag.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=1000).contains(&self.tick_modifier) {
            return Err(format!(
                "tick_modifier = {} is outside 1..=1000",
                self.tick_modifier
            ));
        }
        if self.food_limit < 0 {
            return Err(format!("food_limit = {} is negative", self.food_limit));
        }
        for (name, v) in [
            ("start_gold", self.start_gold),
            ("start_lumber", self.start_lumber),
            ("start_stone", self.start_stone),
            ("start_food", self.start_food),
        ] {
            if !(0..=1_000_000).contains(&v) {
                return Err(format!("{name} = {v} is outside 0..=1000000"));
            }
        }
        if !(0..=10).contains(&self.yield_modifier) {
            return Err(format!(
                "yield_modifier = {} is outside 0..=10",
                self.yield_modifier
            ));
        }
        if !(0.0..=10_000.0).contains(&self.tile_damage_modifier) {
            return Err(format!(
                "tile_damage_modifier = {} is outside 0..=10000",
                self.tile_damage_modifier
            ));
        }
        Ok(())
    }
}

impl Default for GameConfig {
    fn default() -> Self {
        GameConfig::original_defaults()
    }
}
