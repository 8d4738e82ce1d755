//! Engine rules as data (docs/games.md §1.1, §1.2, §1.4), economy: harvest and return, depletion,
//! building placement and cost, food, training, score. A small map, actions and ticks, and the
//! expected state afterwards.

mod common;

use common::*;
use deeprts::engine::{Action, GameEvent, TileKind, UnitKind, UnitState};

#[test]
fn harvest_gathers_every_half_tick_modifier_and_delivers_ten_to_the_hall() {
    let (mut g, _, p) = with_hall(true);
    let gold0 = g.player(0).gold;
    assert!(g.do_action(0, Action::Harvest));
    // The original's timer: one tick to see the gold is next to it, then a unit every
    // 0.5·tm + 1 = 6 ticks; the full load is noticed after one more wait, delivered the tick
    // after.
    ticks(&mut g, 1);
    ticks(&mut g, 6);
    assert_eq!(g.unit(p).carry[0], 1, "one gold per 5 + 1 ticks");
    ticks(&mut g, 54);
    assert_eq!(g.unit(p).carry[0], 10, "full after 10 × 6 ticks");
    ticks(&mut g, 8);
    assert_eq!(g.unit(p).carry, [0; 3], "delivered next to the hall");
    assert_eq!(g.player(0).gold, gold0 + 10);
    assert_eq!(g.player(0).stats.gathered[0], 10);
    assert_eq!(g.terrain().resources[g.terrain().idx(4, 4) as usize], 990);
    assert_eq!(
        g.unit(p).state,
        UnitState::Harvesting,
        "harvest_forever goes back to work"
    );
    ticks(&mut g, 69);
    assert_eq!(g.player(0).gold, gold0 + 20);

    let (mut g, _, p) = with_hall(false);
    g.do_action(0, Action::Harvest);
    ticks(&mut g, 69);
    assert_eq!(
        g.unit(p).state,
        UnitState::Idle,
        "without harvest_forever the worker stops"
    );
    assert_eq!(g.player(0).stats.gathered[0], 10);
}

#[test]
fn a_full_worker_walks_home_delivers_and_walks_back() {
    // Gold at (6, 4) is two tiles from the hall's delivery ring.
    let rows = [
        "#########",
        "#.......#",
        "#.P.....#",
        "#.......#",
        "#.....#G#",
        "#########",
    ];
    let mut g = game(&rows, 1, |c| c.instant_town_hall = true);
    ticks(&mut g, 1);
    let p = first(&g, 0, UnitKind::Peasant);
    select(&mut g, 0, p);
    for a in [
        Action::MoveRight,
        Action::MoveRight,
        Action::MoveDown,
        Action::MoveDown,
    ] {
        g.do_action(0, a);
        ticks(&mut g, 11);
    }
    assert_eq!(at(&g, p), (6, 3));
    let gold0 = g.player(0).gold;
    assert!(
        g.do_action(0, Action::Harvest),
        "the gold at (7, 4) is a neighbour"
    );
    // Full after 1 + 10 × 6 = 61 ticks (as in the test above); the full load is noticed
    // after one more harvest wait (6 ticks) and the walk home starts the tick after.
    ticks(&mut g, 61);
    assert_eq!(g.unit(p).carry[0], 10);
    ticks(&mut g, 6);
    assert_eq!(g.unit(p).state, UnitState::Harvesting, "still at the gold");
    ticks(&mut g, 1);
    assert_eq!(
        g.unit(p).state,
        UnitState::Walking,
        "carrying 10, walking home"
    );
    let (mut delivered, mut back) = (None, None);
    for _ in 0..100 {
        g.update();
        let hall = g.unit(first(&g, 0, UnitKind::TownHall));
        if delivered.is_none() && g.player(0).gold == gold0 + 10 {
            assert!(
                g.unit(p).distance_to_unit(hall) <= 1,
                "delivered next to the hall"
            );
            assert!(at(&g, p) != (6, 3), "after walking away from the gold");
            delivered = Some(g.ticks());
        }
        if let Some(t) = back
            && g.ticks() == t + 1
        {
            // The walk back ends the tick after its last step, and the harvest resumes.
            assert_eq!(g.unit(p).state, UnitState::Harvesting, "back to work");
        }
        if delivered.is_some() && back.is_none() && at(&g, p) == (6, 3) {
            assert_eq!(g.unit(p).carry, [0; 3]);
            back = Some(g.ticks());
        }
    }
    let (delivered, back) = (delivered.expect("delivered"), back.expect("came back"));
    assert!(back > delivered);
}

