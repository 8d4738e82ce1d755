//! Towers: reload, targeting, damage, kill bounty, and HEAD's decay (docs/games.md 2.1 and 2.2;
//! `Building.shoot`, `Unit.damage`, `Building.decay`).

use super::events::{EventKind, GameEvent};
use super::game::{Game, pair_mut};
use super::units::Unit;

/// One tower on the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tower {
    /// Index into `Rules::towers`.
    pub kind: u8,
    pub x: i16,
    pub y: i16,
    /// Ticks until ready (0 = ready); the original's float `tick_counter`.
    pub reload: i32,
    /// Hit points in hundredths (only HEAD's decay lowers them).
    pub hp_centi: i32,
    /// Built at or beyond the mid column(s), as seen from its owner (HEAD's fast decay).
    pub enemy_territory: bool,
}

/// The largest column distance a tower reaches: `floor(sqrt(range_sq))`.
pub(crate) fn range_columns(range_sq: i32) -> i32 {
    (0..).take_while(|d| d * d <= range_sq).last().unwrap_or(0)
}

/// Columns `x - r ..= x + r` as bits of a column mask (a fast pre-check before the scan).
#[inline]
fn column_window(x: i32, r: i32) -> u128 {
    let lo = (x - r).max(0);
    let n = (x + r - lo + 1) as u32;
    let bits = if n >= 128 {
        u128::MAX
    } else {
        (1u128 << n) - 1
    };
    bits << lo
}

#[inline]
fn in_range(t: &Tower, u: &Unit, range_sq: i32) -> bool {
    let dx = (t.x - u.x) as i32;
    let dy = (t.y - u.y) as i32;
    dx * dx + dy * dy <= range_sq
}

impl Game {
    /// Player `p`'s towers fire at the opponent's units, oldest unit first.
    ///
    /// Fixed rule: each tower reloads one tick per tick and, when ready, shoots the first enemy
    /// unit within range. `compat_reload_bug`: the original's loop over enemy units, which
    /// decrements the reload once per unit visited and stops at the first unit once the tower
    /// is ready, hit or miss.
    pub(crate) fn towers_fire(&mut self, p: usize) {
        let rules = &self.cfg.rules;
        let compat = rules.compat;
        let rng = &mut self.rng;
        let events = &mut self.events;
        let (me, opp) = pair_mut(&mut self.players, p);
        let targetable = |u: &Unit| !u.despawn || compat.overkill;
        // The fixed rule scans a compact copy of the targetable units (oldest first) instead
        // of every unit for every tower; a unit that dies (and may not be hit again) leaves it.
        let targets = &mut self.targets;
        targets.clear();
        let mut columns = 0u128;
        if !compat.reload_bug {
            for (i, u) in opp.units.iter().enumerate().filter(|(_, u)| targetable(u)) {
                columns |= 1 << u.x;
                targets.push((i32::from(u.x), i32::from(u.y), i as u32));
            }
        }
        let reach = self.range_columns;
        for t in me.towers.iter_mut() {
            let tt = &rules.towers[t.kind as usize];
            let mut target = None;
            if compat.reload_bug {
                for (i, u) in opp.units.iter().enumerate() {
                    if !targetable(u) {
                        continue;
                    }
                    t.reload -= 1;
                    if t.reload > 0 {
                        break;
                    }
                    t.reload = tt.reload_period;
                    if in_range(t, u, rules.range_sq) {
                        target = Some(i);
                        break;
                    }
                }
            } else {
                if t.reload > 0 {
                    t.reload -= 1;
                }
                if t.reload > 0 || columns & column_window(t.x as i32, reach) == 0 {
                    continue;
                }
                let (tx, ty) = (i32::from(t.x), i32::from(t.y));
                target = targets
                    .iter()
                    .find(|&&(x, y, _)| (tx - x) * (tx - x) + (ty - y) * (ty - y) <= rules.range_sq)
                    .map(|&(_, _, i)| i as usize);
                if target.is_some() {
                    t.reload = tt.reload_period;
                }
            }
            let Some(i) = target else { continue };
            let u = &mut opp.units[i];
            let ut = &rules.units[u.kind as usize];
            let roll = rng.int_inclusive(tt.dmg_min, tt.dmg_max);
            let was_alive = u.hp > 0;
            u.hp -= rules.damage(roll, ut.armor, tt.pen);
            if u.hp <= 0 {
                // Every hit that leaves the unit at hp <= 0 pays (only once unless overkill).
                let bounty = ut.cost * rules.kill_ratio_pct / 100;
                me.gold += bounty;
                if was_alive {
                    me.kills += 1;
                    let e = GameEvent::new(EventKind::UnitDied, 1 - p)
                        .unit(u.kind as usize)
                        .at(u.x as i32, u.y as i32)
                        .value(bounty as f32);
                    events.push(e);
                }
                u.despawn = true;
                if !compat.overkill {
                    targets.retain(|&(_, _, k)| k as usize != i);
                }
            }
        }
    }

    /// HEAD: towers lose 10 % of their hp per tick on enemy territory, 0.01 % on their own side.
    pub(crate) fn decay_towers(&mut self, p: usize) {
        let (enemy, own) = (
            self.cfg.rules.decay_enemy_centi,
            self.cfg.rules.decay_own_centi,
        );
        if enemy == 0 && own == 0 {
            return;
        }
        let w = self.w;
        let towers = &mut self.players[p].towers;
        let mut write = 0;
        for read in 0..towers.len() {
            let mut t = towers[read];
            t.hp_centi -= if t.enemy_territory { enemy } else { own };
            if t.hp_centi <= 0 {
                self.tower_grid[(t.y as i32 * w + t.x as i32) as usize] = 0;
                let e = GameEvent::new(EventKind::TowerLost, p)
                    .unit(t.kind as usize)
                    .at(t.x as i32, t.y as i32);
                self.events.push(e);
                continue;
            }
            towers[write] = t;
            write += 1;
        }
        towers.truncate(write);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_windows() {
        assert_eq!(range_columns(9), 3);
        assert_eq!(range_columns(8), 2);
        assert_eq!(column_window(1, 3), 0b1_1111);
        assert_eq!(column_window(10, 3), 0b111_1111 << 7);
        assert_eq!(column_window(100, 127), u128::MAX);
    }
}
