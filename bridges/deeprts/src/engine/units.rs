//! Unit types, their fixed statistics (docs/games.md §1.1) and the per-unit record the engine ticks.

/// Unit type ids as the original numbers them (`Constants.h`). The original's Peon (2) is built
/// as a Peasant and never exists in a game, so it has no variant here.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum UnitKind {
    Peasant = 1,
    TownHall = 3,
    Barracks = 4,
    Footman = 5,
    Farm = 6,
    Archer = 7,
}

impl UnitKind {
    /// Every kind, in type-id order.
    pub const ALL: [UnitKind; 6] = [
        UnitKind::Peasant,
        UnitKind::TownHall,
        UnitKind::Barracks,
        UnitKind::Footman,
        UnitKind::Farm,
        UnitKind::Archer,
    ];

    /// The original's type id (1, 3..=7).
    pub const fn type_id(self) -> u8 {
        self as u8
    }

    /// Dense index 0..6 in [`UnitKind::ALL`] order.
    pub const fn index(self) -> usize {
        match self {
            UnitKind::Peasant => 0,
            UnitKind::TownHall => 1,
            UnitKind::Barracks => 2,
            UnitKind::Footman => 3,
            UnitKind::Farm => 4,
            UnitKind::Archer => 5,
        }
    }

    #[inline]
    pub fn stats(self) -> &'static UnitStats {
        &STATS_BY_ID[self as usize]
    }

    pub fn name(self) -> &'static str {
        self.stats().name
    }
}

/// The fixed statistics of a unit type (docs/games.md §1.1, HEAD values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitStats {
    pub name: &'static str,
    pub hp: i32,
    pub damage_min: i32,
    pub damage_max: i32,
    pub range: i32,
    pub pierce: i32,
    pub armor: i32,
    pub sight: i32,
    pub gold: i32,
    pub lumber: i32,
    pub stone: i32,
    /// Build time in ticks before multiplying by the tick modifier.
    pub build_ticks: u32,
    /// Food this unit uses while it exists.
    pub food_use: i32,
    /// Food this unit supplies once built.
    pub food_supply: i32,
    /// Side of the square footprint in tiles.
    pub size: i32,
    /// Walks (and so counts as a "mobile unit" for defeat, §1.4).
    pub mobile: bool,
    pub can_attack: bool,
    pub can_harvest: bool,
    /// Accepts resource deliveries (only the Town Hall, §1.1).
    pub accepts_delivery: bool,
}

#[allow(clippy::too_many_arguments)]
const fn building(
    name: &'static str,
    hp: i32,
    armor: i32,
    sight: i32,
    cost: (i32, i32),
    build_ticks: u32,
    food_supply: i32,
    size: i32,
    accepts_delivery: bool,
) -> UnitStats {
    UnitStats {
        name,
        hp,
        damage_min: 0,
        damage_max: 0,
        range: 0,
        pierce: 0,
        armor,
        sight,
        gold: cost.0,
        lumber: cost.1,
        stone: 0,
        build_ticks,
        food_use: 0,
        food_supply,
        size,
        mobile: false,
        can_attack: false,
        can_harvest: false,
        accepts_delivery,
    }
}

#[allow(clippy::too_many_arguments)]
const fn soldier(
    name: &'static str,
    hp: i32,
    damage: (i32, i32),
    range: i32,
    pierce: i32,
    armor: i32,
    sight: i32,
    cost: (i32, i32),
    build_ticks: u32,
    can_harvest: bool,
) -> UnitStats {
    UnitStats {
        name,
        hp,
        damage_min: damage.0,
        damage_max: damage.1,
        range,
        pierce,
        armor,
        sight,
        gold: cost.0,
        lumber: cost.1,
        stone: 0,
        build_ticks,
        food_use: 1,
        food_supply: 0,
        size: 1,
        mobile: true,
        can_attack: true,
        can_harvest,
        accepts_delivery: false,
    }
}

