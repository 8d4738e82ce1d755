//! Engine rules as data (docs/games.md §1.2–§1.4), units: walking, blocked moves, diagonals, combat
//! and retaliation, chasing, lava, selection, defeat. A small map, actions and ticks, and the
//! expected state afterwards.

mod common;

use common::*;
use deeprts::engine::{Action, GameConfig, GameEvent, NONE, UnitKind, UnitState};

#[test]
fn a_move_takes_tick_modifier_plus_one_ticks_per_grass_tile() {
    // The original's `Walking::update`: while `walking_timer < walking_interval × walk
    // modifier of the tile the unit stands on` it counts the timer up and waits; on the next
    // tick it steps. The walk state ends one tick after the last step (an empty path calls
    // `transitionState`). Walk modifiers (`tile_properties.json`): Grass 1, Spawn 0.
    let mut g = game(&OPEN, 1, |_| {});
    let p = first(&g, 0, UnitKind::Peasant);
    assert_eq!(at(&g, p), (2, 2));
    assert!(g.do_action(0, Action::MoveRight));
    assert_eq!(g.unit(p).state, UnitState::Walking);
    ticks(&mut g, 1);
    assert_eq!(
        at(&g, p),
        (3, 2),
        "the spawn tile (modifier 0) is left at once"
    );
    assert_eq!(
        g.unit(p).state,
        UnitState::Walking,
        "the walk ends a tick later"
    );
    ticks(&mut g, 1);
    assert_eq!(g.unit(p).state, UnitState::Idle);
    assert!(g.do_action(0, Action::MoveRight));
    ticks(&mut g, 10);
    assert_eq!(at(&g, p), (3, 2), "grass: waits tm = 10 ticks");
    ticks(&mut g, 1);
    assert_eq!(at(&g, p), (4, 2), "and steps on the 11th");
    ticks(&mut g, 1);
    assert_eq!(g.unit(p).state, UnitState::Idle);
    // Re-issuing the same move every tick does not restart the walk.
    for _ in 0..11 {
        g.do_action(0, Action::MoveRight);
        g.update();
    }
    assert_eq!(at(&g, p), (5, 2));
}

#[test]
fn desert_and_lava_are_left_in_half_the_time() {
    let mut g = game(&["#####", "#Pdd#", "#####"], 1, |c| {
        c.tile_damage_modifier = 0.0
    });
    // Desert's walk modifier is 0.5: the wait is ceil(0.5 × tm) = 5 ticks, the step the 6th.
    let p = first(&g, 0, UnitKind::Peasant);
    g.do_action(0, Action::MoveRight);
    ticks(&mut g, 1);
    assert_eq!(at(&g, p), (2, 1), "the spawn tile (modifier 0): 1 tick");
    g.do_action(0, Action::MoveRight);
    ticks(&mut g, 5);
    assert_eq!(at(&g, p), (2, 1));
    ticks(&mut g, 1);
    assert_eq!(at(&g, p), (3, 1), "desert: 5 + 1 ticks");
}

#[test]
fn diagonal_moves_go_where_they_say_and_the_swap_is_a_compat_option() {
    for (swapped, up_right, down_left) in [(false, (3, 1), (1, 3)), (true, (1, 3), (3, 1))] {
        let mut g = game(&["#####", "#...#", "#.P.#", "#...#", "#####"], 1, |c| {
            c.compat_swapped_diagonals = swapped
        });
        let p = first(&g, 0, UnitKind::Peasant);
        g.do_action(0, Action::MoveUpRight);
        ticks(&mut g, 10);
        assert_eq!(at(&g, p), up_right, "MoveUpRight, swapped = {swapped}");
        let mut g = game(&["#####", "#...#", "#.P.#", "#...#", "#####"], 1, |c| {
            c.compat_swapped_diagonals = swapped
        });
        g.do_action(0, Action::MoveDownLeft);
        ticks(&mut g, 10);
        assert_eq!(at(&g, first(&g, 0, UnitKind::Peasant)), down_left);
    }
}

#[test]
fn moves_into_walls_and_off_the_map_are_illegal_no_ops() {
    let mut g = game(&["P.", ".."], 1, |_| {});
    let p = first(&g, 0, UnitKind::Peasant);
    for a in [
        Action::MoveLeft,
        Action::MoveUp,
        Action::MoveUpLeft,
        Action::MoveUpRight,
    ] {
        assert!(!g.is_legal(0, a), "{a:?} leaves the map");
        assert!(!g.do_action(0, a));
    }
    assert!(g.is_legal(0, Action::MoveDownRight));
    let mut w = game(&["#P#", "###"], 1, |_| {});
    assert!(!w.do_action(0, Action::MoveLeft));
    assert!(!w.do_action(0, Action::MoveDown));
    assert_eq!(
        w.unit(first(&w, 0, UnitKind::Peasant)).state,
        UnitState::Idle
    );
    assert_eq!(at(&g, p), (0, 0));
}

