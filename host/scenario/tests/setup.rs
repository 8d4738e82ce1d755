//! Setup and plumbing: `on_init` and `cfg`, `scenario.info`, binding, the observation view,
//! error positions, validation, threads.

mod common;

use bot_host_scenario::{BridgeSetup, ErrorKind, Limits, Scenario, validate};
use common::*;

#[test]
fn on_init_sets_map_opponent_seat_and_flags() {
    let mut s = load(
        "function on_init(cfg)\n\
           assert(cfg.options.keep == 'me')\n\
           cfg.map = '12x11'\n\
           cfg.opponent = 'expert'\n\
           cfg.agent_seat = 1\n\
           cfg.options.rules = 'head'\n\
           cfg.options.tick_limit = 6000 / 2\n\
           cfg.options.scale = 0.5\n\
           cfg.options.list = {1, 2}\n\
         end",
    )
    .unwrap();
    let mut setup = BridgeSetup::default();
    setup.options.insert("keep".into(), "me".into());
    s.configure(&mut setup).unwrap();
    assert_eq!(setup.map.as_deref(), Some("12x11"));
    assert_eq!(setup.opponent.as_deref(), Some("expert"));
    assert_eq!(setup.agent_seat, Some(1));
    let o = serde_json::Value::Object(setup.options);
    assert_eq!(
        o,
        serde_json::json!({"keep": "me", "rules": "head", "tick_limit": 3000, "scale": 0.5, "list": [1, 2]})
    );
}

#[test]
fn bad_cfg_fields_are_named() {
    for (code, text) in [
        (
            "cfg.opponents = 'x'",
            "cfg: unknown field `opponents` (known: map, options, opponent, agent_seat)",
        ),
        (
            "cfg.options.f = print",
            "cfg.options.f: a function cannot be a bridge option",
        ),
        (
            "cfg.agent_seat = -1",
            "cfg.agent_seat must be a 0-based player slot",
        ),
        (
            "cfg.map = 3",
            "cfg.map must be a string or nil, got integer",
        ),
    ] {
        let mut s = load(&format!("function on_init(cfg)\n  {code}\nend")).unwrap();
        let e = s.configure(&mut BridgeSetup::default()).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Api);
        assert_has(&e.to_string(), "s.lua:2: in hook on_init: ");
        assert_has(&e.to_string(), text);
    }
}

#[test]
fn the_observation_view_reads_the_rows() {
    let path = write(
        "s.lua",
        "scenario.info{name = 't', bridge = 'testbridge', api = 1, planes = true}\n\
         function reward(obs)\n\
           assert(obs.slot_count == 1 and obs.vector_len == 20 and obs.env == 0)\n\
           assert(obs.channels == 18 and obs.height == 11 and obs.width == 30)\n\
           assert(obs:vector_named('gold') == obs:vector(spec.vector_index.gold))\n\
           assert(obs:plane_named('p2', 11, 30) == obs:plane(3, 11, 30))\n\
           return obs:vector(3) + obs:plane(3, 11, 30) * 100 + obs.step * 1000\n\
         end",
    );
    let mut s = Scenario::load(&path, Limits::default()).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    rows.vector[2] = 0.5;
    rows.planes[2 * 11 * 30 + 10 * 30 + 29] = 1;
    rows.step = 2;
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [2100.5]);
}

#[test]
fn view_misuse_is_a_clear_error() {
    let e = hook_error("return obs:plane(1, 1, 1)");
    assert_has(&e, "add `planes = true` to its scenario.info{...}");
    let e = hook_error("return obs:vector(21)");
    assert_has(&e, "obs:vector: index 21 out of range 1..20");
    let e = hook_error("return obs:vector_named('gld')");
    assert_has(
        &e,
        "obs:vector_named(\"gld\"): no such name (known: f1, f10",
    );
    let e = hook_error("return obs:vector(1, 2)");
    assert_has(&e, "obs:vector: slot: index 2 out of range 1..1");
}

#[test]
fn errors_name_file_line_and_hook() {
    let mut s = ready("local x = 1\nfunction on_tick(obs)\n  error('boom')\nend");
    let e = Rows::new(&spec()).step(&mut s, 0).unwrap_err();
    assert_eq!(e.line, Some(4));
    assert_eq!(e.hook, "on_tick");
    assert!(e.file.ends_with("s.lua"));
    assert!(
        e.to_string().ends_with("s.lua:4: in hook on_tick: boom"),
        "{e}"
    );
    let e = load_error("local x = = 1");
    assert_has(&e, "s.lua:2: in hook load: ");
    assert_has(&e, "unexpected symbol near '='");
}