/// Indexed by [`UnitKind::index`].
static STATS: [UnitStats; 6] = [
    soldier("Peasant", 30, (2, 9), 1, 2, 0, 2, (400, 0), 45, true),
    building("TownHall", 1200, 0, 4, (500, 250), 60, 1, 3, true),
    building("Barracks", 800, 20, 3, (700, 450), 100, 0, 3, false),
    soldier("Footman", 60, (2, 9), 1, 4, 4, 3, (600, 0), 60, false),
    building("Farm", 400, 20, 2, (500, 250), 100, 4, 1, false),
    soldier("Archer", 40, (3, 9), 4, 2, 0, 4, (500, 50), 75, false),
];

/// [`STATS`] indexed by type id (0 and 2 unused), to look stats up without a branch.
static STATS_BY_ID: [UnitStats; 8] = [
    STATS[0], STATS[0], STATS[0], STATS[1], STATS[2], STATS[3], STATS[4], STATS[5],
];

/// How much a worker carries before it walks home (§1.1).
pub const CARRY_CAPACITY: i32 = 10;

/// Unit states with the original's ids (§1.6, channel 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum UnitState {
    Spawning = 1,
    Walking = 2,
    Despawned = 3,
    Harvesting = 4,
    Building = 5,
    Combat = 6,
    Dead = 7,
    Idle = 8,
}

impl UnitState {
    pub const fn id(self) -> u8 {
        self as u8
    }
}

/// "No unit" / "no tile" in the compact `u16` references below.
pub const NONE: u16 = u16::MAX;

/// Steps of a walking path kept per unit; longer paths are re-planned when these run out.
pub const PATH_CAP: usize = 64;

/// Runs of equal states a unit can have queued behind the current one (the original's
/// `stateList`, stored run-length: with `compat_orders_keep_queue` a worker whose harvest walks
/// are cut short by moves piles up many Harvesting entries, which the original keeps).
pub const QUEUE_CAP: usize = 8;

/// What a walk is heading for; re-planning uses it when a long path was cut at [`PATH_CAP`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// Stand on this tile.
    Tile(u16),
    /// Stand where `int(hypot(x - cx, y - cy)) - sub <= range` (the original's distance, §1.2).
    Near {
        cx: i16,
        cy: i16,
        sub: i16,
        range: i16,
    },
}

impl Goal {
    pub(crate) fn reached(self, x: i32, y: i32, width: i32) -> bool {
        match self {
            Goal::Tile(t) => (y * width + x) as u16 == t,
            Goal::Near { cx, cy, sub, range } => {
                distance_to(x, y, cx as i32, cy as i32) - sub as i32 <= range as i32
            }
        }
    }
}

/// `int(hypot(dx, dy))`, the original's tile distance, in integers only.
pub fn distance_to(x: i32, y: i32, tx: i32, ty: i32) -> i32 {
    let (dx, dy) = (x - tx, y - ty);
    isqrt(dx * dx + dy * dy)
}

/// Integer square root (floor) of a small non-negative number.
pub fn isqrt(n: i32) -> i32 {
    if n <= 0 {
        return 0;
    }
    let mut r = (n as f32).sqrt() as i32;
    while r * r > n {
        r -= 1;
    }
    while (r + 1) * (r + 1) <= n {
        r += 1;
    }
    r
}

/// One unit slot of a game. Slots are reused after a death; every reference to a dead slot is
/// cleared when it dies, so a `u16` slot index is a safe reference.
#[derive(Debug, Clone)]
pub struct Unit {
    /// Creation counter of the game, unique within an episode.
    pub uid: u32,
    pub kind: UnitKind,
    pub owner: u8,
    pub state: UnitState,
    /// Whether the unit stands on the map (false while despawned inside a building or spawning).
    pub placed: bool,
    /// Top-left tile of the footprint.
    pub x: i16,
    pub y: i16,
    pub hp: i32,
    /// Carried gold, lumber, stone.
    pub carry: [i32; 3],
    /// A building supplies food only once it is complete.
    pub(crate) supplying: bool,
    /// States queued behind the current one, the last resumed first (the original's
    /// `stateList`): a walk that ends resumes the harvest or combat that started it. Stored as
    /// runs (state, how many), `queue_len` runs in use.
    pub(crate) queue: [(UnitState, u16); QUEUE_CAP],
    pub(crate) queue_len: u8,

