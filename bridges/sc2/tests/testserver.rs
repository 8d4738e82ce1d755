//! The bridge against the Python SC2 test server (genuine SC2 API bytes from Blizzard's
//! `s2clientprotocol` classes): whole games through the real `bot-host` binary, ladder mode
//! under the proxy's rules, and every failure mode ending in a clear error.

mod common;

use std::time::Duration;

use bot_host_sdk::{DirectPool, event_kind};
use common::{TestServer, run_host};
use sc2::Sc2;
use sc2::client::Client;
use sc2::proto::{RequestPing, RequestStep, request, response};

fn pool(options: serde_json::Value) -> DirectPool<Sc2> {
    let config = serde_json::json!({ "players": ["scripted", "external"], "options": options });
    DirectPool::<Sc2>::new(&config.to_string(), 1).expect("pool")
}

/// Step until the episode ends (or `limit` steps); the number of steps taken.
fn play_out(p: &mut DirectPool<Sc2>, limit: usize) -> Result<usize, String> {
    let actions = vec![0; p.action_buffer_len()];
    for i in 1..=limit {
        p.step(&[0], &actions).map_err(|e| e.0)?;
        if p.terminated[0] != 0 || p.truncated[0] != 0 {
            return Ok(i);
        }
    }
    Ok(limit)
}

/// Protects the whole local lifecycle through the real host: `bot-host --plugin sc2
/// --connect` creates, joins, plays the scripted MoveToBeacon baseline to the game's end.
#[test]
fn bot_host_plays_a_local_game_against_the_test_server() {
    let server = TestServer::start(&["--game-loops", "400"]);
    let addr = server.addr();
    let (ok, out, err) = run_host(
        &[
            "--plugin",
            "sc2",
            "--connect",
            &addr,
            "--map",
            "MoveToBeacon",
            "--agent",
            "scripted",
            "--episodes",
            "1",
            "--json",
        ],
        &[],
    );
    assert!(ok, "bot-host failed:\n{out}\n{err}");
    assert!(out.contains("\"episodes\":1"), "summary: {out}");
    let reqs = server.requests();
    for want in [
        "ping",
        "create_game",
        "join_game",
        "game_info",
        "data",
        "action",
        "step",
    ] {
        assert!(reqs.iter().any(|r| r == want), "no `{want}` in {reqs:?}");
    }
    let log = server.log_lines();
    let created = log
        .iter()
        .find(|v| v.get("created").is_some())
        .expect("created");
    assert_eq!(created["created"], "mini_games/MoveToBeacon.SC2Map");
    assert_eq!(
        created["computer"], false,
        "mini-games have no computer player"
    );
    assert_eq!(reqs.last().map(String::as_str), Some("observation"));
}

/// Protects the reward (change in score) and the GAME_OVER event of a local game with a
/// computer opponent: the scripted bot's attack kills the enemy -> victory for slot 0.
#[test]
fn a_melee_game_ends_with_game_over_and_the_winner() {
    let server = TestServer::start(&["--game-loops", "2000"]);
    let mut p = pool(serde_json::json!({
        "connect": server.addr(), "map": "Melee/Test.SC2Map", "timeout_ms": 5000
    }));
    p.reset(&[0], &[3]).expect("reset");
    let actions = vec![0; p.action_buffer_len()];
    let mut over = None;
    for _ in 0..300 {
        p.step(&[0], &actions).expect("step");
        if let Some(e) = p
            .env_events(0)
            .iter()
            .find(|e| e.kind == event_kind::GAME_OVER)
        {
            over = Some(*e);
            break;
        }
    }
    let over = over.expect("the game ended");
    assert_eq!(over.player, 0, "slot 0 (ours) won");
    assert_eq!(p.terminated[0], 1);
    let log = server.log_lines();
    let created = log
        .iter()
        .find(|v| v.get("created").is_some())
        .expect("created");
    assert_eq!(created["computer"], true);
    assert_eq!(
        created["seed"], 3,
        "the reset seed is the game's random_seed"
    );
    let err = p.step(&[0], &actions).expect_err("step after the end");
    assert!(err.0.contains("reset it first"), "{err}");
    p.reset(&[0], &[4])
        .expect("a second game on the same server");
}