#[test]
fn a_depleted_tile_turns_into_grass_and_the_worker_moves_on() {
    let (mut g, _, p) = with_hall(true);
    g.set_resources(4, 4, 3);
    g.do_action(0, Action::Harvest);
    // One tick to start, then 3 × (ceil(tm/2) + 1) = 18: the tile turns on the 19th.
    ticks(&mut g, 18);
    assert_eq!(
        g.terrain().kind[g.terrain().idx(4, 4) as usize],
        TileKind::Gold
    );
    ticks(&mut g, 1);
    let t = g.terrain();
    let i = t.idx(4, 4) as usize;
    assert_eq!(t.kind[i], TileKind::Grass);
    // The one-hot kind planes (the observation's first planes) turned with it.
    let plane = |k: TileKind| t.kind_planes()[(k.code() as usize - 1) * t.len() + i];
    assert_eq!((plane(TileKind::Gold), plane(TileKind::Grass)), (0.0, 1.0));
    assert_eq!(g.unit(p).carry[0], 3);
    assert_eq!(
        g.unit(p).state,
        UnitState::Idle,
        "no other resource on the map: idle in the same tick"
    );
}

#[test]
fn buildings_need_a_free_footprint_and_are_paid_at_order_time() {
    // Next to the wall a 3x3 does not fit; one tile further in it does.
    let rows = ["#######", "#P....#", "#.....#", "#.....#", "#######"];
    let mut g = game(&rows, 1, |c| c.instant_building = false);
    let p = first(&g, 0, UnitKind::Peasant);
    assert!(
        !g.is_legal(0, Action::Build0),
        "Town Hall footprint hits the wall"
    );
    g.do_action(0, Action::MoveDownRight);
    ticks(&mut g, 2);
    assert_eq!(
        at(&g, p),
        (2, 2),
        "off the spawn tile in one tick, idle the next"
    );
    assert!(
        !g.is_legal(0, Action::Build0),
        "the spawn tile (1, 1) is not walkable"
    );
    g.do_action(0, Action::MoveRight);
    ticks(&mut g, 11);
    assert_eq!(at(&g, p), (3, 2));
    assert!(
        !g.is_legal(0, Action::Build0),
        "`Unit::build` needs an idle unit; the walk ends the tick after its step"
    );
    ticks(&mut g, 1);
    let (gold, lumber) = (g.player(0).gold, g.player(0).lumber);
    assert!(g.do_action(0, Action::Build0));
    assert_eq!(
        (g.player(0).gold, g.player(0).lumber),
        (gold - 500, lumber - 250)
    );
    let hall = first(&g, 0, UnitKind::TownHall);
    assert_eq!(at(&g, hall), (2, 1), "top-left = builder tile - floor(3/2)");
    assert_eq!(
        g.player(0).selected,
        deeprts::engine::NONE,
        "the builder went inside and lost the selection; the original selects no new unit"
    );
    assert!(!g.unit(p).placed, "the builder is inside");
    assert_eq!(g.unit(p).state, UnitState::Building);
    assert_eq!(g.unit(hall).state, UnitState::Spawning);
    let food = g.player(0).food;
    // `Spawning::update`: the timer counts to 60 × tm = 600 and the structure is done on the
    // tick after (601).
    ticks(&mut g, 600);
    assert_eq!(
        g.unit(hall).state,
        UnitState::Spawning,
        "60 × tm = 600 ticks, done on the next"
    );
    g.clear_events();
    ticks(&mut g, 1);
    assert_eq!(g.unit(hall).state, UnitState::Idle);
    assert!(g.events().as_slice().iter().any(|e| matches!(
        e,
        GameEvent::BuildingDone {
            kind: UnitKind::TownHall,
            ..
        }
    )));
    assert_eq!(
        g.player(0).food,
        food + 1,
        "a Town Hall supplies 1 food once complete"
    );
    assert!(g.unit(p).placed, "the builder came out");
    let (x, y) = at(&g, p);
    assert!(!(2..=4).contains(&x) || !(1..=3).contains(&y));
    // Too poor for a second one.
    g.player_mut(0).gold = 499;
    select(&mut g, 0, p);
    assert!(!g.is_legal(0, Action::Build0));
}

