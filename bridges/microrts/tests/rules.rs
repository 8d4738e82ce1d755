//! Rules as data: small maps, a sequence of orders, the expected state (the rules in
//! docs/microrts.md §2), plus bad maps and options, bot-stream determinism, what bots report
//! in `taken` and stand-ins, native win rates, and the conformance suite run in-process.

use bot_host_sdk::{DirectPool, Event, event_kind};
use microrts::MicroRts;
use microrts::actions::{self, PlayerAction, UnitAction};
use microrts::map::Map;
use microrts::state::{EngineEvent, GameState};
use microrts::units::{BASE, UnitTypeTable, WORKER};

const EMPTY: &str = "0000000000000000000000000";

/// A 5x5 map with the given units `(type, id, player, x, y, resources)`.
fn map5(units: &[(&str, i64, i32, i32, i32, i32)], res: i32) -> Map {
    let mut xml = format!(
        "<rts.PhysicalGameState width=\"5\" height=\"5\"><terrain>{EMPTY}</terrain><players>\
         <rts.Player ID=\"0\" resources=\"{res}\"/><rts.Player ID=\"1\" resources=\"{res}\"/></players><units>"
    );
    let utt = UnitTypeTable::new(2);
    for &(t, id, p, x, y, r) in units {
        let hp = utt.get(utt.by_name(t).unwrap()).hp;
        xml.push_str(&format!(
            "<rts.units.Unit type=\"{t}\" ID=\"{id}\" player=\"{p}\" x=\"{x}\" y=\"{y}\" resources=\"{r}\" hitpoints=\"{hp}\"/>"
        ));
    }
    xml.push_str("</units></rts.PhysicalGameState>");
    Map::parse(&xml, "test.xml", &utt).unwrap()
}

fn game(units: &[(&str, i64, i32, i32, i32, i32)], res: i32) -> GameState {
    GameState::new(&map5(units, res), &UnitTypeTable::new(2))
}

fn order(gs: &mut GameState, list: &[(i64, UnitAction)]) {
    let mut pa = PlayerAction::default();
    for &(id, a) in list {
        pa.push(id, a);
    }
    gs.issue_safe(&pa);
}

fn run(gs: &mut GameState, cycles: i32) {
    for _ in 0..cycles {
        gs.cycle();
    }
}

fn pos(gs: &GameState, id: i64) -> (i32, i32) {
    let u = gs.unit(id).unwrap();
    (u.x, u.y)
}

#[test]
fn a_move_lasts_move_time_and_reserves_its_target() {
    let mut gs = game(
        &[
            ("Worker", 1, 0, 0, 0, 0),
            ("Worker", 2, 0, 2, 0, 0),
            ("Worker", 9, 1, 4, 4, 0),
        ],
        0,
    );
    order(&mut gs, &[(1, UnitAction::dir(actions::MOVE, 1))]);
    run(&mut gs, 1);
    // The reserved cell (1,0) refuses a later order into it: that one becomes NONE.
    order(&mut gs, &[(2, UnitAction::dir(actions::MOVE, 3))]);
    assert_eq!(gs.assignment(2).unwrap().action.kind, actions::NONE);
    run(&mut gs, 8);
    assert_eq!(pos(&gs, 1), (0, 0), "still moving after 9 cycles");
    run(&mut gs, 1);
    assert_eq!(pos(&gs, 1), (1, 0), "arrived after moveTime = 10");
    assert_eq!(pos(&gs, 2), (2, 0));
}

#[test]
fn same_cycle_moves_into_one_cell_cancel_both() {
    let mut gs = game(&[("Worker", 1, 0, 0, 1, 0), ("Worker", 2, 1, 2, 1, 0)], 0);
    order(&mut gs, &[(1, UnitAction::dir(actions::MOVE, 1))]);
    order(&mut gs, &[(2, UnitAction::dir(actions::MOVE, 3))]);
    for id in [1, 2] {
        let a = gs.assignment(id).unwrap();
        assert_eq!((a.action.kind, a.action.param), (actions::NONE, 10));
    }
    run(&mut gs, 10);
    assert_eq!((pos(&gs, 1), pos(&gs, 2)), ((0, 1), (2, 1)));
}

