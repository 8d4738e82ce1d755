//! `rangerush`: a bot-host addition, stronger than ELF's two rule bots (bridges/elf/README.md,
//! "Players"). It plays through the same rule actor and the same nine actions.

use super::economy;
use crate::actions::{
    ATTACK, ATTACK_IN_RANGE, ActionSet, BUILD_RANGE, DEFEND, HIT_AND_RUN, NUM_ACTIONS, Preload,
};
use crate::units::UnitType;

/// Workers it keeps (ELF's bots keep 3). Five gather faster, and five workers together can
/// kill a lone melee unit that reaches the base before the first range unit is out.
const WORKERS: usize = 5;
/// Workers before the barracks (as ELF's bots).
const WORKERS_BEFORE_BARRACKS: usize = 3;

/// Workers up to five, one barracks after three, then range units; attack the enemy base as
/// soon as its army (melee + range) is at least one unit and at least the enemy's, kiting
/// (hit and run) while enemy troops live; when an enemy is in sight or the economy is hit,
/// attack in range and defend with every unit, workers included.
///
/// Over 2 500 games each (`tests/winrates.rs`): 86.4% won against `random` (`hitandrun`:
/// 81.2%), 59.7% against `hitandrun`, 87.1% against `simple`.
pub fn range_rush_state(p: &Preload) -> ActionSet {
    let mut s = [false; NUM_ACTIONS];
    economy(p, &mut s, WORKERS, WORKERS_BEFORE_BARRACKS);
    let barracks = p.count(UnitType::Barracks);
    if barracks >= 1 {
        s[BUILD_RANGE] = true;
    }
    let army = p.count(UnitType::Melee) + p.count(UnitType::Range);
    let enemy_army = p.enemy_count(UnitType::Melee) + p.enemy_count(UnitType::Range);
    if army >= 1 && army >= enemy_army && p.enemy_base_known() {
        s[ATTACK] = true;
        if enemy_army > 0 {
            s[HIT_AND_RUN] = true;
        }
    }
    if !p.in_range.is_empty() || !p.attacking_economy.is_empty() {
        s[ATTACK_IN_RANGE] = true;
        s[DEFEND] = true;
    }
    s
}
