//! Unit actions and their durations (spec §1 "Action reply", §2 "Actions and timing").

use crate::units::{TypeId, UnitType};

pub const NONE: u8 = 0;
pub const MOVE: u8 = 1;
pub const HARVEST: u8 = 2;
pub const RETURN: u8 = 3;
pub const PRODUCE: u8 = 4;
pub const ATTACK: u8 = 5;

/// Direction offsets: 0 up (y-1), 1 right, 2 down, 3 left.
pub const DX: [i32; 4] = [0, 1, 0, -1];
pub const DY: [i32; 4] = [-1, 0, 1, 0];

/// "No unit type" in [`UnitAction::unit_type`].
pub const NO_TYPE: TypeId = u8::MAX;

/// One order: `kind` 0..=5; `param` is a direction, or a duration for NONE (-1 when absent);
/// `x`,`y` are the absolute attack target; `unit_type` the product of PRODUCE.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitAction {
    pub kind: u8,
    pub param: i32,
    pub x: i32,
    pub y: i32,
    pub unit_type: TypeId,
}

impl UnitAction {
    pub const fn none(duration: i32) -> UnitAction {
        UnitAction {
            kind: NONE,
            param: duration,
            x: -1,
            y: -1,
            unit_type: NO_TYPE,
        }
    }

    pub const fn dir(kind: u8, dir: i32) -> UnitAction {
        UnitAction {
            kind,
            param: dir,
            x: -1,
            y: -1,
            unit_type: NO_TYPE,
        }
    }

    pub const fn produce(dir: i32, t: TypeId) -> UnitAction {
        UnitAction {
            kind: PRODUCE,
            param: dir,
            x: -1,
            y: -1,
            unit_type: t,
        }
    }

    pub const fn attack(x: i32, y: i32) -> UnitAction {
        UnitAction {
            kind: ATTACK,
            param: -1,
            x,
            y,
            unit_type: NO_TYPE,
        }
    }

    /// Cycles until the action takes effect (the engine's `ETA`): RETURN lasts the unit's
    /// `moveTime`, as in the engine; PRODUCE lasts the product's `produceTime`.
    pub fn eta(&self, actor: &UnitType, product: Option<&UnitType>) -> i32 {
        match self.kind {
            NONE => self.param,
            MOVE | RETURN => actor.move_time,
            HARVEST => actor.harvest_time,
            ATTACK => actor.attack_time,
            PRODUCE => product.map_or(0, |p| p.produce_time),
            _ => 0,
        }
    }

    /// The cell this action reserves (MOVE and PRODUCE targets), from the actor's position.
    pub fn target_cell(&self, x: i32, y: i32) -> Option<(i32, i32)> {
        match self.kind {
            MOVE | PRODUCE if (0..4).contains(&self.param) => {
                Some((x + DX[self.param as usize], y + DY[self.param as usize]))
            }
            _ => None,
        }
    }
}

/// The orders of one player for one cycle, in issue order. Reused between cycles.
#[derive(Debug, Clone, Default)]
pub struct PlayerAction {
    pub orders: Vec<(i64, UnitAction)>,
}

impl PlayerAction {
    pub fn with_capacity(n: usize) -> PlayerAction {
        PlayerAction {
            orders: Vec::with_capacity(n),
        }
    }

    pub fn clear(&mut self) {
        self.orders.clear();
    }

    pub fn push(&mut self, unit: i64, action: UnitAction) {
        self.orders.push((unit, action));
    }

    pub fn has(&self, unit: i64) -> bool {
        self.orders.iter().any(|(u, _)| *u == unit)
    }
}
