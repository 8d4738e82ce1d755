//! Compact game events, recorded into a preallocated log that the bridge drains after each
//! environment step (the bridge maps them onto the host's event kinds).

/// What happened. Coordinates in events are absolute map coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A unit entered the map at its owner's spawn column (`unit` = type).
    UnitCreated,
    /// A tower killed a unit (`player` = the unit's owner, `value` = bounty paid).
    UnitDied,
    /// A player lost health to an enemy unit reaching its goal column (`value` = amount).
    LifeLost,
    /// A tower was built (`unit` = tower type).
    TowerBuilt,
    /// A tower decayed away (HEAD rules).
    TowerLost,
    /// Income was paid (`value` = gold).
    IncomePaid,
    /// A player's order was refused (`value` = action index, set by the bridge).
    ActionFailed,
    /// The game ended (`player` = the winner).
    GameOver,
}

/// One event; unused fields are -1 (integers) or 0.0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GameEvent {
    pub kind: EventKind,
    pub player: i32,
    pub unit: i32,
    pub x: i32,
    pub y: i32,
    pub value: f32,
}

impl GameEvent {
    pub fn new(kind: EventKind, player: usize) -> GameEvent {
        GameEvent {
            kind,
            player: player as i32,
            unit: -1,
            x: -1,
            y: -1,
            value: 0.0,
        }
    }

    pub fn at(mut self, x: i32, y: i32) -> GameEvent {
        self.x = x;
        self.y = y;
        self
    }

    pub fn unit(mut self, unit: usize) -> GameEvent {
        self.unit = unit as i32;
        self
    }

    pub fn value(mut self, value: f32) -> GameEvent {
        self.value = value;
        self
    }
}

/// A bounded event log: pushes beyond the capacity are counted, not stored, and never allocate.
#[derive(Debug, Clone)]
pub struct EventLog {
    buf: Vec<GameEvent>,
    cap: usize,
    dropped: usize,
    enabled: bool,
}

impl EventLog {
    /// A log holding at most `cap` events; `cap == 0` disables recording (benchmarks).
    pub fn new(cap: usize) -> EventLog {
        EventLog {
            buf: Vec::with_capacity(cap),
            cap,
            dropped: 0,
            enabled: cap > 0,
        }
    }

    #[inline]
    pub fn push(&mut self, e: GameEvent) {
        if !self.enabled {
            return;
        }
        if self.buf.len() < self.cap {
            self.buf.push(e);
        } else {
            self.dropped += 1;
        }
    }

    pub fn clear(&mut self) {
        self.buf.clear();
        self.dropped = 0;
    }

    /// The stored events, oldest first.
    pub fn events(&self) -> &[GameEvent] {
        &self.buf
    }

    /// Events pushed since the last `clear` that did not fit.
    pub fn dropped(&self) -> usize {
        self.dropped
    }
}
