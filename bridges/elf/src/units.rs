//! The six unit types and their stats (docs/games.md §3.2, `game_MC/gamedef.cc`).

use crate::geom::PointF;

/// Unit types in ELF's order; the discriminant is the feature-plane index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum UnitType {
    Resource = 0,
    Worker = 1,
    Melee = 2,
    Range = 3,
    Barracks = 4,
    Base = 5,
}

pub const NUM_UNIT_TYPES: usize = 6;

impl UnitType {
    pub const ALL: [UnitType; NUM_UNIT_TYPES] = [
        UnitType::Resource,
        UnitType::Worker,
        UnitType::Melee,
        UnitType::Range,
        UnitType::Barracks,
        UnitType::Base,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            UnitType::Resource => "resource",
            UnitType::Worker => "worker",
            UnitType::Melee => "melee",
            UnitType::Range => "range",
            UnitType::Barracks => "barracks",
            UnitType::Base => "base",
        }
    }

    pub fn from_name(s: &str) -> Option<UnitType> {
        UnitType::ALL.into_iter().find(|t| t.name() == s)
    }

    pub fn stats(self) -> &'static UnitStats {
        &STATS[self.index()]
    }

    /// Buildings never move (`GameDef::IsUnitTypeBuilding`).
    pub fn is_building(self) -> bool {
        matches!(
            self,
            UnitType::Resource | UnitType::Barracks | UnitType::Base
        )
    }

    /// Whether units of this type accept the given kind of order (ELF's `CmdAllowed`).
    pub fn allows(self, order: OrderKind) -> bool {
        match self {
            UnitType::Resource => false,
            UnitType::Worker => true,
            UnitType::Melee | UnitType::Range => {
                matches!(order, OrderKind::Move | OrderKind::Attack)
            }
            UnitType::Barracks | UnitType::Base => order == OrderKind::Build,
        }
    }
}

/// The four durative order kinds (ELF's MOVE, ATTACK, GATHER, BUILD commands).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderKind {
    Move,
    Attack,
    Gather,
    Build,
}

/// Cooldown slots, in ELF's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Cd {
    Move = 0,
    Attack = 1,
    Gather = 2,
    Build = 3,
}

/// One row of the stats table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitStats {
    pub cost: i32,
    pub hp: i32,
    pub def: i32,
    /// Cells per tick.
    pub speed: f32,
    pub att: i32,
    pub att_range: i32,
    pub vision: i32,
    /// Cooldowns move/attack/gather/build in ticks.
    pub cd: [i32; 4],
}

#[allow(clippy::too_many_arguments)]
const fn s(
    cost: i32,
    hp: i32,
    def: i32,
    speed: f32,
    att: i32,
    att_range: i32,
    vision: i32,
    cd: [i32; 4],
) -> UnitStats {
    UnitStats {
        cost,
        hp,
        def,
        speed,
        att,
        att_range,
        vision,
        cd,
    }
}

/// docs/games.md §3.2.
pub const STATS: [UnitStats; NUM_UNIT_TYPES] = [
    s(0, 1000, 1000, 0.0, 0, 0, 0, [0, 0, 0, 0]),
    s(50, 50, 0, 0.1, 2, 1, 3, [0, 10, 40, 40]),
    s(100, 100, 1, 0.1, 15, 1, 3, [0, 15, 0, 0]),
    s(100, 50, 0, 0.2, 10, 5, 5, [0, 10, 0, 0]),
    s(200, 200, 1, 0.0, 0, 0, 5, [0, 0, 0, 50]),
    s(500, 500, 2, 0.0, 0, 0, 5, [0, 0, 0, 50]),
];

/// Unit ids carry the owner in bits 24.. (ELF's `CombinePlayerId`), so ordering by id puts
/// all of player 0's units first, each player's in creation order.
pub type UnitId = u32;

/// An id no unit ever has (ELF's `INVALID` as a command target).
pub const NO_UNIT: UnitId = u32::MAX;

pub fn make_unit_id(raw: u32, player: u8) -> UnitId {
    (raw & 0x00ff_ffff) | ((player as u32) << 24)
}

pub fn raw_id(id: UnitId) -> u32 {
    id & 0x00ff_ffff
}

/// A summary of a unit's registered durative order, for the rule actor's idle checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentOrder {
    pub seq: u32,
    pub kind: OrderKind,
    /// Attack target (Attack only).
    pub target: Option<UnitId>,
    /// What is being built (Build only).
    pub build: Option<UnitType>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub id: UnitId,
    pub ty: UnitType,
    pub player: u8,
    pub pos: PointF,
    pub built_since: i32,
    pub hp: i32,
    pub max_hp: i32,
    /// Tick each cooldown was last started (0 at creation, as in ELF).
    pub cd_last: [i32; 4],
    /// Whoever last damaged this unit (never cleared, as in ELF).
    pub damage_from: Option<UnitId>,
    /// The registered durative order, if any; `None` means idle.
    pub order: Option<CurrentOrder>,
}

impl Unit {
    pub fn new(id: UnitId, ty: UnitType, player: u8, pos: PointF, tick: i32) -> Self {
        let st = ty.stats();
        Unit {
            id,
            ty,
            player,
            pos,
            built_since: tick,
            hp: st.hp,
            max_hp: st.hp,
            cd_last: [0; 4],
            damage_from: None,
            order: None,
        }
    }

    pub fn stats(&self) -> &'static UnitStats {
        self.ty.stats()
    }

    /// ELF's `Cooldown::Passed`: `tick - last >= cd`.
    pub fn cd_passed(&self, cd: Cd, tick: i32) -> bool {
        tick - self.cd_last[cd as usize] >= self.stats().cd[cd as usize]
    }

    pub fn is_idle(&self) -> bool {
        self.order.is_none()
    }

    pub fn order_kind(&self) -> Option<OrderKind> {
        self.order.map(|o| o.kind)
    }
}
