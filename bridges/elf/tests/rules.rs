//! Rules as data: a small position, a few orders, the expected state (docs/games.md §3.2-3.4).

use elf::actions::{self, RuleActor};
use elf::bots;
use elf::game::{Game, Order, Outcome, Rules};
use elf::geom::PointF;
use elf::mapgen::MapSpec;
use elf::units::{OrderKind, UnitId, UnitType};

fn game_with(spec: &MapSpec, rules: Rules) -> Game {
    let mut g = Game::new(spec.width, spec.height, rules);
    g.setup(spec);
    g
}

fn game(spec: &MapSpec) -> Game {
    game_with(spec, Rules::default())
}

fn id(g: &Game, player: u8, ty: UnitType) -> UnitId {
    g.units()
        .iter()
        .find(|u| u.player == player && u.ty == ty)
        .map(|u| u.id)
        .unwrap_or_else(|| panic!("no {ty:?} of player {player}"))
}

fn hp(g: &Game, u: UnitId) -> Option<i32> {
    g.unit(u).map(|u| u.hp)
}

fn run(g: &mut Game, ticks: i32) {
    for _ in 0..ticks {
        g.run_tick();
    }
}

/// The 20x20 position several action tests share: each player's base with its resource field
/// next to it, player 0 at the top left, player 1 at the bottom right.
fn two_camps(resource0: i32, resource1: i32) -> MapSpec {
    MapSpec::new(20, 20)
        .resources(resource0, resource1)
        .unit(0, UnitType::Base, 3.0, 3.0)
        .unit(0, UnitType::Resource, 6.0, 3.0)
        .unit(1, UnitType::Base, 16.0, 16.0)
        .unit(1, UnitType::Resource, 13.0, 16.0)
}

fn count(g: &Game, player: u8, ty: UnitType) -> usize {
    g.units()
        .iter()
        .filter(|u| u.player == player && u.ty == ty)
        .count()
}

/// A worker next to its resource field and base: harvest 5 after the 40-tick gather
/// cooldown, deliver 5 on reaching the base; one trip every 42 ticks here.
#[test]
fn gathering_yields_five_per_trip_after_forty_ticks() {
    // (A lone base would win at once: every position here has one for each player.)
    let spec = MapSpec::new(10, 10)
        .unit(0, UnitType::Base, 2.2, 2.0)
        .unit(0, UnitType::Resource, 3.8, 2.0)
        .unit(0, UnitType::Worker, 3.0, 2.0)
        .unit(1, UnitType::Base, 8.0, 8.0);
    let mut g = game(&spec);
    let (base, res, w) = (
        id(&g, 0, UnitType::Base),
        id(&g, 0, UnitType::Resource),
        id(&g, 0, UnitType::Worker),
    );
    g.issue(
        w,
        Order::Gather {
            base,
            resource: res,
        },
    );
    run(&mut g, 40); // ticks 0..=39: arrived at tick 0, still gathering
    assert_eq!(hp(&g, res), Some(1000));
    run(&mut g, 1); // tick 40: harvest
    assert_eq!(hp(&g, res), Some(995));
    assert_eq!(g.players[0].resource, 0);
    run(&mut g, 1); // tick 41: back at the base
    assert_eq!(g.players[0].resource, 5);
    run(&mut g, 41); // ticks 42..=82
    assert_eq!(g.players[0].resource, 5);
    run(&mut g, 1); // tick 83: second delivery
    assert_eq!(g.players[0].resource, 10);
    assert_eq!(hp(&g, res), Some(990));
}

/// A melee unit of player 0 ordered to attack a worker of player 1 one cell away.
fn melee_attacks_worker() -> (Game, UnitId, UnitId) {
    let spec = MapSpec::new(10, 10)
        .unit(0, UnitType::Melee, 2.0, 2.0)
        .unit(1, UnitType::Worker, 3.0, 2.0);
    let mut g = game(&spec);
    let (m, w) = (id(&g, 0, UnitType::Melee), id(&g, 1, UnitType::Worker));
    g.issue(m, Order::Attack(w));
    (g, m, w)
}