/// Protects ladder mode under the AI Arena proxy's rules: connect to GamePort, only ping and
/// join_game before joining, ports from StartPort, no create_game, no leave/quit surrender.
#[test]
fn bot_host_plays_a_ladder_game_under_the_proxy_rules() {
    let start_port = "5000";
    let server = TestServer::start(&[
        "--ladder",
        "--start-port",
        start_port,
        "--game-loops",
        "200",
    ]);
    let port = server.port.to_string();
    let (ok, out, err) = run_host(
        &[
            "--plugin",
            "sc2",
            "--agent",
            "scripted",
            "--episodes",
            "1",
            "--LadderServer",
            "127.0.0.1",
            "--GamePort",
            &port,
            "--StartPort",
            start_port,
            "--OpponentId",
            "abc",
        ],
        &[],
    );
    assert!(ok, "bot-host failed:\n{out}\n{err}");
    let log = server.log_lines();
    assert!(
        log.iter().any(|v| v.get("joined").is_some()),
        "never joined: {log:?}"
    );
    let bad: Vec<_> = log
        .iter()
        .filter(|v| v.get("violation").is_some() || v.get("surrender").is_some())
        .collect();
    assert!(bad.is_empty(), "proxy rules broken: {bad:?}");
    let reqs = server.requests();
    assert_eq!(&reqs[..2], ["ping", "join_game"], "{reqs:?}");
    assert!(!reqs.iter().any(|r| r == "create_game"));
}

/// Protects the refusal path: a request the game refuses in its state is an error naming the
/// request and the game's message, and the connection stays usable.
#[test]
fn a_request_in_the_wrong_state_is_a_clear_error() {
    let server = TestServer::start(&[]);
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");
    rt.block_on(async {
        let mut c = Client::connect(&server.addr(), Duration::from_secs(5))
            .await
            .expect("connect");
        let err = c
            .request(request::Request::Step(RequestStep { count: Some(1) }))
            .await
            .expect_err("step before any game");
        assert!(err.0.contains("request `step`"), "{err}");
        assert!(err.0.contains("not valid in state launched"), "{err}");
        assert!(err.0.contains(&server.addr()), "{err}");
        let pong = c.request(request::Request::Ping(RequestPing {})).await;
        assert!(matches!(pong, Ok(response::Response::Ping(_))), "{pong:?}");
    });
}

fn fault_error(fault: &str, on: &str, at: &str) -> String {
    let server = TestServer::start(&["--fault", fault, "--fault-on", on, "--fault-at", at]);
    let mut p = pool(serde_json::json!({ "connect": server.addr(), "timeout_ms": 1500 }));
    p.reset(&[0], &[1]).expect("reset");
    let err = play_out(&mut p, 100).expect_err("the fault surfaces as an error");
    assert!(err.contains(&server.addr()), "names the server: {err}");
    assert!(
        err.contains(&format!("request `{on}`")),
        "names the request: {err}"
    );
    // The pool stays usable: the next call is an error, not a hang or a panic.
    let actions = vec![0; p.action_buffer_len()];
    assert!(p.step(&[0], &actions).is_err());
    err
}

/// Protects against a crash mid-game: a dropped connection is an error, never a hang.
#[test]
fn a_dropped_connection_is_a_clear_error() {
    let err = fault_error("drop", "observation", "4");
    assert!(
        err.contains("closed") || err.contains("connection"),
        "{err}"
    );
}

/// Protects the decoder: bytes that are not a Response are a malformed-frame error.
#[test]
fn a_malformed_frame_is_a_clear_error() {
    let err = fault_error("malformed", "step", "2");
    assert!(err.contains("malformed frame"), "{err}");
}

/// Protects the frame-kind check: a text frame where a binary Response belongs is an error.
#[test]
fn a_text_frame_is_a_clear_error() {
    let err = fault_error("text", "observation", "3");
    assert!(err.contains("malformed frame: a text message"), "{err}");
}

