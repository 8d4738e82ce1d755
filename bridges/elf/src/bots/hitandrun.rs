//! `AI_HIT_AND_RUN` (docs/games.md §3.5; `mc_rule_actor.cc:GetActHitAndRunState`).

use super::economy;
use crate::actions::{ATTACK, ActionSet, BUILD_RANGE, DEFEND, HIT_AND_RUN, NUM_ACTIONS, Preload};
use crate::units::UnitType;

/// The simple economy building range units; with at least 2 of them: attack the base when
/// the enemy has no workers or troops left, else hit and run; defend under the same trigger
/// as `AI_SIMPLE`.
pub fn hit_and_run_state(p: &Preload) -> ActionSet {
    let mut s = [false; NUM_ACTIONS];
    economy(p, &mut s, 3, 3);
    let barracks = p.count(UnitType::Barracks);
    if barracks >= 1 && p.affordable(UnitType::Range) {
        s[BUILD_RANGE] = true;
    }
    if p.count(UnitType::Range) >= 2 {
        let enemy_army = p.enemy_count(UnitType::Melee)
            + p.enemy_count(UnitType::Range)
            + p.enemy_count(UnitType::Worker);
        if enemy_army == 0 {
            s[ATTACK] = true;
        } else {
            s[HIT_AND_RUN] = true;
        }
    }
    if !p.in_range.is_empty() || !p.attacking_economy.is_empty() {
        s[DEFEND] = true;
    }
    s
}
