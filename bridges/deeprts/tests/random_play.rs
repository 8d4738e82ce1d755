//! Random play never panics (the original segfaults on some action sequences) and keeps the
//! engine's invariants: hit points within 0..=max, resources never negative, food counts
//! never negative, unit bookkeeping, tile occupancy and the one-hot kind planes consistent.

use deeprts::engine::{Action, Game, GameConfig, Map, NONE, TILE_KINDS, UnitKind, UnitState};
use proptest::prelude::*;

fn check_invariants(g: &Game) -> Result<(), TestCaseError> {
    let t = g.terrain();
    let mut live_by_player = vec![0usize; g.players().len()];
    let mut occupied = 0;
    for &s in g.live_units() {
        let u = g.unit(s);
        // A unit killed this tick stays (Dead, 0 hp) until its own next update removes it.
        prop_assert!(
            (u.state == UnitState::Dead) == (u.hp == 0),
            "unit {} in state {:?} with {} hp",
            s,
            u.state,
            u.hp
        );
        prop_assert!(
            u.hp >= 0 && u.hp <= u.hp_max(),
            "hp {} of {}",
            u.hp,
            u.hp_max()
        );
        live_by_player[u.owner as usize] += 1;
        if u.placed {
            let n = u.size();
            for y in u.y as i32..u.y as i32 + n {
                for x in u.x as i32..u.x as i32 + n {
                    prop_assert!(t.in_bounds(x, y));
                    prop_assert_eq!(t.occupant[t.idx(x, y) as usize], s, "footprint of {}", s);
                    occupied += 1;
                }
            }
        }
    }
    prop_assert_eq!(t.occupant.iter().filter(|&&o| o != NONE).count(), occupied);
    // The one-hot kind planes the observation copies agree with the kinds (tiles that were
    // harvested empty turned into grass in both).
    let n = t.len();
    for (i, k) in t.kind.iter().enumerate() {
        for c in 0..TILE_KINDS {
            let want = f32::from(u8::from(c + 1 == k.code() as usize));
            prop_assert_eq!(
                t.kind_planes()[c * n + i],
                want,
                "kind plane {} at tile {}",
                c,
                i
            );
        }
    }
    for (i, p) in g.players().iter().enumerate() {
        prop_assert!(
            p.gold >= 0 && p.lumber >= 0 && p.stone >= 0,
            "resources of {i}"
        );
        // Food used can exceed the food once a Farm dies; training then stops.
        prop_assert!(p.food_used >= 0 && p.food >= 0);
        prop_assert_eq!(p.units.len(), live_by_player[i]);
        let by_kind: i32 = UnitKind::ALL.iter().map(|&k| p.count(k)).sum();
        prop_assert_eq!(by_kind as usize, p.units.len());
        prop_assert!(p.selected == NONE || p.units.contains(&p.selected));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_actions_never_panic_and_keep_invariants(
        map in prop::sample::select(vec!["10x10-2p", "15x15-2p", "15x15-2p-lava", "21x21-lava-maze", "21x21-lava-maze-narrow"]),
        seed in any::<u64>(),
        tm in 1u32..=10,
        flags in any::<[bool; 9]>(),
        food_limit in prop::sample::select(vec![0, 1, 3, 100]),
        gold in prop::sample::select(vec![0, 600, 1500, 100_000]),
        actions in prop::collection::vec((0u8..16, 0u8..16, 0u8..4), 1500),
    ) {
        let map = Map::builtin(map).unwrap().unwrap();
        let mut c = GameConfig::original_defaults();
        c.tick_modifier = tm;
        c.instant_town_hall = flags[0];
        c.instant_building = flags[1];
        c.harvest_forever = flags[2];
        c.auto_attack = flags[3];
        c.barracks = flags[4];
        c.archer = flags[5];
        c.footman = flags[6];
        c.farm = flags[7];
        c.compat_swapped_diagonals = flags[8];
        c.food_limit = food_limit;
        c.start_gold = gold;
        c.start_lumber = gold;
        let players = map.spawns.len().min(2);
        let mut g = Game::new(&map, c, players, seed).unwrap();
        check_invariants(&g)?;
        for &(a0, a1, wait) in &actions {
            g.do_action(0, Action::ALL[a0 as usize]);
            if players > 1 {
                g.do_action(1, Action::ALL[a1 as usize]);
            }
            for _ in 0..=wait {
                g.update();
            }
            check_invariants(&g)?;
            if g.is_terminal() {
                g.reset(seed ^ g.ticks());
                check_invariants(&g)?;
            }
        }
    }
}