/// Protects the per-request timeout: a server that never answers ends in an error saying
/// how long it waited (option timeout_ms).
#[test]
fn a_silent_server_times_out_with_a_clear_error() {
    let err = fault_error("silent", "step", "2");
    assert!(err.contains("no answer within 1500 ms"), "{err}");
}

/// Protects realtime pacing: no `step` requests; each env step waits for the game loop
/// step_mul later through observation{game_loop}.
#[test]
fn realtime_mode_paces_with_observation_game_loop() {
    let server = TestServer::start(&["--speed", "20", "--game-loops", "160"]);
    let mut p = pool(serde_json::json!({
        "connect": server.addr(), "realtime": true, "step_mul": 16, "timeout_ms": 5000
    }));
    p.reset(&[0], &[1]).expect("reset");
    let steps = play_out(&mut p, 100).expect("a realtime game");
    assert!(steps <= 11, "{steps} steps of 16 loops for a 160-loop game");
    assert_eq!(p.terminated[0], 1);
    let reqs = server.requests();
    assert!(!reqs.iter().any(|r| r == "step"), "{reqs:?}");
    let log = server.log_lines();
    assert!(log.iter().any(|v| v["realtime"] == true));
}

/// Protects the raw interface: raw unit commands move the Marine to the beacon.
#[test]
fn raw_interface_scores_on_move_to_beacon() {
    let server = TestServer::start(&["--game-loops", "600"]);
    let mut p = pool(serde_json::json!({
        "connect": server.addr(), "interface": "raw", "resolution": 32, "timeout_ms": 5000
    }));
    p.reset(&[0], &[5]).expect("reset");
    play_out(&mut p, 200).expect("a raw game");
    let over = p
        .env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .copied()
        .expect("game over");
    assert!(
        over.value > 0.0,
        "the scripted bot reached beacons: score {}",
        over.value
    );
}

/// Protects the launch path's error: without SC2 and without --connect the error says where
/// it looked and how to point at an installation.
#[test]
fn without_sc2_the_error_says_where_it_looked() {
    let empty = std::env::temp_dir().join(format!("sc2-nohome-{}", std::process::id()));
    std::fs::create_dir_all(&empty).expect("dir");
    let home = empty.display().to_string();
    let (ok, out, err) = run_host(
        &["--plugin", "sc2", "--agent", "scripted", "--episodes", "1"],
        &[("HOME", &home), ("SC2PATH", "/nonexistent/sc2")],
    );
    assert!(!ok, "must fail: {out}");
    assert!(err.contains("/nonexistent/sc2/Versions"), "{err}");
    assert!(
        err.contains(&format!("{home}/StarCraftII/Versions")),
        "{err}"
    );
    assert!(
        err.contains("SC2PATH") && err.contains("--connect"),
        "{err}"
    );
}

/// The final score (GAME_OVER value) of one episode of `bot` on `map` against a fresh server.
fn final_score(bot: &str, map: &str, seed: u64) -> f32 {
    let server = TestServer::start(&["--game-loops", "960"]);
    let config = serde_json::json!({
        "players": [bot, "external"],
        "options": { "connect": server.addr(), "map": map, "timeout_ms": 5000 }
    });
    let mut p = DirectPool::<Sc2>::new(&config.to_string(), 1).expect("pool");
    p.reset(&[0], &[seed]).expect("reset");
    play_out(&mut p, 200).expect("a game");
    p.env_events(0)
        .iter()
        .find(|e| e.kind == event_kind::GAME_OVER)
        .map(|e| e.value)
        .expect("game over")
}