#[test]
fn scenario_info_is_checked() {
    let bad = |src: &str| {
        Scenario::load(&write("s.lua", src), Limits::default())
            .unwrap_err()
            .to_string()
    };
    assert_has(
        &bad("local x = 1"),
        "in hook load: the file never calls scenario.info{",
    );
    assert_has(
        &bad("scenario.info{name = 'a', bridge = 'b', api = 2}"),
        "api = 2 is not supported (this host implements api = 1)",
    );
    assert_has(
        &bad("scenario.info{name = 'a', bridge = 'b'}"),
        "`api` is missing",
    );
    assert_has(
        &bad("scenario.info{name = 'a', api = 1}"),
        "`bridge` is missing or empty",
    );
    assert_has(
        &bad("scenario.info{name = 'a', bridge = 'b', api = 1, plane = true}"),
        "unknown field `plane` (known: name, bridge, api, description, planes)",
    );
    assert_has(
        &bad(
            "scenario.info{name='a', bridge='b', api=1}\nscenario.info{name='a', bridge='b', api=1}",
        ),
        "s.lua:2: in hook load: scenario.info{...} was called twice",
    );
    assert_has(
        &bad(&scenario("reward = 3")),
        "`reward` must be a function (it is a hook), got integer",
    );
    let mut s = load("function reward() scenario.info{name='x', bridge='y', api=1} end").unwrap();
    s.bind(&spec(), 1).unwrap();
    let e = Rows::new(&spec()).step(&mut s, 0).unwrap_err();
    assert_has(&e.to_string(), "may only be called while the file loads");
}

#[test]
fn binding_to_another_bridge_is_refused() {
    let mut s = load("").unwrap();
    let mut other = spec();
    other.name = "deeprts".into();
    let e = s.bind(&other, 1).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Binding);
    assert_has(
        &e.to_string(),
        "written for bridge `testbridge`, but the pool is `deeprts`",
    );
}

#[test]
fn a_scenario_without_step_hooks_costs_nothing() {
    let mut s = load("function on_init(cfg) cfg.map = 'x' end\nfunction on_reset() end").unwrap();
    assert!(!s.has_hooks());
    // Not even bound: after_step returns before looking at anything.
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 5).unwrap();
    assert_eq!(s.hook_names(), ["on_init", "on_reset"]);
}

#[test]
fn validate_runs_every_hook_once_without_a_game() {
    let path = write(
        "s.lua",
        &scenario(
            "function on_init(cfg) cfg.map = '12x11' end\n\
             on_event(kind.HAZARD_TOUCHED, function(e) storage.hits = 1 end)\n\
             function cost() return storage.hits end\n\
             function terminate() print('checked') return false, false end",
        ),
    );
    let v = validate(
        &path,
        Limits::default(),
        BridgeSetup::default(),
        |info, setup| {
            assert_eq!(info.bridge, "testbridge");
            assert_eq!(setup.map.as_deref(), Some("12x11"));
            Ok(spec())
        },
    )
    .unwrap();
    assert_eq!(
        v.hooks,
        ["on_init", "cost", "terminate", "on_event(HAZARD_TOUCHED)"]
    );
    assert_eq!(v.cost, [1.0]);
    assert_eq!(v.log, ["checked"]);
    let e = validate(&path, Limits::default(), BridgeSetup::default(), |_, _| {
        Err("no such bridge".into())
    })
    .unwrap_err();
    assert_has(&e.to_string(), "in hook bind: no such bridge");
}

#[test]
fn a_scenario_moves_to_a_worker_thread() {
    let mut s = ready("function reward(obs) return obs.env + 1 end");
    let rows = std::thread::spawn(move || {
        let mut rows = Rows::new(&spec());
        rows.step(&mut s, 0).unwrap();
        rows
    })
    .join()
    .unwrap();
    assert_eq!(rows.reward, [1.0]);
}

#[test]
fn rows_that_do_not_fit_the_spec_are_refused() {
    let mut s = ready("function reward() return 1 end");
    let mut rows = Rows::new(&spec());
    rows.vector.pop();
    let e = rows.step(&mut s, 0).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Binding);
    assert_has(
        &e.to_string(),
        "in hook after_step: the step rows do not fit the bound spec",
    );
    let e = Rows::new(&spec()).step(&mut s, 3).unwrap_err();
    assert_has(&e.to_string(), "env 3 is out of range: the pool has 1 envs");
}
