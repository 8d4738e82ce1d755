//! The rule sets as data: unit and tower tables, economy constants and the compatibility
//! switches that bring back the 2017 original's bugs (docs/games.md sections 2.1 and 2.2).
//!
//! Every timer here is an integer number of ticks. The original keeps float counters that start
//! at `tps / speed`, lose 1 per tick and trigger at `<= 0`; that triggers after exactly
//! `ceil(tps / speed)` ticks, which is what [`period`] computes.

/// Ticks per game-second (`config.py: ticks_per_second`).
pub const TICKS_PER_SECOND: u32 = 10;

/// Which version of the game's rules to play.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RuleSet {
    /// The paper-era original, `deep-line-wars@5f3a679` (docs/games.md 2.1).
    Paper2017,
    /// The later rules of `deep-line-wars@3277cc2` (docs/games.md 2.2).
    Head,
}

impl RuleSet {
    pub const NAMES: &'static [&'static str] = &["2017", "head"];

    pub fn parse(name: &str) -> Option<RuleSet> {
        match name {
            "2017" => Some(RuleSet::Paper2017),
            "head" => Some(RuleSet::Head),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            RuleSet::Paper2017 => "2017",
            RuleSet::Head => "head",
        }
    }
}

/// A unit type (`units.json`): ground units marching one column per `move_period` ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitType {
    pub name: &'static str,
    pub hp: i32,
    pub armor: i32,
    pub cost: i64,
    /// `ceil(tps / speed)`: 10 for speed 1, 9 for speed 1.2.
    pub move_period: i32,
}

/// A tower type (`buildings.json`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TowerType {
    pub name: &'static str,
    pub dmg_min: i32,
    pub dmg_max: i32,
    pub pen: i32,
    /// `ceil(tps / attack_speed)`: 4, 3 and 2 ticks in 2017; 0 (every tick) in HEAD.
    pub reload_period: i32,
    pub cost: i64,
    /// Player level needed; only the expert's shop respects it (docs/games.md 2.1).
    pub level: u8,
    /// Hit points in hundredths, so that HEAD's 0.01 %-per-tick decay stays an integer.
    pub hp_centi: i32,
}

/// `ceil(tps * 10 / speed_tenths)`: the integer tick period of a float counter.
pub const fn period(speed_tenths: u32) -> i32 {
    if speed_tenths == 0 {
        return 0;
    }
    let num = TICKS_PER_SECOND * 10;
    num.div_ceil(speed_tenths) as i32
}

pub const UNIT_COUNT: usize = 4;
pub const TOWER_COUNT: usize = 3;

const fn unit(name: &'static str, hp: i32, armor: i32, cost: i64, speed_tenths: u32) -> UnitType {
    UnitType {
        name,
        hp,
        armor,
        cost,
        move_period: period(speed_tenths),
    }
}

const fn tower(
    name: &'static str,
    dmg: (i32, i32),
    pen: i32,
    attack_speed_tenths: u32,
    cost: i64,
    level: u8,
) -> TowerType {
    TowerType {
        name,
        dmg_min: dmg.0,
        dmg_max: dmg.1,
        pen,
        reload_period: period(attack_speed_tenths),
        cost,
        level,
        hp_centi: 100 * 100,
    }
}

/// 2017 units: hp 20/40/60/100, armor 2/4/4/6, cost 10/20/40/100, speed 1/1/1/1.2.
pub const UNITS_2017: [UnitType; UNIT_COUNT] = [
    unit("militia", 20, 2, 10, 10),
    unit("footman", 40, 4, 20, 10),
    unit("grunt", 60, 4, 40, 10),
    unit("armored_grunt", 100, 6, 100, 12),
];

/// HEAD units (`entity.py`): the same but hp 40/80/140/190.
pub const UNITS_HEAD: [UnitType; UNIT_COUNT] = [
    unit("militia", 40, 2, 10, 10),
    unit("footman", 80, 4, 20, 10),
    unit("grunt", 140, 4, 40, 10),
    unit("armored_grunt", 190, 6, 100, 12),
];

/// 2017 towers: damage 2-4/2-4/4-6, pen 2/2/3, attack speed 3/4/5, cost 10/20/30, level 0/0/1.
pub const TOWERS_2017: [TowerType; TOWER_COUNT] = [
    tower("basic_tower", (2, 4), 2, 30, 10, 0),
    tower("fast_tower", (2, 4), 2, 40, 20, 0),
    tower("faster_tower", (4, 6), 3, 50, 30, 1),
];