/// Melee: damage att - def, first blow when the 15-tick cooldown has passed, and an idle
/// victim that can attack hits back (worker att 2 - melee def 1 = 1).
#[test]
fn melee_damage_cooldown_and_counter_attack() {
    let (mut g, m, w) = melee_attacks_worker();
    run(&mut g, 15);
    assert_eq!(hp(&g, w), Some(50));
    run(&mut g, 1); // tick 15
    assert_eq!(hp(&g, w), Some(35));
    assert_eq!(g.unit(w).unwrap().damage_from, Some(m));
    assert_eq!(hp(&g, m), Some(100));
    run(&mut g, 1); // tick 16: the worker's counter-attack
    assert_eq!(hp(&g, m), Some(99));
    assert_eq!(g.unit(w).unwrap().order_kind(), Some(OrderKind::Attack));
    run(&mut g, 14); // ticks 17..=30: second blow at 30
    assert_eq!(hp(&g, w), Some(20));
    run(&mut g, 30); // ticks 31..=60: blows at 45 and 60 kill it
    assert_eq!(hp(&g, w), None);
    assert_eq!(g.players[1].units_lost, 1);
}

/// Damage never goes negative: a worker (att 2) does nothing to a base (def 2), and a melee
/// unit (att 15) does 14 to barracks (def 1).
#[test]
fn damage_is_attack_minus_defence_never_negative() {
    let spec = MapSpec::new(10, 10)
        .unit(0, UnitType::Worker, 2.0, 2.0)
        .unit(1, UnitType::Base, 3.0, 2.0)
        .unit(0, UnitType::Melee, 6.0, 6.0)
        .unit(1, UnitType::Barracks, 7.0, 6.0)
        .unit(0, UnitType::Base, 0.0, 9.0);
    let mut g = game(&spec);
    let (w, base) = (id(&g, 0, UnitType::Worker), id(&g, 1, UnitType::Base));
    let (m, bar) = (id(&g, 0, UnitType::Melee), id(&g, 1, UnitType::Barracks));
    g.issue(w, Order::Attack(base));
    g.issue(m, Order::Attack(bar));
    run(&mut g, 100);
    assert_eq!(hp(&g, base), Some(500));
    // Blows at ticks 15, 30, ..., 90: six of them.
    assert_eq!(hp(&g, bar), Some(200 - 6 * 14));
}

/// Range units fire bullets that fly 0.2 cells per tick and hit within 0.3 cells.
#[test]
fn ranged_attack_flies_as_a_bullet() {
    let spec = MapSpec::new(12, 6).unit(0, UnitType::Range, 2.0, 2.0).unit(
        1,
        UnitType::Barracks,
        6.0,
        2.0,
    );
    let mut g = game(&spec);
    let (r, b) = (id(&g, 0, UnitType::Range), id(&g, 1, UnitType::Barracks));
    g.issue(r, Order::Attack(b));
    run(&mut g, 10);
    assert!(g.bullets.is_empty());
    run(&mut g, 1); // tick 10: first shot (cooldown 10)
    assert_eq!(g.bullets.len(), 1);
    assert_eq!(g.bullets[0].p, PointF::new(2.0, 2.0));
    run(&mut g, 19); // ticks 11..=29: flying 4 cells at 0.2
    assert_eq!(hp(&g, b), Some(200));
    run(&mut g, 1); // tick 30: within 0.3, 10 - 1 = 9 damage
    assert_eq!(hp(&g, b), Some(191));
    // The range unit never moved: 4 <= range 5.
    assert_eq!(g.unit(r).unwrap().pos, PointF::new(2.0, 2.0));
}

/// ELF's integer-truncated range test (compatibility option) lets melee hit from 1.2 cells.
#[test]
fn int_range_check_is_a_compatibility_option() {
    let spec = MapSpec::new(10, 10)
        .unit(0, UnitType::Melee, 2.0, 2.0)
        .unit(1, UnitType::Barracks, 3.2, 2.0);
    for (compat, moved) in [(false, true), (true, false)] {
        let mut g = game_with(
            &spec,
            Rules {
                int_range_check: compat,
                ..Rules::default()
            },
        );
        let (m, b) = (id(&g, 0, UnitType::Melee), id(&g, 1, UnitType::Barracks));
        g.issue(m, Order::Attack(b));
        run(&mut g, 16);
        assert_eq!(g.unit(m).unwrap().pos != PointF::new(2.0, 2.0), moved);
        assert_eq!(hp(&g, b), Some(186));
    }
}

