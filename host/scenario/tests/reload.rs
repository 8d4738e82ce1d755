//! Hot reload: a good file is swapped in (keeping storage), a bad one keeps the old running.

mod common;

use bot_host_scenario::{ErrorKind, Limits, Scenario};
use common::*;

fn bound(path: &std::path::Path) -> Scenario {
    let mut s = Scenario::load(path, Limits::default()).unwrap();
    s.bind(&spec(), 2).unwrap();
    s.on_reset(0, 1).unwrap();
    s
}

fn reward(s: &mut Scenario) -> f32 {
    let mut rows = Rows::new(&spec());
    rows.step(s, 0).unwrap();
    rows.reward[0]
}

#[test]
fn an_unchanged_file_is_not_reloaded() {
    let path = write("s.lua", &scenario("function reward() return 1 end"));
    let mut s = bound(&path);
    assert!(!s.reload_if_changed().unwrap());
    assert_eq!(reward(&mut s), 1.0);
}

#[test]
fn a_good_file_is_swapped_in_with_storage_kept() {
    let path = write(
        "s.lua",
        &scenario("storage.n = 10\nstorage.t = {a = {b = 'deep'}}\nfunction reward() return 1 end"),
    );
    let mut s = bound(&path);
    assert_eq!(reward(&mut s), 1.0);
    std::fs::write(
        &path,
        scenario(
            "function on_reload() print('reloaded', storage.t.a.b) end\n\
             function reward() storage.n = storage.n + 1 return storage.n end",
        ),
    )
    .unwrap();
    assert!(s.reload_if_changed().unwrap());
    assert_eq!(s.take_log(), ["reloaded\tdeep"]);
    assert_eq!(reward(&mut s), 11.0, "storage came over from the old state");
    assert_eq!(reward(&mut s), 12.0);
    assert!(!s.reload_if_changed().unwrap());
}

#[test]
fn a_bad_file_keeps_the_old_one_running() {
    let path = write("s.lua", &scenario("function reward() return 1 end"));
    let mut s = bound(&path);
    std::fs::write(
        &path,
        scenario("function reward() return 2 end\nlocal = broken"),
    )
    .unwrap();
    let e = s.reload_if_changed().unwrap_err();
    assert_eq!(e.kind, ErrorKind::Syntax);
    assert_has(&e.to_string(), "s.lua:3: in hook load: ");
    assert_eq!(reward(&mut s), 1.0, "the old state keeps running");
    assert!(
        !s.reload_if_changed().unwrap(),
        "a failed version is not retried"
    );
    std::fs::write(&path, scenario("function reward() return 3 end -- fixed")).unwrap();
    assert!(s.reload_if_changed().unwrap());
    assert_eq!(reward(&mut s), 3.0);
}

#[test]
fn a_file_failing_at_runtime_or_on_reload_is_not_swapped() {
    let path = write("s.lua", &scenario("function reward() return 1 end"));
    let mut s = bound(&path);
    std::fs::write(&path, scenario("while true do end")).unwrap();
    assert_eq!(
        s.reload_if_changed().unwrap_err().kind,
        ErrorKind::InstructionLimit
    );
    std::fs::write(&path, scenario("function on_reload() error('nope') end")).unwrap();
    assert_has(
        &s.reload_if_changed().unwrap_err().to_string(),
        "in hook on_reload: nope",
    );
    assert_eq!(reward(&mut s), 1.0);
}

#[test]
fn a_file_for_another_bridge_is_not_swapped() {
    let path = write("s.lua", &scenario("function reward() return 1 end"));
    let mut s = bound(&path);
    std::fs::write(
        &path,
        "scenario.info{name = 'x', bridge = 'deeprts', api = 1}\nfunction reward() return 2 end",
    )
    .unwrap();
    let e = s.reload_if_changed().unwrap_err();
    assert_eq!(e.kind, ErrorKind::Binding);
    assert_has(
        &e.to_string(),
        "for bridge `deeprts`, the running scenario for `testbridge`",
    );
    assert_eq!(reward(&mut s), 1.0);
}

#[test]
fn a_reload_keeps_the_random_streams() {
    let code = "function reward() return math.random(1, 1000000) end";
    let path = write("s.lua", &scenario(code));
    let mut a = bound(&path);
    let mut b = bound(&write("s.lua", &scenario(code)));
    let _ = (reward(&mut a), reward(&mut b));
    std::fs::write(&path, scenario(&format!("{code} -- edited"))).unwrap();
    assert!(a.reload_if_changed().unwrap());
    assert_eq!(
        reward(&mut a),
        reward(&mut b),
        "the draws go on where they were"
    );
}

#[test]
fn a_deleted_file_is_an_error_and_the_old_state_runs_on() {
    let path = write("s.lua", &scenario("function reward() return 1 end"));
    let mut s = bound(&path);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(s.reload_if_changed().unwrap_err().kind, ErrorKind::Io);
    assert_eq!(reward(&mut s), 1.0);
}
