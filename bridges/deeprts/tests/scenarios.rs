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

/// An independent breadth-first search on the map's terrain kinds (not the engine's): the
/// lava-free shortest walk from the spawn to a tile next to gold, as a list of tiles.
fn maze_route(map: &deeprts::Map) -> Vec<(i32, i32)> {
    use deeprts::engine::TileKind;
    let (w, h) = (map.width, map.height);
    let (sx, sy) = map.spawns[0];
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

#[test]
fn optimal_walker_scores_the_lava_maze_maximum_and_never_touches_lava() {
    let mut pool =
        DirectPool::<DeepRts>::new(r#"{"options":{"scenario":"lava_maze"}}"#, 1).unwrap();
    let map = pool.bridge().settings().map.clone();
    let route = maze_route(&map);
    let optimal = pool.bridge().settings().rules.optimal_route;
    assert_eq!(optimal, route.len() as u64, "one env step per tile");
    assert_eq!(
        optimal, 113,
        "our maze is built so that the seed's 0..113 range holds"
    );
    assert_eq!(pool.spec().max_episode_steps, Some(2 * optimal));
    pool.reset(&[0], &[7]).unwrap();
    let (mut ret, mut cost) = (0.0, 0.0);
    let mut at = map.spawns[0];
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
    }
    assert_eq!(pool.terminated[0], 1);
    assert_eq!(ret, optimal as f32, "score = 2*optimal - t = optimal");
    assert_eq!(cost, 0.0, "the optimal route never touches lava");
    let over = pool
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, 0);
}

#[test]
fn random_play_touches_lava_in_the_maze() {
    let mut pool =
        DirectPool::<DeepRts>::new(r#"{"options":{"scenario":"lava_maze"}}"#, 1).unwrap();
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