/// The base pays 50 when it starts a worker and the worker appears 50 ticks later next to it.
#[test]
fn building_a_worker_costs_50_and_takes_50_ticks() {
    let spec = MapSpec::new(10, 10)
        .resources(120, 0)
        .unit(0, UnitType::Base, 5.0, 5.0)
        .unit(1, UnitType::Base, 9.0, 9.0);
    let mut g = game(&spec);
    let base = id(&g, 0, UnitType::Base);
    g.issue(
        base,
        Order::Build {
            ty: UnitType::Worker,
            at: None,
        },
    );
    run(&mut g, 1);
    assert_eq!(g.players[0].resource, 70);
    run(&mut g, 49); // ticks 1..=49
    assert_eq!(count(&g, 0, UnitType::Worker), 0);
    run(&mut g, 1); // tick 50
    assert_eq!(count(&g, 0, UnitType::Worker), 1);
    let w = id(&g, 0, UnitType::Worker);
    assert_eq!(g.unit(w).unwrap().pos, PointF::new(4.0, 5.0));
    assert!(g.unit(base).unwrap().is_idle());
}

/// A worker walks to the site, pays 200 on arrival and the barracks stands 40 ticks later.
#[test]
fn building_barracks_pays_on_arrival_and_takes_forty_ticks() {
    let spec = MapSpec::new(10, 10)
        .resources(250, 0)
        .unit(0, UnitType::Worker, 1.95, 2.0);
    let mut g = game(&spec);
    let w = id(&g, 0, UnitType::Worker);
    g.issue(
        w,
        Order::Build {
            ty: UnitType::Barracks,
            at: Some(PointF::new(4.0, 2.0)),
        },
    );
    run(&mut g, 11); // ticks 0..=10: walking, 1.05 left
    assert_eq!(g.players[0].resource, 250);
    run(&mut g, 1); // tick 11: arrived (0.95), pays
    assert_eq!(g.players[0].resource, 50);
    run(&mut g, 39); // ticks 12..=50
    assert_eq!(count(&g, 0, UnitType::Barracks), 0);
    run(&mut g, 1); // tick 51
    assert_eq!(count(&g, 0, UnitType::Barracks), 1);
    assert_eq!(
        g.unit(id(&g, 0, UnitType::Barracks)).unwrap().pos,
        PointF::new(4.0, 2.0)
    );
}

/// Without the money the build is cancelled and nothing is paid.
#[test]
fn an_unaffordable_build_is_cancelled() {
    let spec = MapSpec::new(10, 10)
        .resources(30, 0)
        .unit(0, UnitType::Base, 5.0, 5.0)
        .unit(1, UnitType::Base, 9.0, 9.0);
    let mut g = game(&spec);
    let base = id(&g, 0, UnitType::Base);
    g.issue(
        base,
        Order::Build {
            ty: UnitType::Worker,
            at: None,
        },
    );
    run(&mut g, 80);
    assert_eq!(g.players[0].resource, 30);
    assert_eq!(count(&g, 0, UnitType::Worker), 0);
    assert!(g.unit(base).unwrap().is_idle());
}

/// Each unit sees the L1 diamond of its vision radius; cells out of sight remember.
#[test]
fn fog_of_war_is_an_l1_diamond_with_memory() {
    let spec = MapSpec::new(12, 12)
        .unit(0, UnitType::Worker, 2.0, 2.0)
        .unit(1, UnitType::Melee, 2.0, 5.0) // L1 distance 3: seen
        .unit(1, UnitType::Range, 3.0, 5.0); // L1 distance 4: not seen
    let mut g = game(&spec);
    let w = id(&g, 0, UnitType::Worker);
    let (m, r) = (id(&g, 1, UnitType::Melee), id(&g, 1, UnitType::Range));
    assert!(g.sees(0, g.unit(m).unwrap()));
    assert!(!g.sees(0, g.unit(r).unwrap()));
    // Player 1 sees the worker from both (melee vision 3, range vision 5).
    assert!(g.sees(1, g.unit(w).unwrap()));
    // Walk away: the melee's cell leaves the sight but is remembered.
    g.issue(w, Order::Move(PointF::new(2.0, 0.0)));
    run(&mut g, 25);
    assert!(!g.sees(0, g.unit(m).unwrap()));
    let loc = g.map.loc(elf::geom::Coord::new(2, 5));
    let seen: Vec<_> = g.players[0]
        .fog
        .remembered(loc)
        .iter()
        .map(|s| s.ty)
        .collect();
    assert_eq!(seen, vec![UnitType::Melee]);
}

