//! The selection-based actions (docs/games.md §1.3) and their legality.
//!
//! Every action is planned first ([`Game::plan`]); an action is legal exactly when its plan does
//! something, so the mask and the effect can never disagree. Illegal actions are no-ops, never
//! errors or panics (the original throws or reads out of bounds on several of them).

use super::Game;
use super::units::NONE;

/// The 16 actions with the original's ids 1..=16.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Action {
    PreviousUnit = 1,
    NextUnit = 2,
    MoveLeft = 3,
    MoveRight = 4,
    MoveUp = 5,
    MoveDown = 6,
    MoveUpLeft = 7,
    MoveUpRight = 8,
    MoveDownLeft = 9,
    MoveDownRight = 10,
    Attack = 11,
    Harvest = 12,
    Build0 = 13,
    Build1 = 14,
    Build2 = 15,
    NoAction = 16,
}

impl Action {
    /// All 16, in id order (index = id − 1).
    pub const ALL: [Action; 16] = [
        Action::PreviousUnit,
        Action::NextUnit,
        Action::MoveLeft,
        Action::MoveRight,
        Action::MoveUp,
        Action::MoveDown,
        Action::MoveUpLeft,
        Action::MoveUpRight,
        Action::MoveDownLeft,
        Action::MoveDownRight,
        Action::Attack,
        Action::Harvest,
        Action::Build0,
        Action::Build1,
        Action::Build2,
        Action::NoAction,
    ];

    /// The original's action id (1..=16).
    pub const fn id(self) -> u8 {
        self as u8
    }

    pub fn from_id(id: u8) -> Option<Action> {
        Action::ALL.get((id as usize).wrapping_sub(1)).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            Action::PreviousUnit => "PreviousUnit",
            Action::NextUnit => "NextUnit",
            Action::MoveLeft => "MoveLeft",
            Action::MoveRight => "MoveRight",
            Action::MoveUp => "MoveUp",
            Action::MoveDown => "MoveDown",
            Action::MoveUpLeft => "MoveUpLeft",
            Action::MoveUpRight => "MoveUpRight",
            Action::MoveDownLeft => "MoveDownLeft",
            Action::MoveDownRight => "MoveDownRight",
            Action::Attack => "Attack",
            Action::Harvest => "Harvest",
            Action::Build0 => "Build0",
            Action::Build1 => "Build1",
            Action::Build2 => "Build2",
            Action::NoAction => "NoAction",
        }
    }

    /// The tile offset of a move ("up" is y − 1). With `swapped` the original's bug: MoveUpRight
    /// applies (−1, +1) and MoveDownLeft (+1, −1).
    pub const fn delta(self, swapped: bool) -> Option<(i32, i32)> {
        Some(match self {
            Action::MoveLeft => (-1, 0),
            Action::MoveRight => (1, 0),
            Action::MoveUp => (0, -1),
            Action::MoveDown => (0, 1),
            Action::MoveUpLeft => (-1, -1),
            Action::MoveUpRight if swapped => (-1, 1),
            Action::MoveUpRight => (1, -1),
            Action::MoveDownLeft if swapped => (1, -1),
            Action::MoveDownLeft => (-1, 1),
            Action::MoveDownRight => (1, 1),
            _ => return None,
        })
    }
}

/// [`Action::delta`] of the eight moves (ids 3..=10), fixed and swapped.
const MOVE_DELTAS: [[(i8, i8); 8]; 2] = {
    let mut t = [[(0, 0); 8]; 2];
    let mut i = 0;
    while i < 8 {
        let a = Action::ALL[i + 2];
        if let Some((dx, dy)) = a.delta(false) {
            t[0][i] = (dx as i8, dy as i8);
        }
        if let Some((dx, dy)) = a.delta(true) {
            t[1][i] = (dx as i8, dy as i8);
        }
        i += 1;
    }
    t
};

/// The action space offered to an agent.
const NOT_IN_SET: u8 = u8::MAX;

/// By action id: the action's index in `set`, or [`NOT_IN_SET`].
const fn inverse(set: &[Action]) -> [u8; 17] {
    let mut t = [NOT_IN_SET; 17];
    let mut i = 0;
    while i < set.len() {
        t[set[i].id() as usize] = i as u8;
        i += 1;
    }
    t
}

const FULL16_INDEX: [u8; 17] = inverse(&Action::ALL);
const SEED13_INDEX: [u8; 17] = inverse(&SEED13);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActionSet {
    /// All 16 actions, index = id − 1 (the default).
    Full16,
    /// The seed paper's 13: the 16 without PreviousUnit, NextUnit and NoAction (the reading of
    /// docs/games.md §5). Without selection actions, the selection follows unit creation, and an
    /// empty selection falls back to the player's first unit.
    Seed13,
}

const SEED13: [Action; 13] = [
    Action::MoveLeft,
    Action::MoveRight,
    Action::MoveUp,
    Action::MoveDown,
    Action::MoveUpLeft,
    Action::MoveUpRight,
    Action::MoveDownLeft,
    Action::MoveDownRight,
    Action::Attack,
    Action::Harvest,
    Action::Build0,
    Action::Build1,
    Action::Build2,
];

