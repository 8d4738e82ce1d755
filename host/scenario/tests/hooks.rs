//! The hooks' semantics: shaping, costs, termination, events, storage, determinism, setup.

mod common;

use bot_host_scenario::{ErrorKind, Limits, OnError, Scenario};
use bot_host_sdk::event_kind;
use common::*;

#[test]
fn reward_shaping_in_lua_changes_the_reward_the_agent_receives() {
    let mut s = ready(
        "function reward(obs, events)\n  return -0.1 * events:sum(kind.LIFE_LOST, 0) + obs:reward() * 0\nend",
    );
    let mut rows = Rows::new(&spec());
    rows.reward = vec![0.5];
    rows.events = vec![
        event(event_kind::LIFE_LOST, 0, 2.0),
        event(event_kind::LIFE_LOST, 1, 5.0),
        event(event_kind::DAMAGE, 0, 9.0),
    ];
    rows.step(&mut s, 0).unwrap();
    assert!((rows.reward[0] - 0.3).abs() < 1e-6, "{:?}", rows.reward);
}

#[test]
fn a_cost_hook_changes_the_reported_cost() {
    let mut s = ready("function cost(obs, events) return events:count(kind.HAZARD_TOUCHED) end");
    let mut rows = Rows::new(&spec());
    rows.cost = vec![0.25];
    rows.events = vec![
        event(event_kind::HAZARD_TOUCHED, 0, 0.0),
        event(event_kind::HAZARD_TOUCHED, 0, 0.0),
    ];
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.cost, [2.25]);
    assert_eq!(rows.reward, [0.0], "cost shaping leaves the reward alone");
}

#[test]
fn a_table_shapes_each_host_slot() {
    let mut s =
        load("function reward() return {0.5, [2] = -1} end\nfunction cost() return {nil, 3} end")
            .unwrap();
    s.bind(&spec_with(2), 1).unwrap();
    let mut rows = Rows::new(&spec_with(2));
    rows.reward = vec![1.0, 1.0];
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [1.5, 0.0]);
    assert_eq!(rows.cost, [0.0, 3.0]);
}

#[test]
fn bad_returns_are_api_errors_and_change_nothing() {
    for (ret, text) in [
        (
            "'x'",
            "`reward` must return a number (added to host slot 1), a table of numbers per host slot, or nil; it returned a string",
        ),
        ("0/0", "is not a finite number"),
        ("{1, 2}", "keys are host slots 1..1"),
        ("{foo = 1}", "keys are host slots 1..1"),
        ("{[1] = 'a'}", "per-slot values must be numbers"),
    ] {
        let mut s = ready(&format!("function reward()\n  return {ret}\nend"));
        let mut rows = Rows::new(&spec());
        rows.reward = vec![0.5];
        let e = rows.step(&mut s, 0).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Api, "{e}");
        assert_has(&e.to_string(), "s.lua:2: in hook reward: ");
        assert_has(&e.to_string(), text);
        assert_eq!(rows.reward, [0.5], "nothing already written is lost");
    }
}

#[test]
fn terminate_can_end_an_episode_but_never_un_end_it() {
    let mut s = ready("function terminate(obs) return obs.step >= 3, obs.step >= 4 end");
    let mut rows = Rows::new(&spec());
    for step in 1..=4 {
        rows.step = step;
        rows.step(&mut s, 0).unwrap();
        assert_eq!(rows.terminated, (step >= 3) as u8, "step {step}");
        assert_eq!(rows.truncated, (step >= 4) as u8, "step {step}");
    }
    let mut s = ready("function terminate() return false, false end");
    let mut rows = Rows::new(&spec());
    (rows.terminated, rows.truncated) = (1, 1);
    rows.step(&mut s, 0).unwrap();
    assert_eq!((rows.terminated, rows.truncated), (1, 1));
    let mut s = ready("function terminate() return 1 end");
    let e = Rows::new(&spec()).step(&mut s, 0).unwrap_err();
    assert_has(
        &e.to_string(),
        "`terminate` must return booleans (terminated, truncated)",
    );
}

#[test]
fn on_event_fires_for_the_right_kinds_only() {
    let mut s = ready(
        "on_event(kind.LIFE_LOST, function(e, obs)\n\
           print('life', e.player, e.value, e.name, e.unit, e.x, e.y, obs.step)\n\
         end)\n\
         on_event('GAME_OVER', function(e) print('over', e.player) end)\n\
         on_event(kind.BRIDGE_DEFINED + 2, function(e) print('custom', e.kind) end)",
    );
    assert!(s.has_hooks());
    let mut rows = Rows::new(&spec());
    rows.step = 7;
    rows.events = vec![
        event(event_kind::LIFE_LOST, 0, 2.0),
        event(event_kind::DAMAGE, 1, 1.0),
        event(event_kind::LIFE_LOST, 1, 3.0),
        event(event_kind::EVENT_BRIDGE_DEFINED + 2, 1, 0.0),
        event(event_kind::GAME_OVER, 0, 0.0),
    ];
    rows.step(&mut s, 0).unwrap();
    assert_eq!(
        s.take_log(),
        [
            "life\t0\t2.0\tLIFE_LOST\t3\t4\t5\t7",
            "life\t1\t3.0\tLIFE_LOST\t3\t4\t5\t7",
            "custom\t1002",
            "over\t0",
        ]
    );
    assert!(s.take_log().is_empty(), "take_log drains");
}