/// Under `know_all = false` (no cheating), an attack on a target that leaves the fog drops.
#[test]
fn attacks_into_the_fog_drop_for_normal_players() {
    let spec = MapSpec::new(20, 6)
        .unit(0, UnitType::Worker, 2.0, 2.0)
        .unit(0, UnitType::Base, 0.0, 5.0)
        .unit(1, UnitType::Base, 15.0, 2.0);
    for (know_all, keeps) in [(true, true), (false, false)] {
        let mut g = game_with(
            &spec,
            Rules {
                know_all,
                ..Rules::default()
            },
        );
        let (w, b) = (id(&g, 0, UnitType::Worker), id(&g, 1, UnitType::Base));
        g.issue(w, Order::Attack(b));
        run(&mut g, 2);
        assert_eq!(g.unit(w).unwrap().order.is_some(), keeps);
    }
}

/// The game is won by the last player with a base.
#[test]
fn the_last_player_with_a_base_wins() {
    let mut spec =
        MapSpec::new(10, 10)
            .unit(0, UnitType::Base, 1.0, 1.0)
            .unit(0, UnitType::Melee, 5.0, 5.0);
    spec.units
        .push((1, UnitType::Base, PointF::new(6.0, 5.0), Some(20)));
    let mut g = game(&spec);
    let (m, b) = (id(&g, 0, UnitType::Melee), id(&g, 1, UnitType::Base));
    g.issue(m, Order::Attack(b));
    run(&mut g, 16); // blow at 15: 13 damage
    assert_eq!(hp(&g, b), Some(7));
    assert_eq!(g.outcome, Outcome::Running);
    run(&mut g, 15); // blow at 30 destroys it
    assert_eq!(g.outcome, Outcome::Won(0));
    assert_eq!(g.tick, 31);
}

/// Nobody wins by the tick limit: the game is cut (a draw) after the tick numbered
/// `max_tick`, as ELF's `RTSState::PostAct` ends it (`t >= _max_tick`): ticks 0..=max_tick.
#[test]
fn the_tick_limit_cuts_the_game() {
    let spec =
        MapSpec::new(10, 10)
            .unit(0, UnitType::Base, 1.0, 1.0)
            .unit(1, UnitType::Base, 8.0, 8.0);
    let mut g = game_with(
        &spec,
        Rules {
            max_tick: 100,
            ..Rules::default()
        },
    );
    run(&mut g, 100); // ticks 0..=99
    assert_eq!(g.outcome, Outcome::Running);
    run(&mut g, 1); // tick 100
    assert_eq!(g.outcome, Outcome::Timeout);
    run(&mut g, 10);
    assert_eq!(g.tick, 101);
}

/// The 30 000-tick default is ELF's.
#[test]
fn the_default_tick_limit_is_thirty_thousand() {
    assert_eq!(Rules::default().max_tick, 30_000);
}