#[test]
fn harvest_then_return_adds_one_resource() {
    let mut gs = game(
        &[
            ("Resource", 0, -1, 0, 0, 3),
            ("Worker", 1, 0, 1, 0, 0),
            ("Base", 2, 0, 2, 0, 0),
            ("Worker", 9, 1, 4, 4, 0),
        ],
        0,
    );
    order(&mut gs, &[(1, UnitAction::dir(actions::HARVEST, 3))]);
    run(&mut gs, 19);
    assert_eq!(gs.unit(1).unwrap().resources, 0);
    run(&mut gs, 1);
    assert_eq!(gs.unit(1).unwrap().resources, 1, "harvestTime = 20");
    assert_eq!(gs.unit(0).unwrap().resources, 2);
    let harvested = EngineEvent::Harvested {
        player: 0,
        amount: 1,
    };
    assert_eq!(
        gs.events,
        [harvested],
        "the harvest cycle reports the pick-up"
    );
    order(&mut gs, &[(1, UnitAction::dir(actions::RETURN, 1))]);
    run(&mut gs, 9);
    assert!(gs.events.is_empty(), "{:?}", gs.events);
    run(&mut gs, 1);
    let gathered = EngineEvent::Gathered {
        player: 0,
        amount: 1,
    };
    assert_eq!(
        gs.events,
        [gathered],
        "the return cycle reports the delivery"
    );
    assert_eq!(gs.resources[0], 1);
    assert_eq!(gs.unit(1).unwrap().resources, 0);
}

#[test]
fn production_pays_on_completion_and_gets_the_next_id() {
    let mut gs = game(&[("Base", 3, 0, 2, 2, 0), ("Worker", 9, 1, 4, 4, 0)], 5);
    order(&mut gs, &[(3, UnitAction::produce(0, WORKER))]);
    run(&mut gs, 49);
    assert_eq!(gs.resources[0], 5, "cost is paid when production completes");
    assert_eq!(gs.committed(0), 1);
    run(&mut gs, 1);
    assert_eq!(gs.resources[0], 4);
    let w = gs.unit_at(2, 1).unwrap();
    assert_eq!((w.id, w.type_id, w.player), (10, WORKER, 0));
}

#[test]
fn illegal_orders_become_none_of_the_same_duration() {
    let mut gs = game(&[("Base", 3, 0, 2, 2, 0), ("Worker", 9, 1, 4, 4, 0)], 0);
    // Not enough resources for a worker: NONE for the worker's produce time.
    order(&mut gs, &[(3, UnitAction::produce(0, WORKER))]);
    let a = gs.assignment(3).unwrap();
    assert_eq!((a.action.kind, a.action.param), (actions::NONE, 50));
    // A base cannot produce a base.
    let mut gs = game(&[("Base", 3, 0, 2, 2, 0), ("Worker", 9, 1, 4, 4, 0)], 20);
    order(&mut gs, &[(3, UnitAction::produce(0, BASE))]);
    assert_eq!(gs.assignment(3).unwrap().action.kind, actions::NONE);
}

#[test]
fn killing_the_last_enemy_unit_wins() {
    let mut gs = game(&[("Worker", 1, 0, 1, 1, 0), ("Worker", 2, 1, 2, 1, 0)], 0);
    order(&mut gs, &[(1, UnitAction::attack(2, 1))]);
    run(&mut gs, 4);
    assert!(!gs.gameover());
    run(&mut gs, 1);
    assert!(
        gs.gameover(),
        "attackTime = 5, damage 1 kills a 1-hp worker"
    );
    assert_eq!(gs.winner(), 0);
}

#[test]
fn ranged_reaches_a_euclidean_disc_and_melee_only_neighbours() {
    let gs = game(
        &[
            ("Ranged", 1, 0, 0, 0, 0),
            ("Worker", 2, 1, 2, 2, 0),
            ("Worker", 3, 1, 1, 1, 0),
            ("Light", 4, 0, 4, 4, 0),
        ],
        0,
    );
    let r = gs.unit(1).unwrap();
    assert!(
        gs.can_execute(r, &UnitAction::attack(2, 2)),
        "dx²+dy² = 8 <= 9"
    );
    let l = gs.unit(4).unwrap();
    assert!(
        !gs.can_execute(l, &UnitAction::attack(3, 3)),
        "diagonal is out of melee range"
    );
}

