//! Ground units: they march one column toward the enemy every `move_period` ticks, never
//! collide, and cost the opponent 1 health when they reach its spawn column (docs/games.md 2.1;
//! `Unit.move`, the unit loop of `Player.update`).

use super::events::{EventKind, GameEvent};
use super::game::{Game, pair_mut};

/// One unit on the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// Index into `Rules::units`.
    pub kind: u8,
    pub x: i16,
    pub y: i16,
    pub hp: i32,
    /// Ticks until the next step (the original's float `tick_counter`, see `rules::period`).
    pub move_counter: i32,
    /// Dead or through the goal: removed at its owner's next update.
    pub despawn: bool,
}

impl Game {
    /// The unit loop of player `p`'s update: remove units flagged last tick, march the others.
    ///
    /// With `compat_skip_after_removal`, removing a unit skips the next one (Python's
    /// remove-while-iterating): it neither moves nor is removed this tick.
    pub(crate) fn advance_units(&mut self, p: usize) {
        let goal = self.goal_x(p);
        let dir = self.direction(p);
        let compat = self.cfg.rules.compat;
        let units = &self.cfg.rules.units;
        let w = self.w;
        let grid = &mut self.unit_grid;
        let events = &mut self.events;
        let (me, opp) = pair_mut(&mut self.players, p);
        let n = me.units.len();
        let mut write = 0;
        let mut skip = false;
        for read in 0..n {
            let mut u = me.units[read];
            if skip {
                skip = false;
            } else if u.despawn {
                if compat.spawn_grid {
                    grid[(u.y as i32 * w + u.x as i32) as usize] = 0;
                }
                skip = compat.skip_after_removal;
                continue;
            } else {
                u.move_counter -= 1;
                if u.move_counter <= 0 {
                    let (x, y) = (u.x as i32, u.y as i32);
                    if compat.spawn_grid {
                        grid[(y * w + x) as usize] = 0;
                        grid[(y * w + x + dir) as usize] = 1;
                    }
                    u.x = (x + dir) as i16;
                    if x + dir == goal {
                        opp.health -= 1;
                        opp.health_lost += 1;
                        u.despawn = true;
                        let e = GameEvent::new(EventKind::LifeLost, 1 - p)
                            .at(x + dir, y)
                            .unit(u.kind as usize)
                            .value(1.0);
                        events.push(e);
                    }
                    u.move_counter = units[u.kind as usize].move_period;
                }
            }
            me.units[write] = u;
            write += 1;
        }
        me.units.truncate(write);
    }
}
