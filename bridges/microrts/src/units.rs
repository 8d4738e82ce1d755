//! Unit types and the unit type table (docs/microrts.md §2.1).
//!
//! Version 2 (`VERSION_ORIGINAL_FINETUNED`) is the competition and gym default; version 1
//! (`VERSION_ORIGINAL`) differs in Base/Barracks produce time and the Heavy's hp, cost and speed.

/// Index of a unit type in the table; the same as the engine's `UnitType.ID`.
pub type TypeId = u8;

pub const RESOURCE: TypeId = 0;
pub const BASE: TypeId = 1;
pub const BARRACKS: TypeId = 2;
pub const WORKER: TypeId = 3;
pub const LIGHT: TypeId = 4;
pub const HEAVY: TypeId = 5;
pub const RANGED: TypeId = 6;
/// Number of unit types in both tables.
pub const NUM_TYPES: usize = 7;

/// The engine's names, in `ID` order.
pub const TYPE_NAMES: [&str; NUM_TYPES] = [
    "Resource", "Base", "Barracks", "Worker", "Light", "Heavy", "Ranged",
];

/// One unit type's constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitType {
    pub id: TypeId,
    pub cost: i32,
    pub hp: i32,
    pub damage: i32,
    pub attack_range: i32,
    pub produce_time: i32,
    pub move_time: i32,
    pub attack_time: i32,
    pub harvest_time: i32,
    pub return_time: i32,
    pub harvest_amount: i32,
    pub sight_radius: i32,
    pub is_resource: bool,
    pub is_stockpile: bool,
    pub can_harvest: bool,
    pub can_move: bool,
    pub can_attack: bool,
    /// Bit set of the types this one produces (`1 << TypeId`).
    pub produces: u8,
}

impl UnitType {
    pub fn name(&self) -> &'static str {
        TYPE_NAMES[self.id as usize]
    }

    pub fn produces(&self, t: TypeId) -> bool {
        self.produces & (1 << t) != 0
    }
}

/// How two same-cycle actions that use the same cell are resolved (spec §2 "Conflict resolution").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConflictStrategy {
    /// Both become NONE of the shorter duration (the default, `1`).
    CancelBoth = 1,
    /// The older action is kept and the new one is cancelled, alternating with cancelling the
    /// old one (`3`); deterministic, unlike the engine's random strategy `2`, which is not offered.
    Alternating = 3,
}

/// The table: one [`UnitType`] per id.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnitTypeTable {
    pub version: u8,
    pub types: [UnitType; NUM_TYPES],
    pub conflicts: ConflictStrategy,
}

const fn base_type(id: TypeId) -> UnitType {
    UnitType {
        id,
        cost: 1,
        hp: 1,
        damage: 1,
        attack_range: 1,
        produce_time: 10,
        move_time: 1,
        attack_time: 1,
        harvest_time: 10,
        return_time: 10,
        harvest_amount: 1,
        sight_radius: 4,
        is_resource: false,
        is_stockpile: false,
        can_harvest: false,
        can_move: true,
        can_attack: true,
        produces: 0,
    }
}

impl UnitTypeTable {
    /// Version 1 (`1`) or 2 (`2`, the default); anything else is refused by the caller.
    pub fn new(version: u8) -> UnitTypeTable {
        let v1 = version == 1;
        let mut resource = base_type(RESOURCE);
        resource.is_resource = true;
        resource.can_move = false;
        resource.can_attack = false;
        resource.sight_radius = 0;
        resource.hp = 1;

        let mut base = base_type(BASE);
        base.cost = 10;
        base.hp = 10;
        base.produce_time = if v1 { 250 } else { 200 };
        base.is_stockpile = true;
        base.can_move = false;
        base.can_attack = false;
        base.sight_radius = 5;
        base.produces = 1 << WORKER;

        let mut barracks = base_type(BARRACKS);
        barracks.cost = 5;
        barracks.hp = 4;
        barracks.produce_time = if v1 { 200 } else { 100 };
        barracks.can_move = false;
        barracks.can_attack = false;
        barracks.sight_radius = 3;
        barracks.produces = (1 << LIGHT) | (1 << HEAVY) | (1 << RANGED);

        let mut worker = base_type(WORKER);
        worker.cost = 1;
        worker.hp = 1;
        worker.damage = 1;
        worker.produce_time = 50;
        worker.move_time = 10;
        worker.attack_time = 5;
        worker.harvest_time = 20;
        worker.return_time = 10;
        worker.can_harvest = true;
        worker.sight_radius = 3;
        worker.produces = (1 << BASE) | (1 << BARRACKS);

        let mut light = base_type(LIGHT);
        light.cost = 2;
        light.hp = 4;
        light.damage = 2;
        light.produce_time = 80;
        light.move_time = 8;
        light.attack_time = 5;
        light.sight_radius = 2;

        let mut heavy = base_type(HEAVY);
        heavy.cost = if v1 { 2 } else { 3 };
        heavy.hp = if v1 { 4 } else { 8 };
        heavy.damage = 4;
        heavy.produce_time = 120;
        heavy.move_time = if v1 { 12 } else { 10 };
        heavy.attack_time = 5;
        heavy.sight_radius = 2;

        let mut ranged = base_type(RANGED);
        ranged.cost = 2;
        ranged.hp = 1;
        ranged.damage = 1;
        ranged.attack_range = 3;
        ranged.produce_time = 100;
        ranged.move_time = 10;
        ranged.attack_time = 5;
        ranged.sight_radius = 3;

        UnitTypeTable {
            version: if v1 { 1 } else { 2 },
            types: [resource, base, barracks, worker, light, heavy, ranged],
            conflicts: ConflictStrategy::CancelBoth,
        }
    }

    pub fn get(&self, t: TypeId) -> &UnitType {
        &self.types[t as usize]
    }

    /// The id of the type named `name` (the engine's names, case-sensitive).
    pub fn by_name(&self, name: &str) -> Option<TypeId> {
        TYPE_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| i as TypeId)
    }

    /// The largest attack range in the table (3), which sizes the GridNet attack window.
    pub fn max_attack_range(&self) -> i32 {
        self.types.iter().map(|t| t.attack_range).max().unwrap_or(1)
    }
}
