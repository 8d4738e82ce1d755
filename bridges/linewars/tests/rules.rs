//! Rules as data: a small map, a few orders, the expected state (docs/games.md 2.1 and 2.2).

use linewars::bots::Expert;
use linewars::engine::{
    ActionResult, ActionSet, Command, Compat, EventKind, Game, GameConfig, MapSize, Outcome,
    RuleSet, Rules,
};

fn game_with(rules: Rules, w: i64, h: i64, seed: u64) -> Game {
    let mut cfg = GameConfig::new(rules);
    cfg.map = MapSize::new(w, h).unwrap();
    cfg.event_capacity = 1024;
    let mut g = Game::new(cfg);
    g.reset(seed);
    g
}

fn game(w: i64, h: i64) -> Game {
    game_with(Rules::new(RuleSet::Paper2017), w, h, 1)
}

fn compat(c: impl Fn(&mut Compat)) -> Rules {
    let mut r = Rules::new(RuleSet::Paper2017);
    c(&mut r.compat);
    r
}

fn run_until(g: &mut Game, tick: u32) {
    while g.ticks() < tick && !g.is_over() {
        g.tick();
    }
}

#[test]
fn reset_leaves_the_game_at_the_first_decision_after_tick_10() {
    let g = game(30, 11);
    assert_eq!(g.ticks(), 10);
    let p = g.player(0);
    assert_eq!((p.health, p.gold, p.income), (50, 100, 20));
    assert_eq!((p.cursor_x, p.cursor_y), (0, 0));
    assert_eq!(g.player(1).cursor_x, 29);
    let h = game_with(Rules::new(RuleSet::Head), 30, 11, 1);
    assert_eq!(h.ticks(), 0);
    assert_eq!((h.player(0).gold, h.player(0).cursor_y), (50, 5));
}

#[test]
fn income_is_paid_every_100_ticks_and_grows_with_units_sent() {
    let mut g = game(30, 11);
    run_until(&mut g, 99);
    assert_eq!(g.player(0).gold, 100);
    run_until(&mut g, 100);
    assert_eq!((g.player(0).gold, g.player(1).gold), (120, 120));
    assert_eq!(g.apply(0, Command::BuyUnit(1)), ActionResult::Done); // footman, 20 gold
    assert_eq!((g.player(0).gold, g.player(0).income), (100, 24));
    run_until(&mut g, 200);
    assert_eq!((g.player(0).gold, g.player(1).gold), (124, 140));
}

#[test]
fn a_unit_marches_one_column_per_10_ticks_and_costs_a_life_at_the_goal() {
    let mut g = game(8, 3);
    assert_eq!(g.apply(0, Command::BuyUnit(0)), ActionResult::Done);
    assert_eq!(g.player(0).units[0].x, 0);
    run_until(&mut g, 19);
    assert_eq!(g.player(0).units[0].x, 0);
    run_until(&mut g, 20);
    assert_eq!(g.player(0).units[0].x, 1);
    run_until(&mut g, 79);
    assert_eq!((g.player(0).units[0].x, g.player(1).health), (6, 50));
    g.events.clear();
    run_until(&mut g, 80);
    assert_eq!(g.player(1).health, 49);
    assert!(g.player(0).units[0].despawn);
    let lost = g
        .events
        .events()
        .iter()
        .find(|e| e.kind == EventKind::LifeLost)
        .unwrap();
    assert_eq!((lost.player, lost.x, lost.value), (1, 7, 1.0));
    run_until(&mut g, 81);
    assert!(g.player(0).units.is_empty());
    // Armored grunts (speed 1.2) step every 9 ticks.
    let mut g = game(8, 3);
    assert!(g.spawn_unit_at(1, 3, 7, 0));
    run_until(&mut g, 18);
    assert_eq!(g.player(1).units[0].x, 7);
    run_until(&mut g, 19);
    assert_eq!(g.player(1).units[0].x, 6);
}

/// Damage of one shot of tower `tower` on a fresh unit of type `unit` standing under it.
fn one_shot(rules: Rules, tower: usize, unit: usize, seed: u64) -> i32 {
    let mut g = game_with(rules, 10, 3, seed);
    g.player_mut(1).gold = 1000;
    assert!(g.build_tower(1, tower, 5, 1));
    assert!(g.spawn_unit_at(0, unit, 5, 1));
    let full = g.player(0).units[0].hp;
    let reload = g.rules().towers[tower].reload_period as u32;
    run_until(&mut g, 10 + reload);
    full - g.player(0).units[0].hp
}

