//! The game's config flags (docs/games.md §1.7) and the compatibility switches for the original's
//! bugs (docs/games.md §6).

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
        }
    }

    /// Ticks per harvested resource unit: `0.5 × tickModifier`, at least 1.
    pub fn harvest_interval(&self) -> u32 {
        self.tick_modifier.div_ceil(2).max(1)
    }

    /// Ticks per hit: `1 × tickModifier`, at least 1.
    pub fn combat_interval(&self) -> u32 {
        self.tick_modifier.max(1)
    }

    /// Ticks to leave a tile whose walk modifier is `halves / 2`, at least 1.
    pub fn walk_interval(&self, halves: u32) -> u32 {
        (self.tick_modifier * halves).div_ceil(2).max(1)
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