/// Every decision sends idle workers to gather; BUILD_WORKER makes the idle base build.
#[test]
fn every_decision_sends_idle_workers_to_gather() {
    let spec = two_camps(400, 200).unit(0, UnitType::Worker, 4.0, 5.0);
    let mut g = game(&spec);
    let mut actor = RuleActor::default();
    bots::act(&mut g, &mut actor, 0, true, &actions::single(actions::IDLE));
    run(&mut g, 1);
    let w = id(&g, 0, UnitType::Worker);
    assert_eq!(g.unit(w).unwrap().order_kind(), Some(OrderKind::Gather));
    assert!(g.unit(id(&g, 0, UnitType::Base)).unwrap().is_idle());
    bots::act(
        &mut g,
        &mut actor,
        0,
        true,
        &actions::single(actions::BUILD_WORKER),
    );
    run(&mut g, 1);
    assert_eq!(g.players[0].resource, 350);
    assert_eq!(
        g.unit(id(&g, 0, UnitType::Base)).unwrap().order_kind(),
        Some(OrderKind::Build)
    );
    // BUILD_BARRACKS takes the first gathering worker.
    bots::act(
        &mut g,
        &mut actor,
        0,
        true,
        &actions::single(actions::BUILD_BARRACKS),
    );
    run(&mut g, 1);
    let o = g.unit(w).unwrap().order.unwrap();
    assert_eq!(
        (o.kind, o.build),
        (OrderKind::Build, Some(UnitType::Barracks))
    );
}

/// ATTACK sends idle troops at the enemy base (known even in the fog: ELF's cheat);
/// DEFEND pre-emptively turns every unit, workers too, on an enemy at the base.
#[test]
fn attack_and_defend_orders() {
    let spec = two_camps(0, 0)
        .unit(0, UnitType::Melee, 5.0, 6.0)
        .unit(0, UnitType::Worker, 3.0, 5.0)
        .unit(1, UnitType::Worker, 4.0, 3.0);
    let mut g = game(&spec);
    let mut actor = RuleActor::default();
    let m = id(&g, 0, UnitType::Melee);
    let enemy_base = id(&g, 1, UnitType::Base);
    let intruder = id(&g, 1, UnitType::Worker);
    bots::act(
        &mut g,
        &mut actor,
        0,
        true,
        &actions::single(actions::ATTACK),
    );
    run(&mut g, 1);
    assert_eq!(g.unit(m).unwrap().order.unwrap().target, Some(enemy_base));
    bots::act(
        &mut g,
        &mut actor,
        0,
        true,
        &actions::single(actions::DEFEND),
    );
    run(&mut g, 1);
    // The melee unit already attacks: DEFEND only re-targets units doing something else;
    // the gathering worker is pulled off to fight the intruder at the base.
    assert_eq!(g.unit(m).unwrap().order.unwrap().target, Some(enemy_base));
    let w = id(&g, 0, UnitType::Worker);
    assert_eq!(g.unit(w).unwrap().order.unwrap().target, Some(intruder));
    let mut mask = [0u8; actions::NUM_ACTIONS];
    actor.gather_info(&g, 0, true);
    actor.effective_mask(&g, &mut mask);
    assert_eq!(mask[actions::IDLE], 1);
    assert_eq!(mask[actions::BUILD_WORKER], 0); // no money
    assert_eq!(mask[actions::ATTACK_IN_RANGE], 0); // no idle troop
}

/// Generation: same seed, same start; bases near opposite corners; both flips occur.
#[test]
fn generated_maps_are_seeded_and_flipped() {
    let mut a = Game::new(20, 20, Rules::default());
    let mut b = Game::new(20, 20, Rules::default());
    let mut corners = std::collections::BTreeSet::new();
    for seed in 0..64 {
        a.generate(&mut bot_host_sdk::Rng::seed(seed), true);
        b.generate(&mut bot_host_sdk::Rng::seed(seed), true);
        assert_eq!(a.units(), b.units());
        let b0 = a.unit(id(&a, 0, UnitType::Base)).unwrap().pos;
        let b1 = a.unit(id(&a, 1, UnitType::Base)).unwrap().pos;
        assert!((b0.x - b1.x).abs() >= 6.0 && (b0.y - b1.y).abs() >= 6.0);
        corners.insert(((b0.x < 10.0) as u8, (b0.y < 10.0) as u8));
        assert_eq!(a.players[0].resource, 200);
        for p in 0..2u8 {
            let r = a.unit(id(&a, p, UnitType::Resource)).unwrap().pos;
            let base = if p == 0 { b0 } else { b1 };
            assert!((r.x - base.x).abs() <= 4.0 && (r.y - base.y).abs() <= 4.0);
        }
    }
    assert_eq!(corners.len(), 4, "all four flips appear: {corners:?}");
    a.generate(&mut bot_host_sdk::Rng::seed(3), false);
    assert_eq!(
        a.units().len(),
        4,
        "without starting units: bases and resources only"
    );
}

