//! A player: resources, food, selection, its units in creation order, statistics, the defeat
//! rule and the score (docs/games.md §1.3, §1.4).

use super::units::{NONE, UnitKind};

/// Statistics the score and the scenarios read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PlayerStats {
    /// Gathered (not delivered) gold, lumber, stone.
    pub gathered: [i64; 3],
    pub damage_done: i64,
    pub damage_taken: i64,
    /// Units this player ordered (trained or built); the starting Peasant is not counted.
    pub units_created: i64,
    pub units_lost: i64,
    /// Hit points lost to attacks and lava.
    pub hp_lost: i64,
    /// Times one of this player's units entered a lava tile.
    pub lava_touches: i64,
}

#[derive(Debug, Clone)]
pub struct Player {
    pub gold: i32,
    pub lumber: i32,
    pub stone: i32,
    /// Food supplied by complete buildings plus the start food (capped by the food limit when
    /// read through [`Player::food_cap`]).
    pub food: i32,
    /// Food used by this player's mobile units, including ordered ones still in training.
    pub food_used: i32,
    /// Selected unit slot or [`NONE`] (the original's `targetedUnitID`).
    pub selected: u16,
    /// Unit slots in creation order; Next/Previous cycle through it (buildings included).
    pub units: Vec<u16>,
    /// Live units per kind (indexed by [`UnitKind::index`]).
    pub counts: [i32; 6],
    pub defeated: bool,
    pub stats: PlayerStats,
}

impl Player {
    pub(crate) fn new(capacity: usize) -> Player {
        Player {
            gold: 0,
            lumber: 0,
            stone: 0,
            food: 0,
            food_used: 0,
            selected: NONE,
            units: Vec::with_capacity(capacity),
            counts: [0; 6],
            defeated: false,
            stats: PlayerStats::default(),
        }
    }

    pub(crate) fn reset(&mut self, gold: i32, lumber: i32, stone: i32, food: i32) {
        self.gold = gold;
        self.lumber = lumber;
        self.stone = stone;
        self.food = food;
        self.food_used = 0;
        self.selected = NONE;
        self.units.clear();
        self.counts = [0; 6];
        self.defeated = false;
        self.stats = PlayerStats::default();
    }

    pub fn count(&self, kind: UnitKind) -> i32 {
        self.counts[kind.index()]
    }

    /// Peasants, Footmen and Archers alive (inside buildings and in training included).
    pub fn mobile_units(&self) -> i32 {
        self.count(UnitKind::Peasant) + self.count(UnitKind::Footman) + self.count(UnitKind::Archer)
    }

    pub fn buildings(&self) -> i32 {
        self.count(UnitKind::TownHall) + self.count(UnitKind::Barracks) + self.count(UnitKind::Farm)
    }

    /// Food available for training: the supply, capped at `food_limit` when that is not 0.
    pub fn food_cap(&self, food_limit: i32) -> i32 {
        if food_limit > 0 {
            self.food.min(food_limit)
        } else {
            self.food
        }
    }

    /// Whether the player still plays (§1.4): a Town Hall and gold ≥ 400, or Barracks and
    /// gold ≥ 600, or at least one mobile unit.
    pub fn still_playing(&self) -> bool {
        (self.count(UnitKind::TownHall) > 0 && self.gold >= 400)
            || (self.count(UnitKind::Barracks) > 0 && self.gold >= 600)
            || self.mobile_units() > 0
    }

    /// Score (§1.4): 0.5·(2·gold + lumber + 3·stone gathered) + 2·units created + units alive
    /// + max(0, 0.6·damage dealt − 0.5·damage taken).
    pub fn score(&self) -> f64 {
        let s = &self.stats;
        let gather =
            0.5 * (2.0 * s.gathered[0] as f64 + s.gathered[1] as f64 + 3.0 * s.gathered[2] as f64);
        let built = 2.0 * s.units_created as f64;
        let alive = self.units.len() as f64;
        let damage = (0.6 * s.damage_done as f64 - 0.5 * s.damage_taken as f64).max(0.0);
        gather + built + alive + damage
    }

    pub fn can_afford(&self, kind: UnitKind) -> bool {
        let s = kind.stats();
        self.gold >= s.gold && self.lumber >= s.lumber && self.stone >= s.stone
    }
}
