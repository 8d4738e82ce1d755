//! The game state (spec §2): units in creation order, in-progress actions in issue order (the
//! engine's `LinkedHashMap`) with the cells they reserve, and what a unit may do now
//! (`can_execute`, the engine's `getUnitActions`). Issuing orders and running a cycle are in
//! `cycle.rs`.

use crate::actions::{self, DX, DY, UnitAction};
use crate::map::Map;
use crate::units::{TypeId, UnitType, UnitTypeTable};

/// One unit on the board.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    pub id: i64,
    pub type_id: TypeId,
    /// -1 for resources, else 0 or 1.
    pub player: i32,
    pub x: i32,
    pub y: i32,
    /// Carried resources (workers) or resources left (patches).
    pub resources: i32,
    pub hp: i32,
}

/// An action in progress: who, what, and the cycle it was issued.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Assignment {
    pub unit: i64,
    pub action: UnitAction,
    pub time: i32,
    /// Reserved cell (`y*w+x`) or -1, fixed at issue time.
    pub cell: i32,
    /// Resources committed by a PRODUCE, and the producing player.
    pub cost: i32,
    pub player: i32,
    /// Cycles until it takes effect.
    pub eta: i32,
}

/// A compact engine event of the last cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineEvent {
    Created {
        player: i32,
        type_id: TypeId,
    },
    Died {
        player: i32,
        type_id: TypeId,
    },
    Damage {
        attacker: i32,
        victim: i32,
        amount: i32,
    },
    /// Resources returned to a stockpile (`RETURN` done).
    Gathered {
        player: i32,
        amount: i32,
    },
    /// Resources picked up from a resource patch (`HARVEST` done).
    Harvested {
        player: i32,
        amount: i32,
    },
}

/// A whole game.
#[derive(Debug, Clone)]
pub struct GameState {
    pub utt: UnitTypeTable,
    pub width: i32,
    pub height: i32,
    pub walls: Vec<bool>,
    pub resources: [i32; 2],
    pub units: Vec<Unit>,
    pub actions: Vec<Assignment>,
    pub time: i32,
    pub next_id: i64,
    /// Unit id per cell, -1 when empty.
    pub(crate) grid: Vec<i64>,
    pub(crate) alternating: u32,
    pub(crate) ready: Vec<(Unit, UnitAction)>,
    pub events: Vec<EngineEvent>,
}

impl GameState {
    /// The initial state of `map`.
    pub fn new(map: &Map, utt: &UnitTypeTable) -> GameState {
        let n = (map.width * map.height) as usize;
        let mut gs = GameState {
            utt: utt.clone(),
            width: map.width,
            height: map.height,
            walls: map.walls.clone(),
            resources: map.resources,
            units: Vec::with_capacity(n),
            actions: Vec::with_capacity(n),
            time: 0,
            next_id: 0,
            grid: vec![-1; n],
            alternating: 0,
            ready: Vec::with_capacity(n),
            events: Vec::with_capacity(4 * n),
        };
        gs.reset_to(map);
        gs
    }

    /// Put the state back to `map`'s start without reallocating (same size as at `new`).
    pub fn reset_to(&mut self, map: &Map) {
        self.walls.clear();
        self.walls.extend_from_slice(&map.walls);
        self.resources = map.resources;
        self.units.clear();
        self.actions.clear();
        self.events.clear();
        self.time = 0;
        self.alternating = 0;
        self.grid.fill(-1);
        self.next_id = 0;
        for u in &map.units {
            self.add_unit(Unit {
                id: u.id,
                type_id: u.type_id,
                player: u.player,
                x: u.x,
                y: u.y,
                resources: u.resources,
                hp: u.hitpoints,
            });
            self.next_id = self.next_id.max(u.id + 1);
        }
    }

    /// Bytes this state holds, inline and on the heap (capacities included).
    pub fn footprint(&self) -> usize {
        std::mem::size_of::<GameState>()
            + self.walls.capacity()
            + self.units.capacity() * std::mem::size_of::<Unit>()
            + self.actions.capacity() * std::mem::size_of::<Assignment>()
            + self.grid.capacity() * 8
            + self.ready.capacity() * std::mem::size_of::<(Unit, UnitAction)>()
            + self.events.capacity() * std::mem::size_of::<EngineEvent>()
    }

    /// An empty state of the given size (for states read from the socket).
    pub fn empty(width: i32, height: i32, utt: &UnitTypeTable) -> GameState {
        let map = Map {
            name: String::new(),
            width,
            height,
            walls: vec![false; (width * height) as usize],
            resources: [0; 2],
            units: Vec::new(),
        };
        GameState::new(&map, utt)
    }

    pub fn clear_units(&mut self) {
        self.units.clear();
        self.actions.clear();
        self.grid.fill(-1);
    }

    pub fn in_bounds(&self, x: i32, y: i32) -> bool {
        x >= 0 && y >= 0 && x < self.width && y < self.height
    }