#[test]
fn food_limits_training_and_farms_raise_it() {
    let rows = [
        "#########",
        "#.......#",
        "#.P.....#",
        "#.......#",
        "#.......#",
        "#########",
    ];
    let mut g = game(&rows, 1, |c| {
        c.instant_town_hall = true;
        c.start_gold = 5000;
        c.start_lumber = 5000;
    });
    ticks(&mut g, 1);
    let hall = first(&g, 0, UnitKind::TownHall);
    assert_eq!(
        (g.player(0).food_used, g.player(0).food),
        (1, 2),
        "start 1 + hall 1"
    );
    select(&mut g, 0, hall);
    assert!(g.do_action(0, Action::Build0), "train a peasant: food 2/2");
    ticks(&mut g, 2);
    select(&mut g, 0, hall);
    assert!(!g.is_legal(0, Action::Build0), "food is full");
    // A farm (1x1, on the builder's own tile) supplies 4.
    let p = first(&g, 0, UnitKind::Peasant);
    select(&mut g, 0, p);
    assert!(g.do_action(0, Action::Build1), "Farm is build index 1");
    ticks(&mut g, 2);
    assert_eq!(g.player(0).food, 6);
    select(&mut g, 0, hall);
    assert!(g.is_legal(0, Action::Build0));
    // The food limit only switches the check on; it does not cap the supply (`Unit::build`).
    let mut capped = game(&rows, 1, |c| {
        c.instant_town_hall = true;
        c.start_gold = 5000;
        c.start_lumber = 5000;
        c.food_limit = 1;
    });
    ticks(&mut capped, 1);
    let hall = first(&capped, 0, UnitKind::TownHall);
    select(&mut capped, 0, hall);
    assert!(
        capped.is_legal(0, Action::Build0),
        "food 2 (start 1, hall 1) has room for a second peasant under limit 1"
    );
    // Food limit 0 switches the check off.
    let mut free = game(&rows, 1, |c| {
        c.instant_town_hall = true;
        c.start_gold = 5000;
        c.food_limit = 0;
    });
    ticks(&mut free, 1);
    let hall = first(&free, 0, UnitKind::TownHall);
    select(&mut free, 0, hall);
    for _ in 0..3 {
        assert!(free.do_action(0, Action::Build0));
        ticks(&mut free, 2);
        select(&mut free, 0, hall);
    }
    assert_eq!(free.player(0).count(UnitKind::Peasant), 4);
}

#[test]
fn the_score_follows_the_formula() {
    let (mut g, _, _) = with_hall(true);
    g.do_action(0, Action::Harvest);
    ticks(&mut g, 61);
    let p = g.player(0);
    // 0.5·(2·10 gold) + 2·1 created (the free hall) + 2 alive + 0 damage.
    assert_eq!(p.stats.gathered, [10, 0, 0]);
    assert_eq!(p.stats.units_created, 1);
    assert_eq!(p.score(), 10.0 + 2.0 + 2.0);
}

#[test]
fn training_spawns_next_to_the_building_and_the_selection_stays() {
    let mut g = game(&OPEN, 1, |c| {
        c.instant_town_hall = true;
        c.instant_building = false;
    });
    ticks(&mut g, 601);
    let hall = first(&g, 0, UnitKind::TownHall);
    assert_eq!(g.unit(hall).state, UnitState::Idle);
    select(&mut g, 0, hall);
    let gold = g.player(0).gold;
    assert!(g.do_action(0, Action::Build0));
    assert_eq!(g.player(0).gold, gold - 400);
    let new = *g.player(0).units.last().unwrap();
    assert_eq!(
        g.player(0).selected,
        hall,
        "the original selects no new unit"
    );
    assert_eq!(g.unit(new).state, UnitState::Spawning);
    assert_eq!(g.unit(hall).state, UnitState::Building);
    // `Spawning::update` counts to the duration and places the unit on the tick after.
    ticks(&mut g, 450);
    assert!(!g.unit(new).placed, "45 × tm = 450 ticks");
    assert_eq!(
        g.unit(hall).state,
        UnitState::Idle,
        "the hall is free again"
    );
    ticks(&mut g, 1);
    assert!(g.unit(new).placed, "placed on tick 451");
    let hall_u = g.unit(hall);
    assert_eq!(g.unit(new).distance_to_unit(hall_u), 1, "next to the hall");
}

#[test]
fn the_instant_town_hall_is_free_and_the_originals_payment_is_a_compat_switch() {
    // `Player::spawnPlayer` builds it with `Unit::build(0, ignoreCost = true)`, which skips
    // the affordability check but still removes 500 gold and 250 lumber.
    for (paid, want) in [(false, (1500, 750)), (true, (1000, 500))] {
        let g = game(&OPEN, 1, |c| {
            c.instant_town_hall = true;
            c.compat_instant_town_hall_paid = paid;
        });
        assert_eq!(g.player(0).count(UnitKind::TownHall), 1);
        assert_eq!(
            (g.player(0).gold, g.player(0).lumber),
            want,
            "paid = {paid}"
        );
    }
}