#[test]
fn unit_table_v1_differs_where_documented() {
    let (v1, v2) = (UnitTypeTable::new(1), UnitTypeTable::new(2));
    assert_eq!(
        (v1.get(BASE).produce_time, v2.get(BASE).produce_time),
        (250, 200)
    );
    let h = microrts::units::HEAVY;
    assert_eq!(
        (v1.get(h).hp, v1.get(h).cost, v1.get(h).move_time),
        (4, 2, 12)
    );
    assert_eq!(
        (v2.get(h).hp, v2.get(h).cost, v2.get(h).move_time),
        (8, 3, 10)
    );
}

#[test]
fn bad_map_files_name_the_file_and_the_element() {
    let utt = UnitTypeTable::new(2);
    let cases = [
        ("<nope/>", "root element is <nope>"),
        (
            "<rts.PhysicalGameState width=\"2\" height=\"1\"><terrain>0</terrain></rts.PhysicalGameState>",
            "<terrain> has 1 cells",
        ),
        (
            "<rts.PhysicalGameState width=\"2\" height=\"1\"><terrain>0x</terrain></rts.PhysicalGameState>",
            "cell (1, 0)",
        ),
        (
            "<rts.PhysicalGameState width=\"two\" height=\"1\"/>",
            "width=\"two\"",
        ),
        (
            "<rts.PhysicalGameState width=\"2\" height=\"1\"><terrain>00</terrain><players><rts.Player ID=\"0\" resources=\"1\"/><rts.Player ID=\"1\" resources=\"1\"/></players><units><rts.units.Unit type=\"Dragon\" ID=\"1\" player=\"0\" x=\"0\" y=\"0\" resources=\"0\" hitpoints=\"1\"/></units></rts.PhysicalGameState>",
            "type=\"Dragon\"",
        ),
        (
            "<rts.PhysicalGameState width=\"2\" height=\"1\"><terrain>00</terrain><players><rts.Player ID=\"0\" resources=\"1\"/><rts.Player ID=\"1\" resources=\"1\"/></players><units><rts.units.Unit type=\"Worker\" ID=\"1\" player=\"0\" x=\"5\" y=\"0\" resources=\"0\" hitpoints=\"1\"/></units></rts.PhysicalGameState>",
            "off the map",
        ),
    ];
    for (xml, want) in cases {
        let e = Map::parse(xml, "bad.xml", &utt).unwrap_err();
        assert!(e.contains("bad.xml") && e.contains(want), "{e}");
    }
    let e = Map::load("/no/such/map.xml", &utt).unwrap_err();
    assert!(e.contains("/no/such/map.xml"), "{e}");
}