    pub fn wall(&self, x: i32, y: i32) -> bool {
        !self.in_bounds(x, y) || self.walls[(y * self.width + x) as usize]
    }

    pub fn unit_type(&self, u: &Unit) -> &UnitType {
        self.utt.get(u.type_id)
    }

    /// Id of the unit at (x, y), if any.
    pub fn id_at(&self, x: i32, y: i32) -> Option<i64> {
        if !self.in_bounds(x, y) {
            return None;
        }
        let id = self.grid[(y * self.width + x) as usize];
        (id >= 0).then_some(id)
    }

    pub fn unit_at(&self, x: i32, y: i32) -> Option<&Unit> {
        self.id_at(x, y).and_then(|id| self.unit(id))
    }

    pub fn unit(&self, id: i64) -> Option<&Unit> {
        self.units.iter().find(|u| u.id == id)
    }

    pub fn unit_index(&self, id: i64) -> Option<usize> {
        self.units.iter().position(|u| u.id == id)
    }

    /// Whether unit `id` has an action in progress.
    pub fn busy(&self, id: i64) -> bool {
        self.actions.iter().any(|a| a.unit == id)
    }

    pub fn assignment(&self, id: i64) -> Option<&Assignment> {
        self.actions.iter().find(|a| a.unit == id)
    }

    /// Add a unit (appended, as the engine's `addUnit`).
    pub fn add_unit(&mut self, u: Unit) {
        if self.in_bounds(u.x, u.y) {
            self.grid[(u.y * self.width + u.x) as usize] = u.id;
        }
        self.units.push(u);
    }

    /// Remove a unit and its action in progress.
    pub fn remove_unit(&mut self, id: i64) {
        if let Some(i) = self.unit_index(id) {
            let u = self.units.remove(i);
            let c = (u.y * self.width + u.x) as usize;
            if self.grid.get(c) == Some(&id) {
                self.grid[c] = -1;
            }
        }
        self.actions.retain(|a| a.unit != id);
    }

    /// Whether a cell is free of walls, units and reservations (the engine's `free`).
    pub fn free(&self, x: i32, y: i32) -> bool {
        if self.wall(x, y) || self.id_at(x, y).is_some() {
            return false;
        }
        let c = y * self.width + x;
        !self.actions.iter().any(|a| a.cell == c)
    }

    /// Resources player `p` has committed to productions in progress.
    pub fn committed(&self, p: i32) -> i32 {
        self.actions
            .iter()
            .filter(|a| a.player == p)
            .map(|a| a.cost)
            .sum()
    }

    /// Whether `u` may execute `a` now, ignoring reservations (the engine's
    /// `canExecuteAction`, i.e. `a` is among `getUnitActions`).
    pub fn can_execute(&self, u: &Unit, a: &UnitAction) -> bool {
        let t = self.unit_type(u);
        let dir_ok = (0..4).contains(&a.param);
        let neighbour = |d: i32| {
            let (x, y) = (u.x + DX[d as usize], u.y + DY[d as usize]);
            self.unit_at(x, y)
        };
        match a.kind {
            actions::NONE => true,
            actions::MOVE => {
                dir_ok && t.can_move && {
                    let (x, y) = (u.x + DX[a.param as usize], u.y + DY[a.param as usize]);
                    !self.wall(x, y) && self.id_at(x, y).is_none()
                }
            }
            actions::HARVEST => {
                dir_ok
                    && t.can_harvest
                    && u.resources == 0
                    && neighbour(a.param).is_some_and(|r| self.unit_type(r).is_resource)
            }
            actions::RETURN => {
                dir_ok
                    && t.can_harvest
                    && u.resources > 0
                    && neighbour(a.param)
                        .is_some_and(|b| self.unit_type(b).is_stockpile && b.player == u.player)
            }
            actions::PRODUCE => {
                dir_ok
                    && (a.unit_type as usize) < self.utt.types.len()
                    && t.produces(a.unit_type)
                    && u.player >= 0
                    && self.resources[u.player as usize] >= self.utt.get(a.unit_type).cost
                    && {
                        let (x, y) = (u.x + DX[a.param as usize], u.y + DY[a.param as usize]);
                        !self.wall(x, y) && self.id_at(x, y).is_none()
                    }
            }
            actions::ATTACK => {
                t.can_attack
                    && self.in_range(u, t, a.x, a.y)
                    && self
                        .unit_at(a.x, a.y)
                        .is_some_and(|e| e.player >= 0 && e.player != u.player)
            }
            _ => false,
        }
    }

    /// Range 1: the 4 orthogonal neighbours; longer ranges: `dx²+dy² <= range²`.
    pub fn in_range(&self, u: &Unit, t: &UnitType, x: i32, y: i32) -> bool {
        let (dx, dy) = (x - u.x, y - u.y);
        if t.attack_range == 1 {
            dx.abs() + dy.abs() == 1
        } else {
            dx * dx + dy * dy <= t.attack_range * t.attack_range
        }
    }
}