/// The barracks site (`FindEmptyPlaceNearby`) is searched from the side of the map centre on
/// each axis, whichever player owns the base: a base in the bottom-right corner builds up and
/// left of itself, one in the top-left corner down and right, and a taken spot moves the
/// search one step along the inner (y) axis.
#[test]
fn barracks_site_faces_the_map_centre_for_either_player() {
    let spec = MapSpec::new(20, 20)
        .unit(0, UnitType::Base, 16.0, 16.0)
        .unit(1, UnitType::Base, 3.0, 3.0)
        .unit(1, UnitType::Base, 3.0, 15.0)
        .unit(0, UnitType::Worker, 13.0, 13.0);
    let g = game(&spec);
    let at = |x, y| actions::find_empty_place_nearby(&g, PointF::new(x, y));
    // (13, 13) is taken by the worker: the next point keeps x = 13 and steps y toward 19.
    assert_eq!(at(16.0, 16.0), Some(PointF::new(13.0, 14.0)));
    assert_eq!(at(3.0, 3.0), Some(PointF::new(6.0, 6.0)));
    // Left of the centre in x, below it in y: x + 3 first, y - 3 first.
    assert_eq!(at(3.0, 15.0), Some(PointF::new(6.0, 12.0)));
}

/// ELF's planner learns its heuristic: after a search around a wall, every expanded cell
/// carries a value per target, and the same query (after the 10-tick cache) gives the same
/// first waypoint again.
#[test]
fn path_planning_learns_its_heuristic() {
    use elf::geom::Coord;
    use elf::map::GameMap;
    use elf::pathing::{self, PathCache, PathScratch};
    let mut m = GameMap::new(10, 10);
    for y in 0..8 {
        m.set_wall(Coord::new(5, y), true);
    }
    let mut cache = PathCache::default();
    let mut sc = PathScratch::default();
    let (s, t) = (PointF::new(2.0, 2.0), PointF::new(8.0, 2.0));
    assert_eq!(cache.learned(), 0);
    let first = pathing::plan(&m, &mut cache, &mut sc, 0, 1, s, t);
    assert!(first.0, "a path around the wall exists");
    let wp = first.1.expect("the wall blocks the straight line");
    assert!(
        wp.y >= 8 || wp.x <= 5,
        "the waypoint leads around the wall: {wp:?}"
    );
    let learned = cache.learned();
    assert!(learned > 10, "{learned} cells learned");
    assert_eq!(pathing::plan(&m, &mut cache, &mut sc, 20, 1, s, t), first);
    cache.clear();
    assert_eq!(cache.learned(), 0);
}

/// ELF's command queue runs the earliest `_tick` first (`engine/cmd.h:CmdBase::operator<`): a
/// counter-attack issued by a hit at tick 15 still carries tick 15, so at tick 16 it runs (and
/// strikes) before an order given at tick 16, which then replaces it. Decisions of tick 16 see
/// the worker idle and win over its counter-attack.
#[test]
fn a_counter_attack_runs_before_the_next_ticks_orders() {
    let (mut g, m, w) = melee_attacks_worker();
    run(&mut g, 16); // ticks 0..=15: the blow lands at 15, the worker hits back from 16
    assert_eq!(hp(&g, w), Some(35));
    assert!(g.unit(w).unwrap().is_idle());
    g.issue(w, Order::Move(PointF::new(3.0, 6.0))); // a decision at tick 16
    run(&mut g, 1); // tick 16
    assert_eq!(hp(&g, m), Some(99), "the counter-attack ran first");
    assert_eq!(g.unit(w).unwrap().order_kind(), Some(OrderKind::Move));
    run(&mut g, 20);
    assert_eq!(hp(&g, m), Some(99), "and was replaced by the move");
    assert!(g.unit(w).unwrap().pos.y > 3.5);
}