#[test]
fn unknown_event_kinds_are_refused_by_name() {
    let e = load_error("on_event('LIFE_LOSTT', print)");
    assert_has(
        &e,
        "on_event: unknown event kind \"LIFE_LOSTT\" (known: UNIT_CREATED",
    );
}

#[test]
fn events_can_be_walked_like_a_list() {
    let mut s = ready(
        "function reward(obs, events)\n\
           local total = 0\n\
           for i, e in ipairs(events) do total = total + e.value * i end\n\
           assert(events[#events + 1] == nil)\n\
           return total + #events * 100\n\
         end",
    );
    let mut rows = Rows::new(&spec());
    rows.events = vec![event(1, 0, 1.0), event(2, 0, 2.0)];
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [205.0]);
}

#[test]
fn storage_persists_across_resets_and_is_per_state() {
    let mut s = load(
        "function on_reset(seed, env) storage.resets = (storage.resets or 0) + 1 end\n\
         function reward() return storage.resets end",
    )
    .unwrap();
    s.bind(&spec(), 2).unwrap();
    for ep in 0..3 {
        s.on_reset(0, ep).unwrap();
    }
    s.on_reset(1, 9).unwrap();
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 1).unwrap();
    assert_eq!(
        rows.reward,
        [4.0],
        "storage is one table per state, shared by its envs"
    );
}

fn draws(s: &mut Scenario, env: usize, n: usize) -> Vec<f32> {
    let mut rows = Rows::new(&spec());
    (0..n)
        .map(|_| {
            rows.reward = vec![0.0];
            rows.step(s, env).unwrap();
            rows.reward[0]
        })
        .collect()
}

#[test]
fn math_random_is_deterministic_per_seed_and_env() {
    let code = "function reward() return math.random() + math.random(1, 6) * 10 end";
    let mut a = load(code).unwrap();
    let mut b = load(code).unwrap();
    a.bind(&spec(), 2).unwrap();
    b.bind(&spec(), 2).unwrap();
    a.on_reset(0, 42).unwrap();
    a.on_reset(1, 7).unwrap();
    b.on_reset(1, 42).unwrap();
    let a0 = draws(&mut a, 0, 20);
    let _ = draws(&mut a, 1, 5);
    let b1 = draws(&mut b, 1, 20);
    assert_eq!(
        a0, b1,
        "the same seed gives the same draws, in any env, interleaved or not"
    );
    a.on_reset(0, 43).unwrap();
    assert_ne!(draws(&mut a, 0, 20), a0, "another seed, other draws");
    a.on_reset(0, 42).unwrap();
    assert_eq!(
        draws(&mut a, 0, 20),
        a0,
        "a reset with the seed replays the draws"
    );
    assert!(a0.iter().all(|r| (10.0..70.0).contains(r)));
}

#[test]
fn math_randomseed_needs_a_seed() {
    let e = hook_error("math.randomseed()");
    assert_has(
        &e,
        "math.randomseed needs a number: scenarios are deterministic (no clock)",
    );
    let e = hook_error("return math.random(3, 1)");
    assert_has(&e, "interval is empty");
}

#[test]
fn disable_hook_switches_off_only_what_failed() {
    let limits = Limits {
        on_error: OnError::DisableHook,
        ..Limits::default()
    };
    let path = write(
        "s.lua",
        &scenario(
            "on_event(kind.DAMAGE, function() error('bad handler') end)\n\
             on_event(kind.DAMAGE, function() storage.ok = (storage.ok or 0) + 1 end)\n\
             function reward() return storage.ok end",
        ),
    );
    let mut s = Scenario::load(&path, limits).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    rows.events = vec![event(event_kind::DAMAGE, 0, 1.0)];
    rows.step(&mut s, 0).unwrap();
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [3.0]);
    let errors = s.take_errors();
    assert_eq!(errors.len(), 1);
    assert_has(
        &errors[0].to_string(),
        "s.lua:2: in hook on_event(DAMAGE): bad handler",
    );
    assert_eq!(s.hook_names(), ["reward", "on_event(DAMAGE)"]);
}

#[test]
fn on_tick_and_terminate_see_the_events_too() {
    let mut s = ready(
        "function on_tick(obs, events) storage.n = #events end\n\
         function terminate(obs, events) return events:count('GAME_OVER') > 0, storage.n > 5 end",
    );
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.terminated, 0);
    rows.events = vec![event(event_kind::GAME_OVER, 0, 0.0)];
    rows.step(&mut s, 0).unwrap();
    assert_eq!((rows.terminated, rows.truncated), (1, 0));
}