impl ActionSet {
    pub fn actions(self) -> &'static [Action] {
        match self {
            ActionSet::Full16 => &Action::ALL,
            ActionSet::Seed13 => &SEED13,
        }
    }

    pub fn len(self) -> usize {
        self.actions().len()
    }

    /// `a`'s index in this set, if the set has it (one table lookup).
    pub fn index_of(self, a: Action) -> Option<usize> {
        let table = match self {
            ActionSet::Full16 => &FULL16_INDEX,
            ActionSet::Seed13 => &SEED13_INDEX,
        };
        match table[a.id() as usize] {
            NOT_IN_SET => None,
            i => Some(i as usize),
        }
    }

    pub fn is_empty(self) -> bool {
        false
    }
}

/// What an action would do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plan {
    /// Nothing: the action is illegal here.
    Nothing,
    /// NoAction: legal, does nothing.
    Wait,
    Select(u16),
    Step {
        unit: u16,
        tile: u16,
    },
    Attack {
        unit: u16,
        target: u16,
    },
    Harvest {
        unit: u16,
        tile: u16,
    },
    Build {
        unit: u16,
        index: usize,
    },
}

impl Game {
    /// What `action` by player `p` would do now.
    ///
    /// Inlined into its two callers so that each return site's plan is known where
    /// [`Game::do_action`] branches on it (one mispredicted jump less per action).
    #[inline(always)]
    pub fn plan(&self, p: usize, action: Action) -> Plan {
        let pl = &self.players[p];
        if pl.units.is_empty() {
            return if action == Action::NoAction {
                Plan::Wait
            } else {
                Plan::Nothing
            };
        }
        match action {
            Action::NoAction => return Plan::Wait,
            Action::NextUnit | Action::PreviousUnit => {
                // `Player::nextUnit` / `previousUnit`: no selection counts as the first unit.
                let n = pl.units.len();
                let cur = if pl.selected == NONE {
                    Some(0)
                } else {
                    pl.units.iter().position(|&s| s == pl.selected)
                };
                let Some(cur) = cur else {
                    return Plan::Nothing;
                };
                let i = match action {
                    Action::NextUnit => (cur + 1) % n,
                    _ if cur > 0 => cur - 1,
                    _ if self.config.compat_previous_unit_wrap => (u64::MAX % n as u64) as usize,
                    _ => n - 1,
                };
                let s = pl.units[i];
                return if s == pl.selected {
                    Plan::Nothing
                } else {
                    Plan::Select(s)
                };
            }
            _ => {}
        }
        let sel = pl.selected;
        if sel == NONE {
            return Plan::Nothing;
        }
        let u = &self.units[sel as usize];
        if !u.placed
            || (u.state == super::units::UnitState::Dead
                && !self.config.compat_dead_units_take_orders)
        {
            return Plan::Nothing;
        }
        let (ux, uy) = (u.x as i32, u.y as i32);
        let s = u.stats();
        let t = &self.terrain;
        let enemy = |i: u16| {
            let o = t.occupant[i as usize];
            o != NONE && self.units[o as usize].owner as usize != p
        };
        let id = action.id() as usize;
        if (Action::MoveLeft.id() as usize..=Action::MoveDownRight.id() as usize).contains(&id) {
            // A table instead of a second match on the action: one branch less per move.
            let (dx, dy) = MOVE_DELTAS[self.config.compat_swapped_diagonals as usize][id - 3];
            let (x, y) = (ux + dx as i32, uy + dy as i32);
            if !s.mobile || !t.in_bounds(x, y) {
                return Plan::Nothing;
            }
            let i = t.idx(x, y);
            if t.walkable(i) {
                return Plan::Step { unit: sel, tile: i };
            }
            if self.config.auto_attack && s.can_attack && enemy(i) {
                let target = t.occupant[i as usize];
                return Plan::Attack { unit: sel, target };
            }
            if self.config.harvest_forever && s.can_harvest && t.harvestable(i) {
                return Plan::Harvest { unit: sel, tile: i };
            }
            return Plan::Nothing;
        }
        match action {
            Action::Attack if s.can_attack => match t.last_neighbour(ux, uy, enemy) {
                Some(i) => Plan::Attack {
                    unit: sel,
                    target: t.occupant[i as usize],
                },
                None => Plan::Nothing,
            },
            Action::Harvest if s.can_harvest => {
                match t.last_neighbour(ux, uy, |i| t.harvestable(i)) {
                    Some(i) => Plan::Harvest { unit: sel, tile: i },
                    None => Plan::Nothing,
                }
            }
            Action::Build0 | Action::Build1 | Action::Build2 => {
                let index = (action.id() - Action::Build0.id()) as usize;
                match self.can_build(sel, index, false) {
                    Some(_) => Plan::Build { unit: sel, index },
                    None => Plan::Nothing,
                }
            }
            _ => Plan::Nothing,
        }
    }

    /// Whether `action` does something for player `p` now.
    pub fn is_legal(&self, p: usize, action: Action) -> bool {
        self.plan(p, action) != Plan::Nothing
    }

    /// Apply `action` for player `p`. Returns false (and changes nothing) when it is illegal.
    pub fn do_action(&mut self, p: usize, action: Action) -> bool {
        match self.plan(p, action) {
            Plan::Nothing => false,
            Plan::Wait => true,
            Plan::Select(s) => {
                self.players[p].selected = s;
                true
            }
            Plan::Step { unit, tile } => {
                self.new_order(unit);
                self.order_walk(unit, tile);
                true
            }
            Plan::Attack { unit, target } => self.order_attack(unit, target),
            Plan::Harvest { unit, tile } => self.order_harvest(unit, tile),
            Plan::Build { unit, index } => self.build(unit, index, false),
        }
    }
}
