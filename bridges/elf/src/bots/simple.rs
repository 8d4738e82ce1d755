//! `AI_SIMPLE` (docs/games.md §3.5; `mc_rule_actor.cc:GetActSimpleState`).

use super::economy;
use crate::actions::{
    ATTACK, ATTACK_IN_RANGE, ActionSet, BUILD_MELEE, DEFEND, NUM_ACTIONS, Preload,
};
use crate::units::UnitType;

/// Fewer than 3 workers: build one; 3 workers and no barracks (built or being built):
/// build barracks; with barracks: melee units; 5 melee units and an enemy base: attack;
/// an enemy in sight or the economy under attack: attack in range and defend.
pub fn simple_state(p: &Preload) -> ActionSet {
    let mut s = [false; NUM_ACTIONS];
    economy(p, &mut s, 3, 3);
    let barracks = p.count(UnitType::Barracks);
    if barracks >= 1 && p.affordable(UnitType::Melee) {
        s[BUILD_MELEE] = true;
    }
    if p.count(UnitType::Melee) >= 5 && p.enemy_base_known() {
        s[ATTACK] = true;
    }
    if !p.in_range.is_empty() || !p.attacking_economy.is_empty() {
        s[ATTACK_IN_RANGE] = true;
        s[DEFEND] = true;
    }
    s
}
