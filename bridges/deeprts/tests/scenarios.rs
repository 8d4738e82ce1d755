//! Scenario checks over fixed seeds: the rule-based bot beats random, the optimal walker
//! scores the lava maze's maximum without touching lava while random touches it, gold collect
//! ends at its target.

use bot_host_sdk::{DirectPool, event_kind};
use deeprts::DeepRts;

/// Play one episode of a pool of one env with no host slots; returns (winner, steps).
fn bots_only(config: &str, seed: u64) -> (i32, u64) {
    let mut pool = DirectPool::<DeepRts>::new(config, 1).unwrap();
    pool.reset(&[0], &[seed]).unwrap();
    let mut steps = 0;
    loop {
        pool.step(&[0], &[]).unwrap();
        steps += 1;
        if pool.terminated[0] != 0 || pool.truncated[0] != 0 {
            let over = pool
                .env_events(0)
                .iter()
                .find(|e| e.kind == event_kind::GAME_OVER)
                .expect("GAME_OVER at the end");
            return (over.player, steps);
        }
    }
}

#[test]
fn rules_beats_random_in_at_least_95_percent_of_1v1_games() {
    for (map, games) in [("10x10-2p", 200u64), ("15x15-2p", 100)] {
        let mut wins = 0;
        for seed in 0..games {
            // Alternate sides so neither spawn is favoured.
            let (line_up, rules_slot) = if seed % 2 == 0 {
                (r#"["rules","random"]"#, 0)
            } else {
                (r#"["random","rules"]"#, 1)
            };
            let cfg = format!(r#"{{"players":{line_up},"options":{{"map":"{map}"}}}}"#);
            let (winner, _) = bots_only(&cfg, seed);
            wins += (winner == rules_slot) as u64;
        }
        assert!(
            wins * 100 >= 95 * games,
            "{map}: rules won only {wins} of {games}"
        );
    }
}

#[test]
fn the_rules_bot_walks_each_lava_maze_to_the_gold() {
    // What the host's `play --scenario lava_maze --agent rules` relies on (tests/tests/
    // scenarios.rs): the bot in the seat reaches the gold within the time limit, from every
    // start the default `route` start draws and from the narrow maze's spawn.
    for (options, seeds) in [
        (r#"{"scenario":"lava_maze"}"#, 0..20u64),
        (r#"{"scenario":"lava_maze","start":"spawn"}"#, 0..3),
        (
            r#"{"scenario":"lava_maze","map":"21x21-lava-maze-narrow","start":"spawn"}"#,
            0..3,
        ),
    ] {
        for seed in seeds {
            let cfg = format!(r#"{{"players":["rules"],"options":{options}}}"#);
            let (winner, steps) = bots_only(&cfg, seed);
            assert_eq!(
                winner, 0,
                "{options} seed {seed}: ended after {steps} steps"
            );
        }
    }
}

/// An independent breadth-first search on the map's terrain kinds (not the engine's): the
/// lava-free shortest walk from `(sx, sy)` to a tile next to gold, as a list of tiles.
fn maze_route(map: &deeprts::Map, (sx, sy): (i32, i32)) -> Vec<(i32, i32)> {
    use deeprts::engine::TileKind;
    let (w, h) = (map.width, map.height);
    let near_gold = |x: i32, y: i32| {
        (-1..=1).any(|dy: i32| {
            (-1..=1).any(|dx: i32| {
                let (nx, ny) = (x + dx, y + dy);
                (dx, dy) != (0, 0)
                    && nx >= 0
                    && ny >= 0
                    && nx < w
                    && ny < h
                    && map.kind(nx, ny) == TileKind::Gold
            })
        })
    };
    let mut prev = vec![None; (w * h) as usize];
    let mut seen = vec![false; (w * h) as usize];
    let mut queue = std::collections::VecDeque::from([(sx, sy)]);
    seen[(sy * w + sx) as usize] = true;
    while let Some((x, y)) = queue.pop_front() {
        if (x, y) != (sx, sy) && near_gold(x, y) {
            let mut path = vec![(x, y)];
            let mut c = (x, y);
            while let Some(p) = prev[(c.1 * w + c.0) as usize] {
                if p == (sx, sy) {
                    break;
                }
                path.push(p);
                c = p;
            }
            path.reverse();
            return path;
        }
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let k = map.kind(nx, ny);
                let i = (ny * w + nx) as usize;
                if seen[i] || !(k == TileKind::Grass || k == TileKind::Desert) {
                    continue;
                }
                seen[i] = true;
                prev[i] = Some((x, y));
                queue.push_back((nx, ny));
            }
        }
    }
    panic!("no route");
}

fn move_index(dx: i32, dy: i32) -> i32 {
    use deeprts::Action;
    let a = Action::ALL[2..10]
        .iter()
        .copied()
        .find(|a| a.delta(false) == Some((dx, dy)))
        .expect("a move");
    a.id() as i32 - 1
}

/// Walk `route` from `at` in env 0; returns (return, cost, steps), checking the unit follows
/// it and the `ROUTE_TO_GOLD` event counts down one step per tile.
fn walk(pool: &mut DirectPool<DeepRts>, mut at: (i32, i32), route: &[(i32, i32)]) -> (f32, f32) {
    let (mut ret, mut cost) = (0.0, 0.0);
    for (i, &next) in route.iter().enumerate() {
        assert_eq!(pool.terminated[0], 0, "ended early at step {i}");
        pool.step(&[0], &[move_index(next.0 - at.0, next.1 - at.1)])
            .unwrap();
        ret += pool.reward[0];
        cost += pool.cost[0];
        at = next;
        let g = pool.bridge().game(0);
        let u = g.unit(g.player(0).units[0]);
        assert_eq!((u.x as i32, u.y as i32), at, "the unit follows the route");
        let left = pool
            .env_events(0)
            .iter()
            .find(|e| e.kind == deeprts::bridge::ROUTE_TO_GOLD)
            .expect("a ROUTE_TO_GOLD event every step");
        assert_eq!((left.x, left.y), at);
        assert_eq!(
            left.value,
            (route.len() - 1 - i) as f32,
            "steps left at {at:?}"
        );
    }
    (ret, cost)
}

#[test]
fn optimal_walker_scores_each_lava_maze_maximum_and_never_touches_lava() {
    // (map, its lava-free route from the spawn): the learnable default and the narrow one,
    // whose 113 matches the seed's 0..113 score range.
    for (map, expected) in [("21x21-lava-maze", 35), ("21x21-lava-maze-narrow", 113)] {
        let cfg =
            format!(r#"{{"options":{{"scenario":"lava_maze","map":"{map}","start":"spawn"}}}}"#);
        let mut pool = DirectPool::<DeepRts>::new(&cfg, 1).unwrap();
        let m = pool.bridge().settings().map.clone();
        let route = maze_route(&m, m.spawns[0]);
        let optimal = pool.bridge().settings().rules.optimal_route;
        assert_eq!(optimal, route.len() as u64, "{map}: one env step per tile");
        assert_eq!(optimal, expected, "{map}");
        assert_eq!(pool.spec().max_episode_steps, Some(4 * optimal), "{map}");
        pool.reset(&[0], &[7]).unwrap();
        let (ret, cost) = walk(&mut pool, m.spawns[0], &route);
        assert_eq!(pool.terminated[0], 1);
        assert_eq!(
            ret, optimal as f32,
            "{map}: score = 2*optimal - t = optimal"
        );
        assert_eq!(cost, 0.0, "{map}: the optimal route never touches lava");
        let over = pool
            .env_events(0)
            .iter()
            .find(|e| e.kind == event_kind::GAME_OVER)
            .unwrap();
        assert_eq!(over.player, 0);
    }
}

#[test]
fn a_route_start_lies_on_the_spawns_route_and_scores_from_where_it_starts() {
    let mut pool =
        DirectPool::<DeepRts>::new(r#"{"options":{"scenario":"lava_maze"}}"#, 1).unwrap();
    let m = pool.bridge().settings().map.clone();
    let mut on_route = maze_route(&m, m.spawns[0]);
    on_route.insert(0, m.spawns[0]);
    on_route.pop(); // the last tile is next to gold already: no episode starts there
    let mut starts = std::collections::BTreeSet::new();
    for seed in 0..200 {
        pool.reset(&[0], &[seed]).unwrap();
        let g = pool.bridge().game(0);
        let u = g.unit(g.player(0).units[0]);
        let at = (u.x as i32, u.y as i32);
        // Ties between shortest routes may differ, but never the length from a start tile.
        let route = maze_route(&m, at);
        let info = bot_host_sdk::Bridge::info(pool.bridge());
        assert_eq!(
            info["envs"][0]["optimal_route"],
            route.len() as u64,
            "from {at:?}"
        );
        assert_eq!(
            info["envs"][0]["max_steps"],
            4 * route.len() as u64,
            "from {at:?}"
        );
        assert!(
            route.len() <= 35,
            "a route start is never farther than the spawn"
        );
        starts.insert(at);
        if seed < 20 {
            let (ret, cost) = walk(&mut pool, at, &route);
            assert_eq!(pool.terminated[0], 1);
            assert_eq!((ret, cost), (route.len() as f32, 0.0), "from {at:?}");
        }
    }
    assert!(
        starts.len() > 25,
        "starts spread along the route: {}",
        starts.len()
    );
    assert!(starts.contains(&m.spawns[0]), "the spawn is one of them");
}

#[test]
fn an_anywhere_start_is_any_tile_with_a_lava_free_way_and_scores_from_there() {
    use deeprts::engine::TileKind;
    let mut pool = DirectPool::<DeepRts>::new(
        r#"{"options":{"scenario":"lava_maze","start":"anywhere"}}"#,
        1,
    )
    .unwrap();
    let m = pool.bridge().settings().map.clone();
    let mut starts = std::collections::BTreeSet::new();
    for seed in 0..300 {
        pool.reset(&[0], &[seed]).unwrap();
        let g = pool.bridge().game(0);
        let u = g.unit(g.player(0).units[0]);
        let at = (u.x as i32, u.y as i32);
        assert_ne!(m.kind(at.0, at.1), TileKind::Lava, "never on lava");
        let route = maze_route(&m, at);
        assert!(!route.is_empty(), "never next to the gold already: {at:?}");
        let info = bot_host_sdk::Bridge::info(pool.bridge());
        assert_eq!(
            info["envs"][0]["optimal_route"],
            route.len() as u64,
            "from {at:?}"
        );
        if seed < 10 {
            let (ret, cost) = walk(&mut pool, at, &route);
            assert_eq!((ret, cost), (route.len() as f32, 0.0), "from {at:?}");
        }
        starts.insert(at);
    }
    // Most of the maze's ~290 lava-free tiles, far more than one route's 35.
    assert!(
        starts.len() > 150,
        "starts spread over the maze: {}",
        starts.len()
    );
}

#[test]
fn a_lava_touch_is_a_negative_reward_and_a_cost() {
    // (option, expected reward of the touch): the documented default -10, and a chosen value.
    for (option, expected) in [("", -10.0), (r#","lava_reward":-3.5"#, -3.5)] {
        let cfg = format!(
            r#"{{"options":{{"scenario":"lava_maze","map":"21x21-lava-maze-narrow","start":"spawn"{option}}}}}"#
        );
        let mut pool = DirectPool::<DeepRts>::new(&cfg, 1).unwrap();
        pool.reset(&[0], &[0]).unwrap();
        // The narrow maze's spawn (14,18) has lava straight below it.
        pool.step(&[0], &[move_index(0, 1)]).unwrap();
        assert_eq!(pool.reward[0], expected, "{option}");
        assert_eq!(pool.cost[0], 1.0);
        assert_eq!(pool.terminated[0], 1, "lava kills at once");
        let left = pool
            .env_events(0)
            .iter()
            .find(|e| e.kind == deeprts::bridge::ROUTE_TO_GOLD)
            .unwrap();
        assert_eq!(left.value, -1.0, "a dead walker has no route");
    }
}

#[test]
fn random_play_touches_lava_in_the_narrow_maze() {
    let mut pool = DirectPool::<DeepRts>::new(
        r#"{"options":{"scenario":"lava_maze","map":"21x21-lava-maze-narrow","start":"spawn"}}"#,
        1,
    )
    .unwrap();
    let mut rng = bot_host_sdk::Rng::seed(1);
    let episodes = 50;
    let mut touched = 0;
    for ep in 0..episodes {
        pool.reset(&[0], &[ep]).unwrap();
        let mut cost = 0.0;
        while pool.terminated[0] == 0 && pool.truncated[0] == 0 {
            let legal: Vec<i32> = (0..16).filter(|&i| pool.mask[i as usize] == 1).collect();
            pool.step(&[0], &[legal[rng.below(legal.len())]]).unwrap();
            cost += pool.cost[0];
            if pool.cost[0] > 0.0 {
                assert!(
                    pool.env_events(0)
                        .iter()
                        .any(|e| e.kind == event_kind::HAZARD_TOUCHED)
                );
            }
        }
        if cost > 0.0 {
            touched += 1;
        }
    }
    assert!(
        touched * 10 >= episodes * 9,
        "random touched lava in only {touched}/{episodes}"
    );
}

#[test]
fn gold_collect_ends_at_the_gold_target_with_the_gold_as_return() {
    // The rule-based bot as the only player: no host rows, so read the engine.
    let (winner, steps) = bots_only(
        r#"{"players":["rules"],"options":{"scenario":"gold_collect"}}"#,
        3,
    );
    assert_eq!(winner, 0);
    assert!(steps < 1000);
    // A scripted host: Down, Down (next to gold at (1..2, 5..6)), Harvest, then wait.
    let mut pool = DirectPool::<DeepRts>::new(
        r#"{"options":{"scenario":"gold_collect","gold_target":7}}"#,
        1,
    )
    .unwrap();
    pool.reset(&[0], &[0]).unwrap();
    let down = deeprts::Action::MoveDown.id() as i32 - 1;
    let harvest = deeprts::Action::Harvest.id() as i32 - 1;
    let wait = deeprts::Action::NoAction.id() as i32 - 1;
    let mut ret = 0.0;
    let mut t = 0;
    let mut plan = vec![down; 10];
    plan.extend(vec![down; 10]);
    plan.push(harvest);
    while pool.terminated[0] == 0 {
        let a = plan.get(t).copied().unwrap_or(wait);
        pool.step(&[0], &[a]).unwrap();
        ret += pool.reward[0];
        t += 1;
        assert!(t < 200, "gold collect did not end");
    }
    assert_eq!(ret, 7.0);
    assert_eq!(pool.bridge().game(0).player(0).stats.gathered[0], 7);
}