fn damages(rules: &Rules, tower: usize, unit: usize) -> Vec<i32> {
    let mut seen: Vec<i32> = (0..60)
        .map(|s| one_shot(rules.clone(), tower, unit, s))
        .collect();
    seen.sort();
    seen.dedup();
    seen
}

#[test]
fn armor_reduces_damage_unless_compat_armor_bug() {
    let fixed = Rules::new(RuleSet::Paper2017);
    let bug = compat(|c| c.armor_bug = true);
    // Basic tower 2-4, pen 2 against a footman (armor 4).
    assert_eq!(damages(&fixed, 0, 1), [0, 1, 2]);
    assert_eq!(damages(&bug, 0, 1), [2, 3, 4]);
    // ... against an armored grunt (armor 6): no damage at all unless bugged.
    assert_eq!(damages(&fixed, 0, 3), [0]);
    assert_eq!(damages(&bug, 0, 3), [2, 3, 4]);
    // Faster tower 4-6, pen 3 against militia (armor 2): the bug adds pen - armor.
    assert_eq!(damages(&fixed, 2, 0), [4, 5, 6]);
    assert_eq!(damages(&bug, 2, 0), [5, 6, 7]);
}

#[test]
fn towers_fire_once_per_reload_period() {
    // Basic every 4 ticks, fast every 3, faster every 2; the first shot one period after
    // building. (The armor bug makes every shot visible on an armored grunt.)
    for (tower, period) in [(0usize, 4u32), (1, 3), (2, 2)] {
        let mut g = game_with(compat(|c| c.armor_bug = true), 10, 3, 1);
        g.player_mut(1).gold = 1000;
        assert!(g.build_tower(1, tower, 5, 1));
        assert!(g.spawn_unit_at(0, 3, 5, 1)); // 100 hp, first step at tick 19
        let mut hits = Vec::new();
        let mut hp = g.player(0).units[0].hp;
        for _ in 0..8 {
            g.tick();
            let now = g.player(0).units[0].hp;
            if now != hp {
                hits.push(g.ticks());
            }
            hp = now;
        }
        let expected: Vec<u32> = (11..=18).filter(|t| (t - 10) % period == 0).collect();
        assert_eq!(hits, expected, "tower {tower}");
    }
}

#[test]
fn a_ready_tower_shoots_the_first_enemy_in_range_unless_compat_reload_bug() {
    for bug in [false, true] {
        let mut g = game_with(compat(|c| c.reload_bug = bug), 10, 8, 3);
        g.player_mut(1).gold = 1000;
        assert!(g.build_tower(1, 0, 5, 0));
        assert!(g.spawn_unit_at(0, 0, 1, 7)); // oldest, out of range
        assert!(g.spawn_unit_at(0, 0, 5, 1)); // in range
        run_until(&mut g, 18);
        let units = &g.player(0).units;
        assert_eq!(units[0].hp, 20);
        if bug {
            assert_eq!(
                units[1].hp, 20,
                "the bugged tower only ever checks the first unit"
            );
        } else {
            assert!(
                units[1].hp <= 20 - 2 * 2,
                "two shots of 2-4: {}",
                units[1].hp
            );
        }
    }
}

#[test]
fn a_kill_pays_10_percent_once_unless_compat_overkill() {
    for (overkill, bounty) in [(false, 1), (true, 2)] {
        let mut g = game_with(
            compat(|c| {
                c.overkill = overkill;
                c.reload_bug = overkill;
            }),
            10,
            3,
            5,
        );
        g.player_mut(1).gold = 20;
        assert!(g.build_tower(1, 0, 5, 1));
        assert!(g.build_tower(1, 0, 5, 0));
        assert!(g.spawn_unit_at(0, 0, 5, 1));
        g.player_mut(0).units[0].hp = 1;
        run_until(&mut g, 14); // both towers fire at tick 14
        assert_eq!(g.player(1).gold, bounty, "overkill {overkill}");
        assert_eq!(g.player(1).kills, 1);
        run_until(&mut g, 15);
        assert!(g.player(0).units.is_empty());
    }
}

