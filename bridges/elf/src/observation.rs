//! What a host slot observes (docs/games.md §3.6; `game_MC/state_feature.cc`).
//!
//! Planes `[C, H, W]` of `f32`, averaged per cell over the units in it (a unit is in cell
//! `(int(x), int(y))`): unit-type one-hot, affiliation (own 1, enemy 2), hit-point ratio, and
//! the player's resource as a one-hot bucket `resource / 50` (capped at 4) filling its plane.
//! `history` adds ELF's BUILD_HISTORY planes (own base hit-point ratio, a build-since decay
//! `1 / (age + 1)` - ELF's `50 / (age + 1)` scaled to [0, 1] - and 7 age bins);
//! `prev_seen` also adds what the fog remembers of cells out of sight (type and age bins).
//! With `fow`, enemy units show only when in sight.

use crate::game::Game;
use crate::units::{NUM_UNIT_TYPES, UnitType};

pub const AGE_EDGES: [i32; 6] = [200, 500, 1000, 2000, 5000, 10000];
pub const AGE_BINS: usize = AGE_EDGES.len() + 1;
pub const RESOURCE_BINS: usize = 5;
const RESOURCE_GRID: i32 = 50;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeatureSet {
    /// Type, affiliation, hit points, resource: 13 planes.
    Basic,
    /// ELF's 22-plane layout, every plane filled.
    History,
    /// The 22 planes plus 13 of fog memory: 35 planes.
    PrevSeen,
}

impl FeatureSet {
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "basic" => Some(FeatureSet::Basic),
            "history" => Some(FeatureSet::History),
            "prev_seen" => Some(FeatureSet::PrevSeen),
            _ => None,
        }
    }

    pub fn channels(self) -> usize {
        self.names().len()
    }

    pub fn names(self) -> Vec<String> {
        let mut n: Vec<String> = UnitType::ALL
            .iter()
            .map(|t| format!("type_{}", t.name()))
            .collect();
        n.push("affiliation".into());
        n.push("hp_ratio".into());
        if self != FeatureSet::Basic {
            n.push("base_hp_ratio".into());
            n.push("build_since_decay".into());
            n.extend((0..AGE_BINS).map(|i| format!("age_bin_{i}")));
        }
        if self == FeatureSet::PrevSeen {
            n.extend(
                UnitType::ALL
                    .iter()
                    .map(|t| format!("seen_type_{}", t.name())),
            );
            n.extend((0..AGE_BINS).map(|i| format!("seen_age_bin_{i}")));
        }
        n.extend((0..RESOURCE_BINS).map(|i| format!("resource_bin_{i}")));
        n
    }

    fn offsets(self) -> Offsets {
        let hist = self != FeatureSet::Basic;
        let base_hp = 8;
        let decay = 9;
        let age = 10;
        let seen_type = age + AGE_BINS;
        let seen_age = seen_type + NUM_UNIT_TYPES;
        Offsets {
            affiliation: 6,
            hp: 7,
            base_hp: hist.then_some(base_hp),
            decay: hist.then_some(decay),
            age: hist.then_some(age),
            seen_type: (self == FeatureSet::PrevSeen).then_some(seen_type),
            seen_age: (self == FeatureSet::PrevSeen).then_some(seen_age),
            resource: self.channels() - RESOURCE_BINS,
        }
    }
}

struct Offsets {
    affiliation: usize,
    hp: usize,
    base_hp: Option<usize>,
    decay: Option<usize>,
    age: Option<usize>,
    seen_type: Option<usize>,
    seen_age: Option<usize>,
    resource: usize,
}

/// Upper bound of any plane value (affiliation is 2 for enemies).
pub const PLANE_HIGH: f32 = 2.0;

pub fn age_bin(age: i32) -> usize {
    AGE_EDGES.iter().take_while(|&&e| age >= e).count()
}

/// Names and bounds of the feature vector.
pub const VECTOR_NAMES: [&str; 9] = [
    "resource_per_1000",
    "tick_fraction",
    "workers_capped_3",
    "troops_capped_5",
    "barracks_capped_1",
    "base_hp_ratio",
    "resource_field_ratio",
    "enemies_seen_capped_10",
    "enemy_base_known",
];
pub const VECTOR_HIGH: [f32; 9] = [10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];

/// Per-cell averaging buffers, reused between calls.
#[derive(Debug, Clone, Default)]
pub struct PlaneScratch {
    counts: Vec<u16>,
    touched: Vec<u32>,
}

