//! Action sets: how an action index maps to a [`Command`] (docs/games.md 2.1, 2.2 and section 5).
//!
//! - `dlw13` (default): the 2017 original's 13 actions, same indices: 0 cursor up, 1 down,
//!   2 right, 3 left, 4-7 buy unit 0-3, 8-11 build tower 0-3 (tower 3 does not exist: never
//!   legal, always fails), 12 no-op.
//! - `seed12`: the seed paper's "4 cursor + 4 build + 4 spawn": 0-3 cursor up/down/right/left,
//!   4-7 build tower 0-3, 8-11 buy unit 0-3. That is `dlw13` without its no-op; the fourth
//!   build is the original's non-existent tower 3, kept as a dead slot so that the count
//!   matches (always masked off, fails if chosen). With no no-op, some cursor move is always
//!   legal (every map is at least 4 x 2).
//! - `head12`: HEAD's 12 actions in its `dir()` order: 0-2 build basic/fast/faster, 3 cursor
//!   down, 4 left, 5 right, 6 up, 7 no-op, 8 send armored grunt, 9 footman, 10 grunt,
//!   11 militia.

use super::commands::Command;
use super::game::Game;

/// A named action set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionSet {
    Dlw13,
    Seed12,
    Head12,
}

use Command::*;

const DLW13: [Command; 13] = [
    CursorUp,
    CursorDown,
    CursorRight,
    CursorLeft,
    BuyUnit(0),
    BuyUnit(1),
    BuyUnit(2),
    BuyUnit(3),
    BuildTower(0),
    BuildTower(1),
    BuildTower(2),
    BuildTower(3),
    NoOp,
];

const SEED12: [Command; 12] = [
    CursorUp,
    CursorDown,
    CursorRight,
    CursorLeft,
    BuildTower(0),
    BuildTower(1),
    BuildTower(2),
    BuildTower(3),
    BuyUnit(0),
    BuyUnit(1),
    BuyUnit(2),
    BuyUnit(3),
];

const HEAD12: [Command; 12] = [
    BuildTower(0),
    BuildTower(1),
    BuildTower(2),
    CursorDown,
    CursorLeft,
    CursorRight,
    CursorUp,
    NoOp,
    BuyUnit(3),
    BuyUnit(1),
    BuyUnit(2),
    BuyUnit(0),
];

/// Every command a set can hold, numbered as `dlw13` numbers them (0..13); `None` for a unit
/// or tower type out of range.
const fn code(c: Command) -> Option<usize> {
    Some(match c {
        CursorUp => 0,
        CursorDown => 1,
        CursorRight => 2,
        CursorLeft => 3,
        BuyUnit(k) if k < 4 => 4 + k as usize,
        BuildTower(k) if k < 4 => 8 + k as usize,
        NoOp => 12,
        BuyUnit(_) | BuildTower(_) => return None,
    })
}

const NOT_IN_SET: u8 = u8::MAX;

/// By [`code`]: the command's index in `set`, or [`NOT_IN_SET`] (an index lookup instead of
/// a search: bridge bots report their command on every step).
const fn inverse(set: &[Command]) -> [u8; 13] {
    let mut t = [NOT_IN_SET; 13];
    let mut i = 0;
    while i < set.len() {
        if let Some(c) = code(set[i]) {
            t[c] = i as u8;
        }
        i += 1;
    }
    t
}

const DLW13_INDEX: [u8; 13] = inverse(&DLW13);
const SEED12_INDEX: [u8; 13] = inverse(&SEED12);
const HEAD12_INDEX: [u8; 13] = inverse(&HEAD12);

impl ActionSet {
    pub const NAMES: &'static [&'static str] = &["dlw13", "seed12", "head12"];

    pub fn parse(name: &str) -> Option<ActionSet> {
        match name {
            "dlw13" => Some(ActionSet::Dlw13),
            "seed12" => Some(ActionSet::Seed12),
            "head12" => Some(ActionSet::Head12),
            _ => None,
        }
    }

    pub fn commands(self) -> &'static [Command] {
        match self {
            ActionSet::Dlw13 => &DLW13,
            ActionSet::Seed12 => &SEED12,
            ActionSet::Head12 => &HEAD12,
        }
    }

    pub fn len(self) -> usize {
        self.commands().len()
    }

    pub fn is_empty(self) -> bool {
        false
    }

    /// The command of action `index` (callers check `index < len()`).
    #[inline]
    pub fn command(self, index: usize) -> Command {
        self.commands()[index]
    }

    /// The index of `cmd` in this set, if it has one.
    pub fn index_of(self, cmd: Command) -> Option<usize> {
        let table = match self {
            ActionSet::Dlw13 => &DLW13_INDEX,
            ActionSet::Seed12 => &SEED12_INDEX,
            ActionSet::Head12 => &HEAD12_INDEX,
        };
        match table[code(cmd)?] {
            NOT_IN_SET => None,
            i => Some(i as usize),
        }
    }

    /// Human-readable names of the actions, in index order.
    pub fn names(self) -> Vec<String> {
        const UNITS: [&str; 4] = ["militia", "footman", "grunt", "armored_grunt"];
        const TOWERS: [&str; 4] = ["basic_tower", "fast_tower", "faster_tower", "tower_3_dead"];
        self.commands()
            .iter()
            .map(|c| match *c {
                CursorUp => "cursor_up".to_owned(),
                CursorDown => "cursor_down".to_owned(),
                CursorRight => "cursor_right".to_owned(),
                CursorLeft => "cursor_left".to_owned(),
                BuyUnit(k) => format!("buy_{}", UNITS[k as usize]),
                BuildTower(k) => format!("build_{}", TOWERS[k as usize]),
                NoOp => "no_op".to_owned(),
            })
            .collect()
    }

    /// Write the legality of every action of player `p` into `out` (`len()` bytes, 1 = legal).
    pub fn mask(self, game: &Game, p: usize, out: &mut [u8]) {
        for (m, &c) in out.iter_mut().zip(self.commands()) {
            *m = game.is_legal(p, c) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lookup tables agree with a search of each set, for every command there is.
    #[test]
    fn index_of_is_the_position_in_the_set() {
        let every = (0..4u8).flat_map(|k| [BuyUnit(k), BuildTower(k)]).chain([
            CursorUp,
            CursorDown,
            CursorRight,
            CursorLeft,
            NoOp,
            BuyUnit(4),
        ]);
        for set in [ActionSet::Dlw13, ActionSet::Seed12, ActionSet::Head12] {
            for c in every.clone() {
                let searched = set.commands().iter().position(|&x| x == c);
                assert_eq!(set.index_of(c), searched, "{set:?} {c:?}");
            }
        }
    }
}
