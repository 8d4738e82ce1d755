//! Helpers shared by the tests: ASCII maps, ticking, finding and selecting units; pools and a
//! seeded host policy that is uniform over the legal actions.
#![allow(dead_code)]

use bot_host_sdk::DirectPool;
use deeprts::DeepRts;
use deeprts::engine::{Action, Game, GameConfig, Map, UnitKind};

/// A game on an ASCII map (legend in `TileKind::ascii`), the original's defaults changed by `f`.
pub fn game(rows: &[&str], players: usize, f: impl FnOnce(&mut GameConfig)) -> Game {
    let map = Map::from_ascii("test map", rows).unwrap();
    let mut c = GameConfig::original_defaults();
    f(&mut c);
    Game::new(&map, c, players, 1).unwrap()
}

pub fn ticks(g: &mut Game, n: u32) {
    for _ in 0..n {
        g.update();
    }
}

/// The first unit of `kind` of player `p`.
pub fn first(g: &Game, p: usize, kind: UnitKind) -> u16 {
    *g.player(p)
        .units
        .iter()
        .find(|&&s| g.unit(s).kind == kind)
        .expect("unit")
}

pub fn at(g: &Game, slot: u16) -> (i32, i32) {
    let u = g.unit(slot);
    assert!(u.placed, "unit {slot} is not on the map");
    (u.x as i32, u.y as i32)
}

pub fn select(g: &mut Game, p: usize, slot: u16) {
    for _ in 0..g.player(p).units.len() {
        if g.player(p).selected == slot {
            return;
        }
        assert!(g.do_action(p, Action::NextUnit));
    }
    assert_eq!(g.player(p).selected, slot);
}

pub const OPEN: [&str; 6] = [
    "########", "#......#", "#.P....#", "#......#", "#...G..#", "########",
];

/// A Town Hall at (1..3, 1..3); its Peasant comes out at (4, 1) and walks next to the gold at
/// (4, 4) and the hall at once.
pub fn with_hall(harvest_forever: bool) -> (Game, u16, u16) {
    let mut g = game(&OPEN, 1, |c| {
        c.instant_town_hall = true;
        c.harvest_forever = harvest_forever;
    });
    let hall = first(&g, 0, UnitKind::TownHall);
    assert_eq!(at(&g, hall), (1, 1));
    assert_eq!(
        g.player(0).selected,
        deeprts::engine::NONE,
        "the builder went inside; nothing is selected (the original selects no new unit)"
    );
    ticks(&mut g, 1);
    let p = first(&g, 0, UnitKind::Peasant);
    assert_eq!(at(&g, p), (4, 1), "the builder comes out next to its hall");
    select(&mut g, 0, p);
    for _ in 0..2 {
        g.do_action(0, Action::MoveDown);
        // A step waits tm ticks on the tile and leaves on the next (the original's timer).
        ticks(&mut g, 11);
    }
    assert_eq!(at(&g, p), (4, 3));
    (g, hall, p)
}

pub fn pool(config: &str, envs: usize) -> DirectPool<DeepRts> {
    DirectPool::<DeepRts>::new(config, envs).unwrap_or_else(|e| panic!("{config}: {e}"))
}

pub fn create_err(config: &str) -> String {
    DirectPool::<DeepRts>::new(config, 1).unwrap_err().0
}

/// A seeded host policy: uniform over the legal actions of each row.
pub struct Random(pub bot_host_sdk::Rng);

impl Random {
    pub fn act(&mut self, p: &DirectPool<DeepRts>) -> Vec<i32> {
        let n = p.spec().action.nvec[0] as usize;
        p.mask
            .chunks(n)
            .map(|row| {
                let legal: Vec<usize> = (0..n).filter(|&i| row[i] == 1).collect();
                assert!(!legal.is_empty(), "every mask row has a legal action");
                legal[self.0.below(legal.len())] as i32
            })
            .collect()
    }
}
