//! A player's orders and the cursor (docs/games.md 2.1, "Actions"; `Player.do_action`).
//!
//! Orders are in the player's own frame: `CursorRight` moves toward the enemy, so it is +x for
//! player 1 and -x for player 2, matching the mirrored observation. The cursor starts on the
//! player's spawn column; its x is clamped to `cursor_min_rel_x..=W-1` from the player's side
//! (absolute `1..=W-1` for both players with `compat_cursor_clamp`), its y to `0..H`.

use super::economy::Purchase;
use super::game::Game;
use super::rules::{TOWER_COUNT, UNIT_COUNT};

/// One order of one player.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    CursorUp,
    CursorDown,
    /// Toward the enemy.
    CursorRight,
    /// Toward the own spawn column.
    CursorLeft,
    /// Buy unit type 0..=3 (militia, footman, grunt, armored grunt).
    BuyUnit(u8),
    /// Build tower type 0..=3 at the cursor; type 3 does not exist, so it always fails.
    BuildTower(u8),
    NoOp,
}

/// The result of an order, for the original's shaping (+0.1 success, -1 failure, 0 no-op).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionResult {
    Done,
    Failed,
    NoOp,
}

impl ActionResult {
    /// The original's per-action shaping reward.
    pub fn shaping(self) -> f32 {
        match self {
            ActionResult::Done => 0.1,
            ActionResult::Failed => -1.0,
            ActionResult::NoOp => 0.0,
        }
    }
}

impl Game {
    /// The absolute x range the cursor of player `p` may take.
    fn cursor_x_range(&self, p: usize) -> (i32, i32) {
        let min_rel = self.cfg.rules.cursor_min_rel_x;
        if self.cfg.rules.compat.cursor_clamp || p == 0 {
            (min_rel, self.w - 1)
        } else {
            (0, self.w - 1 - min_rel)
        }
    }

    /// Where a cursor order would put the cursor of player `p` (`None` for other orders).
    fn cursor_target(&self, p: usize, cmd: Command) -> Option<(i32, i32)> {
        let pl = &self.players[p];
        let (x, y) = (pl.cursor_x, pl.cursor_y);
        let (dx, dy) = match cmd {
            Command::CursorUp => (0, -1),
            Command::CursorDown => (0, 1),
            Command::CursorRight => (self.direction(p), 0),
            Command::CursorLeft => (-self.direction(p), 0),
            _ => return None,
        };
        // Only the moving axis is clamped (a vertical move from the spawn column keeps x = 0).
        if dx != 0 {
            let (lo, hi) = self.cursor_x_range(p);
            Some(((x + dx).clamp(lo, hi), y))
        } else {
            Some((x, (y + dy).clamp(0, self.h - 1)))
        }
    }

    /// Whether `cmd` would succeed for player `p` now (the action mask).
    pub fn is_legal(&self, p: usize, cmd: Command) -> bool {
        let pl = &self.players[p];
        match cmd {
            Command::BuyUnit(k) => self.can_buy_unit(p, k as usize),
            Command::BuildTower(k) => self.can_build(p, k as usize, pl.cursor_x, pl.cursor_y),
            Command::NoOp => true,
            _ => self.cursor_target(p, cmd) != Some((pl.cursor_x, pl.cursor_y)),
        }
    }

    /// Carry out `cmd` for player `p`. A cursor move that does not move the cursor fails; a
    /// purchase that is queued counts as a success, except with `compat_queue_bug`.
    pub fn apply(&mut self, p: usize, cmd: Command) -> ActionResult {
        let ok = match cmd {
            Command::NoOp => return ActionResult::NoOp,
            Command::BuyUnit(k) if (k as usize) < UNIT_COUNT => {
                match self.buy_unit(p, k as usize) {
                    Purchase::Placed => true,
                    Purchase::Queued => !self.cfg.rules.compat.queue_bug,
                    Purchase::Refused => false,
                }
            }
            Command::BuildTower(k) if (k as usize) < TOWER_COUNT => {
                let (x, y) = (self.players[p].cursor_x, self.players[p].cursor_y);
                self.build_tower(p, k as usize, x, y)
            }
            Command::BuyUnit(_) | Command::BuildTower(_) => false,
            _ => {
                let target = self.cursor_target(p, cmd);
                let pl = &mut self.players[p];
                match target {
                    Some((x, y)) if (x, y) != (pl.cursor_x, pl.cursor_y) => {
                        pl.cursor_x = x;
                        pl.cursor_y = y;
                        true
                    }
                    _ => false,
                }
            }
        };
        if ok {
            ActionResult::Done
        } else {
            ActionResult::Failed
        }
    }
}