#[test]
fn a_full_spawn_column_queues_the_purchase() {
    // Fixed: charged once, placed when a row frees (the units leave x = 0 at tick 20; the queue
    // is served before units move, so the queued unit appears at tick 21).
    let mut g = game(6, 2);
    for _ in 0..2 {
        assert_eq!(g.apply(0, Command::BuyUnit(0)), ActionResult::Done);
    }
    assert_eq!(g.apply(0, Command::BuyUnit(0)), ActionResult::Done);
    let p = g.player(0);
    assert_eq!(
        (p.gold, p.income, p.units.len(), p.queue.len()),
        (70, 26, 2, 1)
    );
    run_until(&mut g, 20);
    assert_eq!((g.player(0).units.len(), g.player(0).queue.len()), (2, 1));
    run_until(&mut g, 21);
    let p = g.player(0);
    assert_eq!(
        (p.gold, p.income, p.units.len(), p.queue.len()),
        (70, 26, 3, 0)
    );
    assert_eq!(p.units[2].x, 0);

    // compat_queue_bug: the queued purchase is reported as a failure and bought again every
    // tick (charged 10, income +2) until gold runs out at tick 18, when it is dropped.
    let mut g = game_with(compat(|c| c.queue_bug = true), 6, 2, 1);
    g.apply(0, Command::BuyUnit(0));
    g.apply(0, Command::BuyUnit(0));
    assert_eq!(g.apply(0, Command::BuyUnit(0)), ActionResult::Failed);
    run_until(&mut g, 17);
    let p = g.player(0);
    assert_eq!((p.gold, p.income, p.queue.len()), (0, 40, 1));
    run_until(&mut g, 30);
    let p = g.player(0);
    assert_eq!(
        (p.gold, p.income, p.queue.len(), p.units_sent),
        (0, 40, 0, 2)
    );
}

#[test]
fn build_legality() {
    let mut g = game(10, 4);
    assert!(!g.can_build(0, 0, 0, 1), "goal column x = 0");
    assert!(!g.can_build(0, 0, 9, 1), "goal column x = W-1");
    assert!(!g.can_build(0, 3, 3, 1), "tower 3 does not exist");
    assert!(!g.can_build(0, 0, 3, 4), "off the map");
    assert!(g.build_tower(0, 0, 3, 1));
    assert_eq!(g.player(0).gold, 90);
    assert!(!g.build_tower(1, 0, 3, 1), "taken, also for the opponent");
    assert!(
        g.build_tower(0, 2, 8, 1),
        "the faster tower ignores levels; build_anywhere"
    );
    g.player_mut(0).gold = 9;
    assert!(!g.can_build(0, 0, 4, 1), "unaffordable");
    assert_eq!(g.tower_at(3, 1), Some((0, 0)));
    assert_eq!(g.tower_at(8, 1), Some((0, 2)));

    let mut r = Rules::new(RuleSet::Paper2017);
    r.build_anywhere = false;
    let g = game_with(r, 10, 4, 1); // mid columns 4 and 5
    assert!(g.can_build(0, 0, 3, 0) && !g.can_build(0, 0, 4, 0));
    assert!(g.can_build(1, 0, 6, 0) && !g.can_build(1, 0, 5, 0));
}

#[test]
fn the_cursor_clamps_as_the_original_mirrored_for_player_2() {
    let mut g = game(10, 4);
    assert_eq!(g.apply(0, Command::CursorUp), ActionResult::Failed);
    // x is clamped to >= 1, so "left" from the spawn column moves the cursor to x = 1.
    assert_eq!(g.apply(0, Command::CursorLeft), ActionResult::Done);
    assert_eq!(g.player(0).cursor_x, 1);
    assert_eq!(g.apply(0, Command::CursorLeft), ActionResult::Failed);
    assert_eq!(g.apply(0, Command::CursorRight), ActionResult::Done);
    assert_eq!(g.apply(0, Command::CursorDown), ActionResult::Done);
    assert_eq!((g.player(0).cursor_x, g.player(0).cursor_y), (2, 1));
    assert_eq!(g.apply(1, Command::CursorLeft), ActionResult::Done);
    assert_eq!(
        g.player(1).cursor_x,
        8,
        "mirrored: player 2's x = 1 is W - 2"
    );
    assert_eq!(g.apply(1, Command::CursorRight), ActionResult::Done);
    assert_eq!(g.player(1).cursor_x, 7);

    let mut g = game_with(compat(|c| c.cursor_clamp = true), 10, 4, 1);
    assert_eq!(
        g.apply(1, Command::CursorLeft),
        ActionResult::Failed,
        "x <= W-1 absolute"
    );
    assert_eq!(g.apply(1, Command::CursorRight), ActionResult::Done);
    assert_eq!(g.player(1).cursor_x, 8);
}