#[test]
fn combat_hits_every_tick_modifier_and_an_idle_victim_retaliates() {
    let mut g = game(&["######", "#PP..#", "######"], 2, |_| {});
    let (a, b) = (
        first(&g, 0, UnitKind::Peasant),
        first(&g, 1, UnitKind::Peasant),
    );
    assert!(g.is_legal(0, Action::Attack));
    assert!(g.do_action(0, Action::Attack));
    g.update();
    assert!(g.unit(b).hp < 30, "the first hit lands at once");
    assert!(
        g.unit(a).hp < 30,
        "the idle victim struck back in the same tick"
    );
    assert_eq!(g.unit(b).state, UnitState::Combat);
    assert_eq!(g.unit(b).combat_target(), Some(a));
    let s = (g.player(0).stats, g.player(1).stats);
    assert_eq!(s.0.damage_done, s.1.damage_taken);
    assert_eq!(s.1.damage_done, s.0.damage_taken);
    let hp = (g.unit(a).hp, g.unit(b).hp);
    ticks(&mut g, 9);
    assert_eq!(
        (g.unit(a).hp, g.unit(b).hp),
        hp,
        "no hit before the interval"
    );
    let mut hits = Vec::new();
    while !g.is_terminal() {
        g.clear_events();
        g.update();
        for e in g.events().as_slice() {
            if let GameEvent::Damage { amount, .. } = e {
                hits.push(*amount);
            }
        }
        assert!(g.ticks() < 200, "someone dies");
    }
    // Peasant on peasant: base 4..=11, x = base + 2, damage in [x, 1.5x].
    assert!(hits.iter().all(|&d| (6..=19).contains(&d)), "{hits:?}");
    let winner = g.winner().expect("one survivor");
    let loser = 1 - winner;
    assert!(g.player(loser).defeated);
    assert_eq!(g.player(loser).units.len(), 0);
    assert_eq!(g.player(loser).stats.units_lost, 1);
    let survivor = g.player(winner).units[0];
    assert_eq!(g.unit(survivor).state, UnitState::Idle);
}

#[test]
fn a_footman_chases_a_fleeing_target() {
    // Spawn tiles stay blocked (§1.5), so the room is three rows high.
    let rows = [
        "##########",
        "#P.......#",
        "#........#",
        "#.....P..#",
        "##########",
    ];
    let mut g = game(&rows, 2, |_| {});
    let f = g.spawn_unit(0, UnitKind::Footman, 5, 3).unwrap();
    let victim = first(&g, 1, UnitKind::Peasant);
    select(&mut g, 0, f);
    assert!(g.do_action(0, Action::Attack));
    g.update();
    assert_eq!(g.unit(f).combat_target(), Some(victim));
    let mut chased = false;
    for _ in 0..200 {
        // The victim keeps running right, so it never stands idle to strike back.
        g.do_action(1, Action::MoveRight);
        g.update();
        chased |= g.unit(f).placed && g.unit(f).x > 5;
        if g.is_terminal() {
            break;
        }
    }
    assert!(chased, "the footman walked after its target");
    assert!(g.is_terminal(), "and killed it");
    assert_eq!(g.winner(), Some(0));
}

#[test]
fn lava_burns_every_tick_and_the_maze_modifier_kills_at_once() {
    let rows = ["#####", "#Px.#", "#####"];
    let mut g = game(&rows, 1, |_| {});
    let p = first(&g, 0, UnitKind::Peasant);
    g.do_action(0, Action::MoveRight);
    ticks(&mut g, 1);
    assert_eq!(at(&g, p), (2, 1), "off the spawn tile in one tick");
    assert_eq!(g.unit(p).hp, 29, "one damage on the arrival tick");
    assert_eq!(g.player(0).stats.lava_touches, 1);
    ticks(&mut g, 4);
    assert_eq!(g.unit(p).hp, 25, "and one every tick on lava");

    // 100 damage on arrival; the killed unit stays (Dead) on its tile until its next update,
    // where the original removes it and checks the defeat rule.
    let mut g = game(&rows, 1, |c| c.tile_damage_modifier = 100.0);
    g.do_action(0, Action::MoveRight);
    ticks(&mut g, 1);
    assert!(!g.is_terminal(), "dead, not yet removed");
    ticks(&mut g, 1);
    let kinds: Vec<_> = g.events().as_slice().to_vec();
    assert!(
        kinds
            .iter()
            .any(|e| matches!(e, GameEvent::HazardTouched { x: 2, y: 1, .. }))
    );
    assert!(kinds.iter().any(|e| matches!(
        e,
        GameEvent::UnitDied {
            kind: UnitKind::Peasant,
            ..
        }
    )));
    assert!(g.player(0).defeated);
    assert!(g.is_terminal());
    assert_eq!(g.winner(), None, "a lone player's defeat has no winner");
}