#[test]
fn bad_options_and_line_ups_are_refused_with_the_valid_values() {
    let bad = [
        (r#"{"options":{"bogus":1}}"#, "unknown option `bogus`"),
        (
            r#"{"options":{"utt":3}}"#,
            "option `utt` = 3: expected integer 1..=2",
        ),
        (
            r#"{"options":{"map":"nowhere"}}"#,
            "option `map`: map `nowhere`: no such built-in map or file (built-in: bases8x8",
        ),
        (r#"{"players":["host","nobody"]}"#, "unknown bot `nobody`"),
        (r#"{"players":["host"]}"#, "2 player slots"),
        (
            r#"{"players":["host","external"]}"#,
            "needs the `serve` option",
        ),
    ];
    for (cfg, want) in bad {
        let e = DirectPool::<MicroRts>::new(cfg, 1).unwrap_err();
        assert!(e.0.contains(want), "{cfg}: {e}");
    }
}

/// Every env's full trajectory (events of every step), per seed, played `envs` at a time.
fn play(cfg: &str, envs: usize, seeds: &[u64]) -> Vec<Vec<Vec<Event>>> {
    let mut pool = DirectPool::<MicroRts>::new(cfg, envs).unwrap();
    let mut log = Vec::new();
    for chunk in seeds.chunks(envs) {
        let ids: Vec<u32> = (0..chunk.len() as u32).collect();
        pool.reset(&ids, chunk).unwrap();
        let acts = vec![0; pool.action_buffer_len()];
        let mut traj: Vec<Vec<Vec<Event>>> = vec![Vec::new(); chunk.len()];
        let mut live: Vec<bool> = vec![true; chunk.len()];
        while live.iter().any(|&l| l) {
            let ids: Vec<u32> = (0..chunk.len() as u32)
                .filter(|&e| live[e as usize])
                .collect();
            pool.step(&ids, &acts).unwrap();
            for &e in &ids {
                let e = e as usize;
                traj[e].push(pool.env_events(e).to_vec());
                if pool.terminated[e] != 0 || pool.truncated[e] != 0 {
                    live[e] = false;
                }
            }
        }
        log.extend(traj);
    }
    log
}

/// The conformance suite checks all-host line-ups; this covers the bots' random streams.
#[test]
fn same_seed_same_games_at_any_batch_size() {
    let cfg = r#"{"players":["randombiased","workerrush"],"options":{"max_cycles":600}}"#;
    let seeds = [1, 2, 3, 4];
    assert_eq!(play(cfg, 1, &seeds), play(cfg, 4, &seeds));
}

/// Native win rates over fixed seeds.
fn wins(agent: &str, opponent: &str, map: &str, games: u64) -> (u32, u32) {
    let cfg = format!(r#"{{"players":["{agent}","{opponent}"],"options":{{"map":"{map}"}}}}"#);
    let mut pool = DirectPool::<MicroRts>::new(&cfg, 1).unwrap();
    let (mut w, mut l) = (0, 0);
    for seed in 0..games {
        pool.reset(&[0], &[seed]).unwrap();
        loop {
            pool.step(&[0], &[]).unwrap();
            if let Some(ev) = pool
                .env_events(0)
                .iter()
                .find(|e| e.kind == event_kind::GAME_OVER)
            {
                match ev.player {
                    0 => w += 1,
                    1 => l += 1,
                    _ => {}
                }
                break;
            }
        }
    }
    (w, l)
}

#[test]
fn scripted_bots_beat_random_and_the_best_beats_workerrush() {
    let (w, _) = wins("workerrush", "randombiased", "bases8x8", 20);
    assert!(w >= 19, "workerrush vs randombiased: {w}/20");
    let (w, _) = wins("defender", "randombiased", "bases16x16", 10);
    assert!(w >= 10, "defender vs randombiased on 16x16: {w}/10");
    let (w, l) = wins("defender", "workerrush", "bases8x8", 4);
    assert!(w > l, "defender vs workerrush: {w} wins {l} losses");
}

/// A passive-vs-passive game with `max_cycles` 30 (plus `extra` options), stepped until the
/// step that ends it, which must be the 30th.
fn play_to_max_cycles(extra: &str) -> DirectPool<MicroRts> {
    let cfg =
        format!(r#"{{"players":["passive","passive"],"options":{{"max_cycles":30{extra}}}}}"#);
    let mut pool = DirectPool::<MicroRts>::new(&cfg, 1).unwrap();
    pool.reset(&[0], &[0]).unwrap();
    for _ in 0..29 {
        pool.step(&[0], &[]).unwrap();
        assert_eq!(pool.terminated[0], 0, "{cfg}");
    }
    pool.step(&[0], &[]).unwrap();
    assert_eq!(
        pool.terminated[0], 1,
        "{cfg}: the 30th step reaches max_cycles"
    );
    pool
}

#[test]
fn max_cycles_ends_in_a_draw() {
    let mut pool = play_to_max_cycles("");
    let over = pool
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .unwrap();
    assert_eq!(over.player, -1);
    let e = pool.step(&[0], &[]).unwrap_err();
    assert!(e.0.contains("reset it first"), "{e}");
}

#[test]
fn partial_observability_hides_far_enemies() {
    let cfg = r#"{"players":["host","passive"],"options":{"partial_obs":true,"map":"bases16x16"}}"#;
    let mut pool = DirectPool::<MicroRts>::new(cfg, 1).unwrap();
    pool.reset(&[0], &[0]).unwrap();
    let hw = 16 * 16;
    let enemy_plane = &pool.planes_u8[12 * hw..13 * hw];
    assert!(
        enemy_plane.iter().all(|&b| b == 0),
        "no enemy is visible at the start"
    );
    let cfg = r#"{"players":["host","passive"],"options":{"map":"bases16x16"}}"#;
    let mut pool = DirectPool::<MicroRts>::new(cfg, 1).unwrap();
    pool.reset(&[0], &[0]).unwrap();
    assert!(pool.planes_u8[12 * hw..13 * hw].contains(&1));
}

#[test]
fn mask_marks_exactly_the_legal_orders_of_an_idle_worker() {
    let cfg = r#"{"players":["host","passive"]}"#;
    let mut pool = DirectPool::<MicroRts>::new(cfg, 1).unwrap();
    pool.reset(&[0], &[0]).unwrap();
    // bases8x8: our worker at (1,2), resource at (0,0), base at (2,2).
    let cell = 2 * 8 + 1;
    let m = &pool.mask[cell * 78..(cell + 1) * 78];
    assert_eq!(&m[0..6], &[1, 1, 0, 0, 1, 0], "none, move and produce");
    assert_eq!(
        &m[6..10],
        &[1, 0, 1, 1],
        "moves: up, down, left (the base is right)"
    );
    assert_eq!(
        &m[22..29],
        &[0, 0, 1, 0, 0, 0, 0],
        "5 buys a barracks, not a base (10)"
    );
    let empty = &pool.mask[0..78];
    assert_eq!(empty[0..6], [1, 0, 0, 0, 0, 0]);
}

#[test]
fn one_env_on_16x16_fits_in_a_megabyte() {
    let utt = UnitTypeTable::new(2);
    let map = Map::load("bases16x16", &utt).unwrap();
    let gs = GameState::new(&map, &utt);
    assert!(gs.footprint() <= 1 << 20, "{} bytes", gs.footprint());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(8))]
    /// Any action the mask allows is accepted by `step`, and every component of every cell
    /// keeps at least one legal value, for random mask-legal play on every built-in map.
    #[test]
    fn mask_legal_actions_never_fail(seed in 0u64..1_000_000, map in 0usize..4) {
        let name = microrts::map::BUILTIN[map].0;
        let cfg = format!(r#"{{"players":["host","randombiased"],"options":{{"map":"{name}","max_cycles":300}}}}"#);
        let mut pool = DirectPool::<MicroRts>::new(&cfg, 1).unwrap();
        pool.reset(&[0], &[seed]).unwrap();
        let nvec = pool.spec().action.nvec.clone();
        let cells = pool.spec().action.cells;
        let mut acts = vec![0i32; pool.action_buffer_len()];
        let mut rng = bot_host_sdk::Rng::seed(seed);
        for _ in 0..300 {
            let mut off = 0;
            for c in 0..cells {
                for (k, &n) in nvec.iter().enumerate() {
                    let legal: Vec<i32> = (0..n as usize)
                        .filter(|&v| pool.mask[off + v] == 1)
                        .map(|v| v as i32)
                        .collect();
                    proptest::prop_assert!(!legal.is_empty());
                    acts[c * nvec.len() + k] = legal[rng.below(legal.len())];
                    off += n as usize;
                }
            }
            pool.step(&[0], &acts).unwrap();
            if pool.terminated[0] != 0 {
                break;
            }
        }
    }
}

/// `skip_busy`: a step runs until a host unit can be ordered again, so a 10-cycle move is one
/// step (and one cycle without it); the opponent's units go on acting meanwhile.
#[test]
fn skip_busy_makes_a_step_last_until_the_next_decision() {
    let dir = std::env::temp_dir().join(format!("microrts-skip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lone_worker.xml");
    // The host has one worker and nothing else to order; the passive enemy has a base.
    let xml = format!(
        "<rts.PhysicalGameState width=\"5\" height=\"5\"><terrain>{EMPTY}</terrain><players>\
         <rts.Player ID=\"0\" resources=\"0\"/><rts.Player ID=\"1\" resources=\"0\"/></players><units>\
         <rts.units.Unit type=\"Worker\" ID=\"1\" player=\"0\" x=\"1\" y=\"1\" resources=\"0\" hitpoints=\"1\"/>\
         <rts.units.Unit type=\"Base\" ID=\"2\" player=\"1\" x=\"4\" y=\"4\" resources=\"0\" hitpoints=\"10\"/>\
         </units></rts.PhysicalGameState>"
    );
    std::fs::write(&path, xml).unwrap();
    let cycle_after_a_move = |skip: bool| {
        let cfg = serde_json::json!({
            "players": ["host", "passive"],
            "options": {"map": path.to_str().unwrap(), "max_cycles": 1000, "skip_busy": skip},
        });
        let mut pool = DirectPool::<MicroRts>::new(&cfg.to_string(), 1).unwrap();
        pool.reset(&[0], &[0]).unwrap();
        let mut acts = vec![0; pool.action_buffer_len()];
        let cell = 5 + 1; // (1, 1)
        acts[cell * 7] = actions::MOVE as i32;
        acts[cell * 7 + 1] = 1; // right
        pool.step(&[0], &acts).unwrap();
        let cycle = (pool.vector[2] * 1000.0).round() as i32;
        let worker_idle_at_2_1 = pool.mask[(5 + 2) * microrts::observation::CELL_LOGITS + 1] == 1;
        (cycle, worker_idle_at_2_1)
    };
    assert_eq!(cycle_after_a_move(false), (1, false), "one cycle per step");
    assert_eq!(
        cycle_after_a_move(true),
        (10, true),
        "the step ends when the move (moveTime 10) is done and the worker can move again"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `skip_busy` with no host slot (bots against bots) keeps one cycle per step.
#[test]
fn skip_busy_without_host_slots_keeps_a_cycle_per_step() {
    play_to_max_cycles(r#","skip_busy":true"#);
}

#[test]
fn conformance() {
    bot_host_conformance::check(
        &bot_host_sdk::Direct::<MicroRts>::new(),
        &bot_host_conformance::Settings::default(),
    )
    .assert_passed();
}

/// Steps env 0 of `cfg` until its game ends (at most 600 steps), with host rows from
/// `rows(step, pool)`; returns per step the events and what player 0 took.
fn record(
    cfg: &str,
    seed: u64,
    mut rows: impl FnMut(usize, &DirectPool<MicroRts>) -> Vec<i32>,
) -> (Vec<Vec<Event>>, Vec<Vec<i32>>) {
    let mut pool = DirectPool::<MicroRts>::new(cfg, 1).unwrap();
    pool.reset(&[0], &[seed]).unwrap();
    let (mut events, mut taken) = (Vec::new(), Vec::new());
    for step in 0..600 {
        let acts = rows(step, &pool);
        pool.step(&[0], &acts).unwrap();
        events.push(pool.env_events(0).to_vec());
        taken.push(pool.taken(0, 0).to_vec());
        if pool.is_done(0) {
            break;
        }
    }
    (events, taken)
}

/// A bot's `taken` row is the GridNet row a host agent would send: fed back as a host slot's
/// actions it replays the bot's game; and a host slot delegating to the same bot as its
/// stand-in plays that game too, reporting the same rows.
#[test]
fn bot_rows_replay_as_host_rows_and_stand_ins_play_as_the_bot() {
    for bot in ["workerrush", "lightrush", "randombiased", "defender"] {
        let own = format!(r#"{{"players":["{bot}","host"],"options":{{"max_cycles":600}}}}"#);
        let (ev_bot, rows) = record(&own, 3, |_, p| vec![0; p.action_buffer_len()]);
        assert!(
            rows.iter().flatten().any(|&a| a != 0),
            "{bot} reported no order"
        );
        let hosts = r#"{"players":["host","host"],"options":{"max_cycles":600}}"#;
        let (ev_host, again) = record(hosts, 3, |step, p| {
            let mut a = rows[step].clone();
            a.resize(p.action_buffer_len(), 0);
            a
        });
        assert_eq!(ev_host, ev_bot, "{bot}: its rows replayed as host rows");
        assert_eq!(again, rows);
        let stood = format!(
            r#"{{"players":["host","host"],"stand_ins":["{bot}",null],"options":{{"max_cycles":600}}}}"#
        );
        let (ev_stood, rows_stood) = record(&stood, 3, |_, p| {
            let mut a = vec![0; p.action_buffer_len()];
            a[0] = bot_host_sdk::ACTION_DELEGATE;
            a
        });
        assert_eq!(ev_stood, ev_bot, "{bot} as a stand-in");
        assert_eq!(rows_stood, rows, "{bot} as a stand-in");
    }
}