/// Protects the scripted baselines: on MoveToBeacon and CollectMineralShards (test-server
/// simulations of them) `scripted` scores, and beats `noop` and `random` over fixed seeds.
#[test]
fn scripted_baselines_beat_noop_and_random() {
    for map in ["MoveToBeacon", "CollectMineralShards"] {
        for seed in [1, 2] {
            let scripted = final_score("scripted", map, seed);
            let noop = final_score("noop", map, seed);
            let random = final_score("random", map, seed);
            eprintln!("{map} seed {seed}: scripted {scripted}, noop {noop}, random {random}");
            assert!(
                scripted >= 3.0,
                "{map} seed {seed}: scripted scored {scripted}"
            );
            assert!(
                scripted > noop && scripted > random,
                "{map} seed {seed}: {scripted} vs noop {noop}, random {random}"
            );
        }
    }
}

/// Protects determinism: the same seed gives the same trajectory (observations, masks,
/// rewards) on two fresh servers; a host-driven slot with fixed actions.
#[test]
fn same_seed_same_trajectory() {
    let run = |seed: u64| {
        let server = TestServer::start(&["--game-loops", "160"]);
        let config = serde_json::json!({
            "players": ["host", "external"],
            "options": { "connect": server.addr(), "resolution": 16, "timeout_ms": 5000 }
        });
        let mut p = DirectPool::<Sc2>::new(&config.to_string(), 1).expect("pool");
        p.reset(&[0], &[seed]).expect("reset");
        let mut trace = vec![(p.planes_u8.clone(), p.mask.clone(), 0.0f32)];
        for i in 0..30 {
            let a = if i == 0 {
                [1, 0, 0, 0, 0]
            } else {
                [2, (i * 3) % 16, (i * 5) % 16, 0, 0]
            };
            p.step(&[0], &a).expect("step");
            trace.push((p.planes_u8.clone(), p.mask.clone(), p.reward[0]));
            if p.terminated[0] != 0 || p.truncated[0] != 0 {
                break;
            }
        }
        trace
    };
    let a = run(11);
    assert_eq!(a, run(11));
    assert!(a.len() > 10);
}