    /// Ticks waited on the current tile; kept across walks, as the original keeps it.
    pub(crate) walk_timer: u32,
    /// The tile the walk heads for (the original's `walkingGoalID`).
    pub(crate) walk_goal: u16,
    pub(crate) goal: Goal,
    pub(crate) path: [u16; PATH_CAP],
    pub(crate) path_len: u8,
    pub(crate) path_pos: u8,
    pub(crate) path_cut: bool,
    /// Steps left before a chasing walk hands back to combat (0 = walk to the goal).
    pub(crate) steps_left: u16,

    pub(crate) harvest_timer: u32,
    pub(crate) harvest_target: u16,
    pub(crate) harvest_phase: u8,

    pub(crate) combat_timer: u32,
    pub(crate) combat_target: u16,

    pub(crate) build_timer: u32,
    pub(crate) build_duration: u32,
    pub(crate) build_entity: u16,
    /// Where a building worker reappears if its building is gone.
    pub(crate) build_anchor: u16,

    pub(crate) spawn_timer: u32,
    pub(crate) spawn_duration: u32,
    pub(crate) spawn_tile: u16,
    pub(crate) built_by: u16,
}

impl Unit {
    pub(crate) fn new(uid: u32, kind: UnitKind, owner: u8, combat_interval: u32) -> Unit {
        Unit {
            uid,
            kind,
            owner,
            state: UnitState::Despawned,
            placed: false,
            x: 0,
            y: 0,
            hp: kind.stats().hp,
            carry: [0; 3],
            supplying: false,
            queue: [(UnitState::Idle, 0); QUEUE_CAP],
            queue_len: 0,
            walk_timer: 0,
            walk_goal: NONE,
            goal: Goal::Tile(NONE),
            path: [NONE; PATH_CAP],
            path_len: 0,
            path_pos: 0,
            path_cut: false,
            steps_left: 0,
            harvest_timer: 0,
            harvest_target: NONE,
            harvest_phase: 0,
            combat_timer: combat_interval,
            combat_target: NONE,
            build_timer: 0,
            build_duration: 0,
            build_entity: NONE,
            build_anchor: NONE,
            spawn_timer: 0,
            spawn_duration: 0,
            spawn_tile: NONE,
            built_by: NONE,
        }
    }

    pub fn stats(&self) -> &'static UnitStats {
        self.kind.stats()
    }

    /// Footprint side in tiles.
    pub fn size(&self) -> i32 {
        self.kind.stats().size
    }

    /// Centre tile of the footprint (the original's `centerTile`).
    pub fn centre(&self) -> (i32, i32) {
        let h = self.size() / 2;
        (self.x as i32 + h, self.y as i32 + h)
    }

    /// The unit this one is fighting, while in combat.
    pub fn combat_target(&self) -> Option<u16> {
        (self.state == UnitState::Combat && self.combat_target != NONE)
            .then_some(self.combat_target)
    }

    pub fn carried(&self) -> i32 {
        self.carry.iter().sum()
    }

    pub fn hp_max(&self) -> i32 {
        self.kind.stats().hp
    }

    /// The combat distance from this unit's tile to `target` (§1.2): `int(hypot(Δ to the
    /// target's centre)) − floor(targetWidth/2)`.
    pub fn distance_to_unit(&self, target: &Unit) -> i32 {
        let (cx, cy) = target.centre();
        distance_to(self.x as i32, self.y as i32, cx, cy) - target.size() / 2
    }
}
