//! The order and effect types that flow through a tick (docs/games.md §3.3; ELF's durative and
//! immediate commands), bullets, and the compact engine events.

use crate::geom::PointF;
use crate::units::{Cd, OrderKind, UnitId, UnitType};

/// A durative order as a player gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Order {
    Move(PointF),
    Attack(UnitId),
    Gather {
        base: UnitId,
        resource: UnitId,
    },
    /// `at = None`: build next to the builder (units from the base or barracks).
    Build {
        ty: UnitType,
        at: Option<PointF>,
    },
}

impl Order {
    pub fn kind(&self) -> OrderKind {
        match self {
            Order::Move(_) => OrderKind::Move,
            Order::Attack(_) => OrderKind::Attack,
            Order::Gather { .. } => OrderKind::Gather,
            Order::Build { .. } => OrderKind::Build,
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct DurCmd {
    pub seq: u32,
    pub start_tick: i32,
    /// The tick it runs next (ELF's `CmdBase::_tick`): the tick it was issued in, then the
    /// tick after each run. An order issued by an effect (a counter-attack) keeps the tick of
    /// its issue and so runs first in the next tick, before that tick's decisions.
    pub run_tick: i32,
    pub unit: UnitId,
    pub order: Order,
    pub state: u8,
    pub started: bool,
    pub done: bool,
}

/// Immediate effects, applied in the order queued.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Imm {
    Move {
        unit: UnitId,
        to: PointF,
    },
    Melee {
        from: Option<UnitId>,
        target: UnitId,
        att: i32,
    },
    Bullet {
        from: UnitId,
        target: UnitId,
        p: PointF,
        att: i32,
    },
    Create {
        ty: UnitType,
        p: PointF,
        player: u8,
        cost: i32,
        built: bool,
    },
    Remove(UnitId),
    Resource {
        unit: UnitId,
        player: u8,
        delta: i32,
    },
    CdStart {
        unit: UnitId,
        cd: Cd,
    },
    Harvest {
        resource: UnitId,
        amount: i32,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BulletState {
    Flying,
    Explode1,
    Explode2,
    Explode3,
    Done,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bullet {
    pub p: PointF,
    pub from: Option<UnitId>,
    pub target: UnitId,
    pub att: i32,
    pub state: BulletState,
}

/// Compact engine events (the bridge maps them onto the SDK's kinds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    UnitCreated,
    UnitDied,
    Damage,
    ResourceGathered,
    BuildingDone,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GameEvent {
    pub kind: EventKind,
    pub player: u8,
    pub unit: UnitType,
    pub x: i32,
    pub y: i32,
    pub value: f32,
}