/// Protects the launch path: the bridge finds `$SC2PATH/Versions/Base<newest>/SC2_x64`, starts
/// it with -listen/-port/-dataDir/-tempDir, retries until it answers, plays, and quits it.
/// The "game" is a stand-in script that runs the test server on the port it is given.
#[test]
fn launches_the_newest_build_from_sc2path_and_quits_it() {
    let root = std::env::temp_dir().join(format!("sc2-fake-install-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("Versions/Base70000")).expect("dir");
    let base = root.join("Versions/Base75689");
    std::fs::create_dir_all(&base).expect("dir");
    let args_file = root.join("args.txt");
    let script = format!(
        "#!/bin/sh\necho \"$@\" > {args}\nwhile [ $# -gt 0 ]; do [ \"$1\" = -port ] && PORT=$2; shift; done\n\
         sleep 1\nPROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION=python exec {py} {server} --port $PORT\n",
        args = args_file.display(),
        py = common::python().display(),
        server = concat!(env!("CARGO_MANIFEST_DIR"), "/testserver/sc2_test_server.py"),
    );
    let exe = base.join("SC2_x64");
    std::fs::write(&exe, script).expect("script");
    let chmod = std::process::Command::new("chmod")
        .arg("+x")
        .arg(&exe)
        .status()
        .expect("chmod");
    assert!(chmod.success());
    let (ok, out, err) = run_host(
        &[
            "--plugin",
            "sc2",
            "--agent",
            "scripted",
            "--episodes",
            "1",
            "--map",
            "MoveToBeacon",
        ],
        &[("SC2PATH", &root.display().to_string())],
    );
    assert!(ok, "bot-host failed:\n{out}\n{err}");
    let args = std::fs::read_to_string(&args_file).expect("the game was started");
    assert!(args.starts_with("-listen 127.0.0.1 -port "), "{args}");
    assert!(
        args.contains(&format!("-dataDir {}", root.display())),
        "{args}"
    );
    assert!(args.contains("-tempDir "), "{args}");
    let _ = std::fs::remove_dir_all(&root);
}

/// Documents (and protects the message of) `bot-host check` against a server: its 4-env pool
/// cannot share one SC2 client connection, so `create` fails with a clear reason.
#[test]
fn bot_host_check_explains_why_it_cannot_pool_a_server() {
    let server = TestServer::start(&[]);
    let option = format!("connect={}", server.addr());
    let (ok, out, err) = run_host(&["check", "--plugin", "sc2", "--option", &option], &[]);
    assert!(!ok, "check cannot pass against one server: {out}");
    assert!(out.contains("ok   describe"), "{out}");
    assert!(out.contains("exactly 1 env"), "{out}\n{err}");
}

/// Protects create_game's error report: a refused map names the map and the game's error.
#[test]
fn a_refused_map_is_named_with_the_games_error() {
    let server = TestServer::start(&[]);
    let mut p = pool(serde_json::json!({ "connect": server.addr(), "map": "NoSuchMap" }));
    let err = p
        .reset(&[0], &[1])
        .expect_err("the server refuses the map")
        .0;
    assert!(
        err.contains("map `NoSuchMap`") && err.contains("InvalidMapPath"),
        "{err}"
    );
}

/// Protects the version check: a configured data_version the game does not report fails loudly.
#[test]
fn a_missing_data_version_fails_loudly() {
    let server = TestServer::start(&[]);
    let mut p = pool(serde_json::json!({ "connect": server.addr(), "data_version": "ABC" }));
    let err = p.reset(&[0], &[1]).expect_err("version mismatch").0;
    assert!(
        err.contains("data_version=ABC") && err.contains("B89B5D6FA7CBF6452E721311BFBC6CB2"),
        "{err}"
    );
}

/// Plays 40 steps of MoveToBeacon on a fresh server with `config` (sending `row` as the host's
/// action row, if there is a host slot); per step, the events and what slot 0 took.
fn record_taken(
    config: serde_json::Value,
    row: &[i32],
) -> (Vec<Vec<bot_host_sdk::Event>>, Vec<Vec<i32>>) {
    let server = TestServer::start(&["--game-loops", "2000"]);
    let mut config = config;
    config["options"] = serde_json::json!({ "connect": server.addr(), "timeout_ms": 5000 });
    let mut p = DirectPool::<Sc2>::new(&config.to_string(), 1).expect("pool");
    p.reset(&[0], &[5]).expect("reset");
    let actions: Vec<i32> = row.iter().copied().take(p.action_buffer_len()).collect();
    let (mut events, mut taken) = (Vec::new(), Vec::new());
    for _ in 0..40 {
        p.step(&[0], &actions).expect("step");
        events.push(p.env_events(0).to_vec());
        taken.push(p.taken(0, 0).to_vec());
        assert_eq!(p.taken(0, 1), [-1; 5], "the game's side is unknown");
        if p.is_done(0) {
            break;
        }
    }
    (events, taken)
}

/// Protects `taken` and stand-ins: the scripted bot reports the host row it chose, and a host
/// slot that delegates every step to `scripted` as its stand-in plays the same game.
#[test]
fn a_stand_in_plays_as_its_bot_and_taken_reports_the_rows() {
    let (ev_bot, rows) = record_taken(
        serde_json::json!({ "players": ["scripted", "external"] }),
        &[],
    );
    assert!(rows.iter().all(|r| r[0] >= 0), "{rows:?}");
    assert!(rows.iter().any(|r| r[0] != 0), "scripted only sent no_op");
    let (ev_stood, rows_stood) = record_taken(
        serde_json::json!({
            "players": ["host", "external"], "stand_ins": ["scripted", null]
        }),
        &[bot_host_sdk::ACTION_DELEGATE, 0, 0, 0, 0],
    );
    assert_eq!(rows_stood, rows);
    assert_eq!(ev_stood, ev_bot);
    // A host row that was sent is reported as sent.
    let (_, host_rows) = record_taken(
        serde_json::json!({ "players": ["host", "external"] }),
        &[0, 1, 2, 3, 4],
    );
    assert!(
        host_rows.iter().all(|r| r == &[0, 1, 2, 3, 4]),
        "{host_rows:?}"
    );
}