/// HEAD towers: same stats, but `speed = 0` makes them fire every tick.
pub const TOWERS_HEAD: [TowerType; TOWER_COUNT] = [
    tower("basic_tower", (2, 4), 2, 0, 10, 0),
    tower("fast_tower", (2, 4), 2, 0, 20, 0),
    tower("faster_tower", (4, 6), 3, 0, 30, 1),
];

/// The 2017 original's behaviours that this engine fixes by default, each behind its own switch.
/// `compat_2017` turns all of them on (see the crate README for the full list).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Compat {
    /// Damage = `randint(min, max) - min(0, armor - pen)`: armor never reduces damage (and
    /// `pen > armor` adds to it). Fixed: `max(0, randint - max(0, armor - pen))`.
    pub armor_bug: bool,
    /// The reload counter is decremented once per enemy unit inside the targeting loop, and only
    /// while enemies exist, so a ready tower checks only the first enemy unit and wastes its shot
    /// if that one is out of range. Fixed: one decrement per tick; fire at the first enemy
    /// (oldest first) within range.
    pub reload_bug: bool,
    /// A purchase with a full spawn column is charged, raises income, reports failure and is
    /// queued; every retry (one per tick, newest first) charges and raises income again, and a
    /// retry the player cannot afford is silently dropped. Fixed: charged once, first in first
    /// out, reported as a success.
    pub queue_bug: bool,
    /// Dead units and units that reached the goal stay targetable until their owner's next
    /// update removes them; every hit that leaves them at `hp <= 0` pays the bounty again.
    pub overkill: bool,
    /// Removing a unit from the list while iterating it skips the next unit's update that tick.
    pub skip_after_removal: bool,
    /// The cursor x is clamped to `1..=W-1` in absolute coordinates for both players (so player
    /// 2 can reach its own spawn column but not x = 1). Fixed: mirrored for player 2.
    pub cursor_clamp: bool,
    /// Spawn rows are found in a one-unit-per-cell grid: a unit leaving a cell clears it even if
    /// another unit stands there, and enemy units at their goal block rows until removed.
    /// Fixed: a row is free when no live unit stands on that spawn cell.
    pub spawn_grid: bool,
    /// The limit test `ticks / tps > 600` runs before a tick, so the game plays one extra tick.
    pub tick_limit: bool,
}

impl Compat {
    pub const NAMES: &'static [&'static str] = &[
        "compat_armor_bug",
        "compat_reload_bug",
        "compat_queue_bug",
        "compat_overkill",
        "compat_skip_after_removal",
        "compat_cursor_clamp",
        "compat_spawn_grid",
        "compat_tick_limit",
    ];

    /// Every 2017 quirk on (`compat_2017`).
    pub const ALL: Compat = Compat {
        armor_bug: true,
        reload_bug: true,
        queue_bug: true,
        overkill: true,
        skip_after_removal: true,
        cursor_clamp: true,
        spawn_grid: true,
        tick_limit: true,
    };

    /// The switch named `name` (one of [`Compat::NAMES`]).
    pub fn flag_mut(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "compat_armor_bug" => &mut self.armor_bug,
            "compat_reload_bug" => &mut self.reload_bug,
            "compat_queue_bug" => &mut self.queue_bug,
            "compat_overkill" => &mut self.overkill,
            "compat_skip_after_removal" => &mut self.skip_after_removal,
            "compat_cursor_clamp" => &mut self.cursor_clamp,
            "compat_spawn_grid" => &mut self.spawn_grid,
            "compat_tick_limit" => &mut self.tick_limit,
            _ => return None,
        })
    }
}