#[test]
fn next_and_previous_cycle_through_every_unit_buildings_included() {
    // The original's `Player::nextUnit` / `previousUnit`: the selection's index in the unit
    // list (0 when nothing is selected, `_getNextPrevUnitIdx`) plus or minus one, wrapped.
    let mut g = game(&OPEN, 1, |c| c.instant_town_hall = true);
    ticks(&mut g, 1);
    let units = g.player(0).units.clone();
    assert_eq!(units.len(), 2);
    assert_eq!(
        g.player(0).selected,
        NONE,
        "the Peasant that went into its hall lost the selection; the hall is not selected"
    );
    assert!(
        !g.is_legal(0, Action::MoveLeft),
        "unit actions need a selection"
    );
    g.do_action(0, Action::NextUnit);
    assert_eq!(
        g.player(0).selected,
        units[1],
        "nothing selected: index 0, Next takes the second unit"
    );
    g.do_action(0, Action::NextUnit);
    assert_eq!(g.player(0).selected, units[0], "wraps forward");
    g.do_action(0, Action::PreviousUnit);
    assert_eq!(g.player(0).selected, units[1], "wraps backward to the last");
    g.player_mut(0).selected = NONE;
    g.do_action(0, Action::PreviousUnit);
    assert_eq!(
        g.player(0).selected,
        units[1],
        "nothing selected: index 0, Previous takes the last"
    );
    let one = game(&OPEN, 1, |_| {});
    assert!(
        !one.is_legal(0, Action::NextUnit),
        "one unit, already selected"
    );
    assert!(one.is_legal(0, Action::NoAction));
}

#[test]
fn the_defeat_rule_counts_halls_with_gold_barracks_with_gold_and_mobile_units() {
    let mut g = game(&OPEN, 1, |c| {
        c.instant_town_hall = true;
        c.start_gold = 400;
    });
    ticks(&mut g, 1);
    let p = first(&g, 0, UnitKind::Peasant);
    g.set_hp(p, 0);
    ticks(&mut g, 1);
    assert!(
        !g.player(0).defeated,
        "a Town Hall and 400 gold keep the player in"
    );
    g.player_mut(0).gold = 399;
    ticks(&mut g, 1);
    assert!(g.player(0).defeated);
    assert!(g.is_terminal());
    let before = g.ticks();
    ticks(&mut g, 5);
    assert_eq!(g.ticks(), before, "a terminal game does not tick");
}

#[test]
fn walks_take_a_shortest_path_and_the_originals_jump_point_search_is_a_compat_switch() {
    use deeprts::engine::PathFinder;
    // The Peasant stands on (1, 1); the walk goes to (3, 4).
    let rows = [
        "#######", "#P....#", "#.#...#", "#.....#", "#.#...#", "#######",
    ];
    let g = game(&rows, 1, |c| *c = c.clone().with_original_bugs());
    let t = g.terrain();
    let xy = |path: &[u16]| path.iter().map(|&i| t.xy(i)).collect::<Vec<_>>();
    let (start, end) = (t.idx(1, 1), t.idx(3, 4));
    let mut finder = PathFinder::new(t.len());
    let mut path = [0u16; 8];
    let bfs = finder
        .search_walk(t, start, |i| t.walkable(i), |_, _, i| i == end, &mut path)
        .unwrap();
    assert_eq!(
        xy(&path[..bfs.steps]),
        [(1, 2), (2, 3), (3, 4)],
        "breadth-first: a shortest path, 3 steps"
    );
    // `util/JPS.h` as `Walking::init` calls it: the greedy try fails (the start tile is
    // occupied); the search costs a diagonal 1 (Chebyshev) but estimates the rest by Manhattan
    // distance, which overestimates, so it settles on a path one step longer.
    let jps = finder
        .jps_walk(t, start, end, |i| t.walkable(i), &mut path)
        .unwrap();
    assert_eq!(
        xy(&path[..jps.steps]),
        [(2, 1), (3, 2), (3, 3), (3, 4)],
        "Jump Point Search: 4 steps"
    );
    // Along a free row the greedy try walks straight.
    let end = t.idx(5, 1);
    let jps = finder
        .jps_walk(t, start, end, |i| t.walkable(i), &mut path)
        .unwrap();
    assert_eq!(xy(&path[..jps.steps]), [(2, 1), (3, 1), (4, 1), (5, 1)]);
    assert!(
        GameConfig::original_defaults()
            .with_original_bugs()
            .compat_jps_paths
    );
    assert!(!GameConfig::original_defaults().compat_jps_paths);
}
