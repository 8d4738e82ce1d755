//! Compact game events, recorded into a preallocated buffer without allocating.

use super::units::UnitKind;

/// What happened. Positions are tiles; `player` is the slot (game order) the event concerns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GameEvent {
    /// A unit was ordered (trained or built) by `player`.
    UnitCreated {
        player: u8,
        kind: UnitKind,
        x: i16,
        y: i16,
    },
    /// A unit of `player` died at (x, y).
    UnitDied {
        player: u8,
        kind: UnitKind,
        x: i16,
        y: i16,
    },
    /// A unit of `player` of kind `kind` dealt `amount` to the unit at (x, y).
    Damage {
        player: u8,
        kind: UnitKind,
        x: i16,
        y: i16,
        amount: i32,
    },
    /// A worker of `player` gathered `amount` of `resource` (0 gold, 1 lumber, 2 stone).
    ResourceGathered {
        player: u8,
        resource: u8,
        x: i16,
        y: i16,
        amount: i32,
    },
    /// A building of `player` was completed.
    BuildingDone {
        player: u8,
        kind: UnitKind,
        x: i16,
        y: i16,
    },
    /// A unit of `player` entered a lava tile.
    HazardTouched {
        player: u8,
        kind: UnitKind,
        x: i16,
        y: i16,
    },
}

/// A fixed-capacity event list: pushes beyond the capacity are counted, not stored.
#[derive(Debug)]
pub struct EventLog {
    buf: Vec<GameEvent>,
    cap: usize,
    dropped: u64,
}

impl EventLog {
    pub fn with_capacity(cap: usize) -> EventLog {
        EventLog {
            buf: Vec::with_capacity(cap),
            cap,
            dropped: 0,
        }
    }

    #[inline]
    pub fn push(&mut self, e: GameEvent) {
        if self.buf.len() < self.cap {
            self.buf.push(e);
        } else {
            self.dropped += 1;
        }
    }

    pub fn as_slice(&self) -> &[GameEvent] {
        &self.buf
    }

    /// Events that did not fit since the last clear.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    pub fn clear(&mut self) {
        self.buf.clear();
        self.dropped = 0;
    }
}