/// Every constant of one rule set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rules {
    pub set: RuleSet,
    pub units: [UnitType; UNIT_COUNT],
    pub towers: [TowerType; TOWER_COUNT],
    pub start_health: i32,
    pub start_gold: i64,
    pub start_income: i64,
    /// Income is paid every `income_frequency * tps` = 100 ticks.
    pub income_period: u32,
    /// Each unit sent raises income by this percentage of its cost (20).
    pub income_ratio_pct: i64,
    /// A kill pays the killer this percentage of the unit's cost (10).
    pub kill_ratio_pct: i64,
    /// HEAD: building a tower also raises income by `income_ratio_pct` of its cost.
    pub tower_income: bool,
    /// HEAD: affordability is `gold > cost` instead of `gold >= cost`.
    pub strict_afford: bool,
    /// HEAD: tower hp lost per tick, in hundredths, on enemy territory (10 % of 100 hp).
    pub decay_enemy_centi: i32,
    /// HEAD: the same on the own side (0.01 % of 100 hp).
    pub decay_own_centi: i32,
    /// Squared Euclidean tower range (range 3).
    pub range_sq: i32,
    /// The lowest cursor x, relative to the player's own spawn column (2017: 1, HEAD: 0).
    pub cursor_min_rel_x: i32,
    /// HEAD starts the cursor at `y = H / 2`; 2017 at `y = 0`.
    pub cursor_start_mid: bool,
    /// The original lets agents act after the update whenever `ticks % 10 == 0`, so the first
    /// decision comes after tick 10; HEAD acts before its first tick.
    pub first_decision_tick: u32,
    /// Built-in bots act every this many ticks (`max_aps`).
    pub bot_period: u32,
    /// Towers may be built anywhere but the goal columns (`build_anywhere`, default true).
    pub build_anywhere: bool,
    pub compat: Compat,
}

impl Rules {
    pub fn new(set: RuleSet) -> Rules {
        let base = Rules {
            set,
            units: UNITS_2017,
            towers: TOWERS_2017,
            start_health: 50,
            start_gold: 100,
            start_income: 20,
            income_period: 10 * TICKS_PER_SECOND,
            income_ratio_pct: 20,
            kill_ratio_pct: 10,
            tower_income: false,
            strict_afford: false,
            decay_enemy_centi: 0,
            decay_own_centi: 0,
            range_sq: 9,
            cursor_min_rel_x: 1,
            cursor_start_mid: false,
            first_decision_tick: TICKS_PER_SECOND,
            bot_period: TICKS_PER_SECOND,
            build_anywhere: true,
            compat: Compat::default(),
        };
        match set {
            RuleSet::Paper2017 => base,
            RuleSet::Head => Rules {
                units: UNITS_HEAD,
                towers: TOWERS_HEAD,
                start_gold: 50,
                tower_income: true,
                strict_afford: true,
                decay_enemy_centi: 1000,
                decay_own_centi: 1,
                cursor_min_rel_x: 0,
                cursor_start_mid: true,
                first_decision_tick: 0,
                ..base
            },
        }
    }

    /// Whether `gold` pays for `cost` under this rule set.
    #[inline]
    pub fn affords(&self, gold: i64, cost: i64) -> bool {
        if self.strict_afford {
            gold > cost
        } else {
            gold >= cost
        }
    }

    /// Damage of one shot with raw roll `roll` against `armor` (docs/games.md 2.1).
    #[inline]
    pub fn damage(&self, roll: i32, armor: i32, pen: i32) -> i32 {
        if self.compat.armor_bug {
            roll - (armor - pen).min(0)
        } else {
            (roll - (armor - pen).max(0)).max(0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_match_the_float_counters_of_the_original() {
        // 10/3 = 3.33 -> 4 ticks, 10/4 = 2.5 -> 3, 10/5 = 2 -> 2, 10/1 -> 10, 10/1.2 -> 9.
        let p: Vec<i32> = TOWERS_2017.iter().map(|t| t.reload_period).collect();
        assert_eq!(p, [4, 3, 2]);
        let m: Vec<i32> = UNITS_2017.iter().map(|u| u.move_period).collect();
        assert_eq!(m, [10, 10, 10, 9]);
        assert!(TOWERS_HEAD.iter().all(|t| t.reload_period == 0));
    }

    #[test]
    fn damage_rule_and_its_compat_bug() {
        let mut r = Rules::new(RuleSet::Paper2017);
        // footman armor 4 against pen 2: fixed rule subtracts 2.
        assert_eq!(r.damage(3, 4, 2), 1);
        assert_eq!(r.damage(2, 4, 2), 0);
        // pen above armor gives no bonus when fixed.
        assert_eq!(r.damage(4, 2, 3), 4);
        r.compat.armor_bug = true;
        assert_eq!(r.damage(3, 4, 2), 3);
        assert_eq!(r.damage(4, 2, 3), 5);
    }
}