impl PlaneScratch {
    fn add(&mut self, out: &mut [f32], idx: usize, v: f32) {
        if self.counts[idx] == 0 {
            self.touched.push(idx as u32);
        }
        self.counts[idx] += 1;
        out[idx] += v;
    }
}

/// Fill `out` (`C*H*W`) with the planes of `player`.
pub fn write_planes(
    game: &Game,
    player: u8,
    fow: bool,
    features: FeatureSet,
    scratch: &mut PlaneScratch,
    out: &mut [f32],
) {
    let m = &game.map;
    let (w, h) = (m.width as usize, m.height as usize);
    let plane = w * h;
    out.fill(0.0);
    scratch.counts.clear();
    scratch.counts.resize(out.len(), 0);
    scratch.touched.clear();
    let off = features.offsets();
    let at = |c: usize, x: usize, y: usize| c * plane + y * w + x;
    let tick = game.tick;
    let mut base_hp = 0.0;
    for u in game.units() {
        let own = u.player == player;
        if !own && fow && !game.sees(player, u) {
            continue;
        }
        let x = (u.pos.x.max(0.0) as usize).min(w - 1);
        let y = (u.pos.y.max(0.0) as usize).min(h - 1);
        let hp = u.hp as f32 / (u.max_hp as f32 + 1e-6);
        scratch.add(out, at(u.ty.index(), x, y), 1.0);
        scratch.add(out, at(off.affiliation, x, y), if own { 1.0 } else { 2.0 });
        scratch.add(out, at(off.hp, x, y), hp);
        let age = tick - u.built_since;
        if let (Some(d), Some(a)) = (off.decay, off.age) {
            scratch.add(out, at(d, x, y), 1.0 / (age.max(0) as f32 + 1.0));
            scratch.add(out, at(a + age_bin(age), x, y), 1.0);
        }
        if own && u.ty == UnitType::Base {
            base_hp = hp;
        }
    }
    if let (Some(st), Some(sa)) = (off.seen_type, off.seen_age) {
        let fog = &game.players[player as usize].fog;
        for loc in 0..plane {
            if fog.visible[loc] {
                continue;
            }
            let c = m.coord(loc);
            for s in fog.remembered(loc) {
                let (x, y) = (c.x as usize, c.y as usize);
                scratch.add(out, at(st + s.ty.index(), x, y), 1.0);
                scratch.add(out, at(sa + age_bin(tick - s.built_since), x, y), 1.0);
            }
        }
    }
    for &i in &scratch.touched {
        let i = i as usize;
        out[i] /= scratch.counts[i] as f32;
    }
    let bucket = (game.players[player as usize].resource.max(0) / RESOURCE_GRID)
        .min(RESOURCE_BINS as i32 - 1);
    let c = off.resource + bucket as usize;
    out[c * plane..(c + 1) * plane].fill(1.0);
    if let Some(b) = off.base_hp {
        out[b * plane..(b + 1) * plane].fill(base_hp);
    }
}

/// Fill the feature vector of `player` (see [`VECTOR_NAMES`]).
pub fn write_vector(game: &Game, player: u8, fow: bool, out: &mut [f32]) {
    let mut n = [0usize; NUM_UNIT_TYPES];
    let mut base_hp = 0.0;
    let mut field = 0.0;
    let mut enemies = 0;
    for u in game.units() {
        if u.player == player {
            n[u.ty.index()] += 1;
            let ratio = u.hp as f32 / u.max_hp as f32;
            match u.ty {
                UnitType::Base => base_hp = ratio,
                UnitType::Resource if field == 0.0 => field = ratio,
                _ => {}
            }
        } else if u.ty != UnitType::Resource && (!fow || game.sees(player, u)) {
            enemies += 1;
        }
    }
    let p = &game.players[player as usize];
    let enemy_base_known = if fow {
        p.fog.enemy_base.is_some()
    } else {
        game.units()
            .iter()
            .any(|u| u.player != player && u.ty == UnitType::Base)
    };
    let troops = n[UnitType::Melee.index()] + n[UnitType::Range.index()];
    let v = [
        (p.resource.max(0) as f32 / 1000.0).min(10.0),
        (game.tick as f32 / game.rules.max_tick.max(1) as f32).clamp(0.0, 1.0),
        n[UnitType::Worker.index()].min(3) as f32 / 3.0,
        troops.min(5) as f32 / 5.0,
        n[UnitType::Barracks.index()].min(1) as f32,
        base_hp.clamp(0.0, 1.0),
        field.clamp(0.0, 1.0),
        enemies.min(10) as f32 / 10.0,
        f32::from(u8::from(enemy_base_known)),
    ];
    out[..v.len()].copy_from_slice(&v);
}