#[test]
fn the_mask_marks_exactly_what_would_succeed() {
    let mut g = game(10, 4);
    let mut mask = [0u8; 13];
    ActionSet::Dlw13.mask(&g, 0, &mut mask);
    assert_eq!(mask, [0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 1]);
    g.apply(0, Command::CursorRight);
    g.player_mut(0).gold = 15;
    ActionSet::Dlw13.mask(&g, 0, &mut mask);
    assert_eq!(mask, [0, 1, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
    for (i, &m) in mask.iter().enumerate() {
        let mut h = g.clone();
        let r = h.apply(0, ActionSet::Dlw13.command(i));
        assert_eq!(m == 1, r != ActionResult::Failed, "action {i}");
    }
    let mut seed = [0u8; 12];
    ActionSet::Seed12.mask(&g, 0, &mut seed);
    assert_eq!(seed, [0, 1, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0]);
}

#[test]
fn the_game_ends_when_health_reaches_zero() {
    let mut g = game(8, 3);
    g.player_mut(1).health = 1;
    assert!(g.spawn_unit_at(0, 0, 6, 0));
    run_until(&mut g, 100);
    assert_eq!(
        g.outcome(),
        Some(Outcome {
            winner: 0,
            by_tick_limit: false
        })
    );
    assert_eq!(g.ticks(), 20);
    let mut g = game(8, 3);
    g.player_mut(0).health = 1;
    assert!(g.spawn_unit_at(1, 0, 1, 0));
    run_until(&mut g, 100);
    assert_eq!(g.outcome().map(|o| o.winner), Some(1));
}

#[test]
fn the_tick_limit_decides_on_health_and_a_tie_goes_to_player_1() {
    let limited = |c: bool| {
        let mut r = Rules::new(RuleSet::Paper2017);
        r.compat.tick_limit = c;
        let mut cfg = GameConfig::new(r);
        cfg.tick_limit = 100;
        let mut g = Game::new(cfg);
        g.reset(1);
        g
    };
    let mut g = limited(false);
    run_until(&mut g, 1000);
    assert_eq!(g.ticks(), 100);
    assert_eq!(
        g.outcome(),
        Some(Outcome {
            winner: 0,
            by_tick_limit: true
        })
    );
    let mut g = limited(false);
    g.player_mut(0).health = 40;
    g.player_mut(1).health = 41;
    run_until(&mut g, 1000);
    assert_eq!(g.outcome().map(|o| o.winner), Some(1));
    let mut g = limited(true);
    run_until(&mut g, 1000);
    assert_eq!(
        g.ticks(),
        101,
        "the original plays one tick past 600 game-seconds"
    );
}

#[test]
fn head_rules_fire_every_tick_decay_and_pay_income_for_towers() {
    let mut g = game_with(Rules::new(RuleSet::Head), 10, 3, 2);
    assert_eq!(g.player(0).gold, 50);
    g.player_mut(0).gold = 10;
    assert!(
        !g.can_build(0, 0, 2, 0),
        "HEAD affordability is gold > cost"
    );
    g.player_mut(0).gold = 100;
    assert!(g.build_tower(0, 0, 2, 1)); // own side
    assert!(g.build_tower(0, 0, 5, 1)); // mid column 5: enemy territory
    assert_eq!((g.player(0).gold, g.player(0).income), (80, 24));
    assert!(g.spawn_unit_at(1, 0, 1, 1)); // militia, 40 hp, in range of the first only
    for t in 1..=9 {
        g.tick();
        assert!(g.player(1).units[0].hp <= 40 - 2 * t, "a shot every tick");
        assert_eq!(g.player(0).towers.len(), 2);
    }
    g.tick();
    assert_eq!(
        g.player(0).towers.len(),
        1,
        "10 % per tick on enemy territory"
    );
    assert_eq!(g.player(0).towers[0].hp_centi, 10_000 - 10);
    assert_eq!(g.tower_at(5, 1), None);
}

#[test]
fn expert_builds_on_its_snake_then_spends_every_4th_call() {
    let sites: Vec<(i32, i32)> = (0..22).map(|n| Expert::snake_site(n, 11)).collect();
    let mut expected: Vec<(i32, i32)> = (0..10).map(|y| (1, y)).collect();
    expected.extend((1..=10).rev().map(|y| (3, y)));
    expected.extend([(5, 0), (5, 1)]);
    assert_eq!(sites, expected);

    for p in [0usize, 1] {
        let mut g = game(30, 11);
        let mut e = Expert::new();
        let mut bought_at = Vec::new();
        while g.ticks() < 100 {
            if g.bot_due() {
                let before = g.player(p).units_sent;
                e.act(&mut g, p);
                if g.player(p).units_sent > before {
                    bought_at.push(g.ticks());
                }
            }
            g.tick();
        }
        let x = if p == 0 { 1 } else { 28 };
        assert_eq!(g.tower_at(x, 0), Some((p, 0)), "player {p}");
        assert_eq!(e.builds(), 1);
        // Call 1 (tick 10) builds; calls 2-4 wait; call 5 (tick 50) buys a militia; the
        // call counter then reaches 8 at call 9 (tick 90).
        assert_eq!(bought_at, [50, 90]);
    }
}
