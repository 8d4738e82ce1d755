//! Every refusal the sandbox promises: a clear error naming file, line and hook, no crash.

mod common;

use bot_host_scenario::{Limits, Scenario};
use common::*;

/// The error of `code` in a `reward` hook must be at `s.lua:<line>` in hook `reward`.
fn refused(code: &str, text: &str) -> String {
    let e = hook_error(code);
    assert_has(&e, "s.lua:3: in hook reward: ");
    assert_has(&e, text);
    e
}

#[test]
fn io_open_is_refused() {
    refused(
        r#"local f = io.open("/etc/passwd")"#,
        "attempt to index a nil value (global 'io')",
    );
}

#[test]
fn os_execute_is_refused() {
    refused(
        r#"os.execute("touch /tmp/pwned")"#,
        "attempt to index a nil value (global 'os')",
    );
}

#[test]
fn no_clock_and_no_file_loaders() {
    refused("return os.time()", "global 'os'");
    refused(
        r#"dofile("/etc/passwd")"#,
        "attempt to call a nil value (global 'dofile')",
    );
    refused(
        r#"loadfile("/etc/passwd")"#,
        "attempt to call a nil value (global 'loadfile')",
    );
    refused("collectgarbage()", "global 'collectgarbage'");
    refused("return package.loaded", "global 'package'");
}

#[test]
fn debug_sethook_is_refused() {
    refused(
        "debug.sethook()",
        "attempt to index a nil value (global 'debug')",
    );
}

#[test]
fn require_outside_the_scenario_folder_is_refused() {
    refused(
        r#"require("../secret")"#,
        "refused: a module name is letters, digits",
    );
    refused(
        r#"require("/etc/passwd")"#,
        "refused: a module name is letters, digits",
    );
    refused(r#"require("os")"#, "no module os.lua next to the scenario");
    refused(r#"require("a.b")"#, "no `.`, `/` or `..`");
}

#[cfg(unix)]
#[test]
fn require_through_a_symlink_out_of_the_folder_is_refused() {
    let outside = write("secret.lua", "return 42");
    let path = write(
        "s.lua",
        &scenario("function reward() return require('link') end"),
    );
    std::os::unix::fs::symlink(&outside, path.with_file_name("link.lua")).unwrap();
    let mut s = Scenario::load(&path, Limits::default()).unwrap();
    s.bind(&spec(), 1).unwrap();
    let e = Rows::new(&spec()).step(&mut s, 0).unwrap_err().to_string();
    assert_has(&e, "leads outside the scenario's folder");
}

#[test]
fn require_of_an_own_module_works_in_the_same_sandbox() {
    let path = write(
        "s.lua",
        &scenario(
            "local m = require('shaping')\nassert(require('shaping') == m)\n\
             function reward(obs) return m.bonus + (io == nil and 1 or 0) end",
        ),
    );
    std::fs::write(path.with_file_name("shaping.lua"), "return {bonus = 0.5}").unwrap();
    let mut s = Scenario::load(&path, Limits::default()).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [1.5]);
}

#[test]
fn errors_in_a_module_name_the_module_file() {
    let path = write("s.lua", &scenario("require('broken')"));
    std::fs::write(
        path.with_file_name("broken.lua"),
        "local x = 1\nerror('boom')",
    )
    .unwrap();
    let e = Scenario::load(&path, Limits::default()).unwrap_err();
    assert_eq!(e.file, path.with_file_name("broken.lua"));
    assert_eq!(e.line, Some(2));
    assert_eq!(e.hook, "load");
    assert_has(&e.to_string(), "broken.lua:2: in hook load: boom");
}

#[test]
fn load_of_a_binary_chunk_is_refused() {
    refused(
        r#"local f = load("\27Lua\84\0\25\147\13\10\26\10")"#,
        "load: binary chunks are not allowed in scenarios",
    );
    refused(
        r#"load("return 1", "x", "b")"#,
        "load: mode \"b\" is not allowed",
    );
    refused(
        "return string.dump(reward)",
        "attempt to call a nil value (field 'dump')",
    );
    refused(
        "return (''):dump()",
        "attempt to call a nil value (method 'dump')",
    );
}

#[test]
fn a_binary_scenario_file_is_refused() {
    let path = common::folder("binary").join("s.lua");
    std::fs::write(&path, b"\x1bLua\x54\x00garbage").unwrap();
    let e = Scenario::load(&path, Limits::default()).unwrap_err();
    assert_has(&e.to_string(), "binary chunks are not allowed");
}

#[test]
fn load_of_text_runs_in_the_sandbox() {
    let mut s = ready("function reward() return load('return io == nil and 2 or 0')() end");
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [2.0]);
}

#[test]
fn the_string_metatable_cannot_be_changed() {
    refused(
        "getmetatable('').__index = {}",
        "attempt to index a boolean value",
    );
    refused(
        "setmetatable(string, {})",
        "cannot change a protected metatable",
    );
    refused(
        "string.upper = nil",
        "`string` is read-only (cannot set `upper`)",
    );
    refused(
        "rawset(string, 'upper', print)",
        "cannot rawset a read-only table",
    );
}

#[test]
fn shared_tables_and_views_cannot_be_changed() {
    refused(
        "setmetatable(math, {})",
        "cannot change a protected metatable",
    );
    refused(
        "math.random = function() return 4 end",
        "`math` is read-only",
    );
    refused("kind.GAME_OVER = 1", "`kind` is read-only");
    refused("spec.name = 'x'", "`spec` is read-only");
    refused("spec.players[1].name = 'x'", "read-only");
    refused(
        "setmetatable(obs, {})",
        "cannot change a protected metatable",
    );
    refused("obs.step = 3", "`obs` is read-only");
    refused("events[1] = 3", "`events` is read-only");
    refused("scenario.info = print", "`scenario` is read-only");
    refused(
        "assert(getmetatable(obs) == false); error('locked')",
        "locked",
    );
    refused("table.insert = nil", "`table` is read-only");
}

#[test]
fn finalizers_are_refused() {
    refused(
        "setmetatable({}, {__gc = function() end})",
        "__gc metamethods are not allowed",
    );
}

#[test]
fn another_scenarios_state_cannot_be_read() {
    let mut a = ready(
        "secret = 'a-global'\nstorage.secret = 'a-storage'\n\
         function reward() storage.count = (storage.count or 0) + 1 return 0 end",
    );
    let probe = "local seen = 0\n\
        if secret ~= nil then seen = seen + 1 end\n\
        if storage.secret ~= nil or storage.count ~= nil then seen = seen + 10 end\n\
        for k, v in pairs(_G) do if v == 'a-global' then seen = seen + 100 end end\n\
        if debug or package or io or os then seen = seen + 1000 end\n\
        return seen";
    let mut b = ready(&format!("function reward()\n{probe}\nend"));
    let mut rows = Rows::new(&spec());
    rows.step(&mut a, 0).unwrap();
    rows.step(&mut b, 0).unwrap();
    assert_eq!(rows.reward, [0.0], "scenario b saw scenario a's state");
    // And a still has its own.
    let mut check = ready("function reward() return 0 end");
    rows.step(&mut check, 0).unwrap();
    drop(a);
    rows.step(&mut b, 0).unwrap();
    assert_eq!(rows.reward, [0.0]);
}
