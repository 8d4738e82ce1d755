//! Fog of war with memory (docs/games.md §3.3 "Fog of war"; `engine/player.cc:ComputeFOW`).
//!
//! Each tick a player sees the L1 diamond of radius `vision` around each of its units (not its
//! resource fields, which give no sight in ELF). A cell in sight forgets what it remembered and
//! records the enemy units on it; a cell out of sight keeps what it showed when last seen (up to
//! [`MEMORY_PER_CELL`] units).

use crate::game::Game;
use crate::geom::PointF;
use crate::units::{UnitId, UnitType};

pub const MEMORY_PER_CELL: usize = 4;

const NOTHING: Seen = Seen {
    id: u32::MAX,
    ty: UnitType::Resource,
    built_since: 0,
    pos: PointF::new(0.0, 0.0),
};

/// An enemy unit as it was last seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seen {
    pub id: UnitId,
    pub ty: UnitType,
    pub built_since: i32,
    pub pos: PointF,
}

#[derive(Debug, Clone)]
pub struct PlayerFog {
    pub visible: Vec<bool>,
    memory: Vec<[Seen; MEMORY_PER_CELL]>,
    memory_len: Vec<u8>,
    /// The enemy base as last seen, kept while the base exists.
    pub enemy_base: Option<Seen>,
}

impl PlayerFog {
    pub fn new(cells: usize) -> Self {
        PlayerFog {
            visible: vec![false; cells],
            memory: vec![[NOTHING; MEMORY_PER_CELL]; cells],
            memory_len: vec![0; cells],
            enemy_base: None,
        }
    }

    pub fn clear(&mut self) {
        self.visible.fill(false);
        self.memory_len.fill(0);
        self.enemy_base = None;
    }

    /// What cell `loc` showed when last in sight (now, if it is in sight).
    pub fn remembered(&self, loc: usize) -> &[Seen] {
        &self.memory[loc][..self.memory_len[loc] as usize]
    }
}

/// Recompute every player's fog after a tick's effects.
pub fn compute(game: &mut Game) {
    let Game {
        players,
        units,
        map,
        ..
    } = game;
    for (p, player) in players.iter_mut().enumerate() {
        let fog = &mut player.fog;
        fog.visible.fill(false);
        // Resources give no sight, whoever owns them (`Player::ComputeFOW`: "Hide resources").
        for u in units
            .iter()
            .filter(|u| u.player as usize == p && u.ty != UnitType::Resource)
        {
            let c = u.pos.to_coord();
            if !map.is_in(c) {
                continue;
            }
            let (visible, memory_len) = (&mut fog.visible, &mut fog.memory_len);
            map.for_each_in_sight(c, u.stats().vision, |loc| {
                visible[loc] = true;
                memory_len[loc] = 0;
            });
        }
        let mut base_alive = false;
        for u in units.iter().filter(|u| u.player as usize != p) {
            let c = u.pos.to_coord();
            if !map.is_in(c) {
                continue;
            }
            let loc = map.loc(c);
            let seen = Seen {
                id: u.id,
                ty: u.ty,
                built_since: u.built_since,
                pos: u.pos,
            };
            if fog.visible[loc] {
                let n = fog.memory_len[loc] as usize;
                if n < MEMORY_PER_CELL {
                    fog.memory[loc][n] = seen;
                    fog.memory_len[loc] += 1;
                }
                if u.ty == UnitType::Base && fog.enemy_base.is_none_or(|b| b.id == u.id) {
                    fog.enemy_base = Some(seen);
                }
            }
            if fog.enemy_base.is_some_and(|b| b.id == u.id) {
                base_alive = true;
            }
        }
        if !base_alive {
            fog.enemy_base = None;
        }
    }
}