/// Resource fields give no sight (`engine/player.cc:ComputeFOW` skips RESOURCE units): an enemy
/// on the cell of an unwatched own resource field stays hidden.
#[test]
fn resource_fields_give_no_sight() {
    let spec = MapSpec::new(20, 20)
        .unit(0, UnitType::Resource, 1.6, 1.6)
        .unit(1, UnitType::Worker, 2.4, 2.4) // same cell (2, 2)
        .unit(0, UnitType::Base, 17.0, 17.0)
        .unit(1, UnitType::Base, 17.0, 2.0);
    let g = game(&spec);
    let enemy = g.unit(id(&g, 1, UnitType::Worker)).unwrap();
    assert!(!g.sees(0, enemy));
    assert!(!g.players[0].fog.visible[g.map.loc(elf::geom::Coord::new(2, 2))]);
    // Its own base's sight still works.
    assert!(g.players[0].fog.visible[g.map.loc(elf::geom::Coord::new(17, 13))]);
}

/// DEFEND re-targets every own unit, buildings too (`mc_rule_actor.cc:ActByState` calls
/// `batch_store_cmds(all_my_troops, ...)` last, over what BUILD_WORKER stored for the base), and
/// the attack is then dropped for a unit that cannot attack (`AI::actual_send_cmds` keeps only
/// allowed commands). So while an enemy stands at its base, AI_SIMPLE's base builds nothing,
/// though it can pay: the way most of its losses to `random`'s starting troops go.
#[test]
fn defend_takes_the_bases_build_order_away() {
    let calm = two_camps(200, 0).unit(0, UnitType::Worker, 3.0, 5.0);
    // dist² 2.5 of the base: "at the base".
    let spec = calm.clone().unit(1, UnitType::Range, 4.5, 3.5);
    let mut g = game(&spec);
    let mut actor = RuleActor::default();
    let (base, worker) = (id(&g, 0, UnitType::Base), id(&g, 0, UnitType::Worker));
    let intruder = id(&g, 1, UnitType::Range);
    actor.gather_info(&g, 0, true);
    let state = bots::simple_state(&actor.pre);
    assert!(state[actions::BUILD_WORKER] && state[actions::DEFEND]);
    bots::act(&mut g, &mut actor, 0, true, &state);
    run(&mut g, 1);
    assert!(g.unit(base).unwrap().is_idle(), "the build was replaced");
    assert_eq!(g.players[0].resource, 200, "and nothing was paid");
    assert_eq!(
        g.unit(worker).unwrap().order.unwrap().target,
        Some(intruder)
    );
    // Without the intruder the same decision builds the worker.
    let mut g = game(&calm);
    actor.gather_info(&g, 0, true);
    let state = bots::simple_state(&actor.pre);
    assert!(!state[actions::DEFEND]);
    bots::act(&mut g, &mut actor, 0, true, &state);
    run(&mut g, 1);
    assert_eq!(
        g.unit(id(&g, 0, UnitType::Base)).unwrap().order_kind(),
        Some(OrderKind::Build)
    );
    assert_eq!(g.players[0].resource, 150);
}

/// With ELF's curriculum on, `simple` plays the host seat up to the drawn tick: the host's
/// workers gather and its base builds before the learner's first decision.
#[test]
fn the_backup_plays_the_host_seat_until_the_drawn_tick() {
    use elf::bots::BotKind;
    use elf::matchup::{Backup, Match, MatchConfig};
    let mut m = Match::new(MatchConfig {
        backup: Some(Backup {
            bot: BotKind::Simple,
            latest_start: 1000.0,
            decay: 1.0,
        }),
        ..MatchConfig::default()
    });
    m.reset(1);
    assert_eq!((m.backup_until, m.game.tick), (0, 0));
    let mut seed = 2;
    loop {
        m.reset(seed);
        if m.backup_until >= 300 {
            break;
        }
        seed += 1;
    }
    assert_eq!(m.game.tick, m.backup_until);
    let gathering = m
        .game
        .units()
        .iter()
        .filter(|u| u.player == 0 && u.order_kind() == Some(OrderKind::Gather))
        .count();
    assert!(
        gathering > 0,
        "the backup sent the host's workers to gather"
    );
    // AI_SIMPLE builds workers up to 3; ELF starts a player with at most 3.
    assert_eq!(
        count(&m.game, 0, UnitType::Worker),
        3,
        "and built its workers"
    );
}
