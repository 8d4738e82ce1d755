//! The limits: instructions per hook call (also inside pcall and coroutines), memory per
//! state, and the C loops a script could otherwise spin without paying instructions.

mod common;

use bot_host_scenario::{ErrorKind, Limits, OnError, Scenario};
use common::*;

/// The error of `code` in a `reward` hook must be at `s.lua:3` in hook `reward`.
fn refused(code: &str, text: &str) -> String {
    let e = hook_error(code);
    assert_has(&e, "s.lua:3: in hook reward: ");
    assert_has(&e, text);
    e
}

#[test]
fn a_string_rep_memory_bomb_is_stopped() {
    let e = hook_error("local s = string.rep('x', 2^30)\nreturn #s");
    assert_has(
        &e,
        "in hook reward: memory limit exceeded (67108864 bytes per scenario state)",
    );
    let e = hook_error("local t = {}\nfor i = 1, 1e9 do t[i] = string.rep('y', 4096) .. i end");
    assert_has(&e, "memory limit exceeded");
}

#[test]
fn memory_is_usable_again_after_the_bomb() {
    let limits = Limits {
        on_error: OnError::DisableHook,
        ..Limits::default()
    };
    let path = write(
        "s.lua",
        &scenario(
            "function on_tick() local s = string.rep('x', 2^30) end\nfunction reward() return 1 end",
        ),
    );
    let mut s = Scenario::load(&path, limits).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    let errors = s.take_errors();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].kind, ErrorKind::MemoryLimit);
    assert_eq!(rows.reward, [1.0]);
}

#[test]
fn an_endless_loop_is_stopped() {
    let mut s =
        ready("function reward(obs, events)\n  local n = 0\n  while true do n = n + 1 end\nend");
    let e = Rows::new(&spec()).step(&mut s, 0).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InstructionLimit);
    assert_eq!(e.line, Some(4));
    assert_has(
        &e.to_string(),
        "s.lua:4: in hook reward: instruction limit exceeded (1000000 instructions per hook call)",
    );
}

#[test]
fn an_endless_loop_at_the_top_level_is_stopped() {
    let e = load_error("while true do end");
    assert_has(&e, "s.lua:2: in hook load: instruction limit exceeded");
}

#[test]
fn pcall_cannot_swallow_the_instruction_limit() {
    let e = hook_error("while true do pcall(function() while true do end end) end");
    assert_has(&e, "instruction limit exceeded");
    let e = hook_error("while true do xpcall(function() while true do end end, print) end");
    assert_has(&e, "instruction limit exceeded");
}

#[test]
fn a_coroutine_cannot_escape_the_instruction_limit() {
    let e = hook_error(
        "local co = coroutine.create(function() while true do end end)\n\
         while true do coroutine.resume(co) end",
    );
    assert_has(&e, "instruction limit exceeded");
    let e = hook_error("coroutine.wrap(function() while true do end end)()");
    assert_has(&e, "instruction limit exceeded");
}

#[test]
fn the_instruction_limit_is_per_call_and_configurable() {
    let limits = Limits {
        instructions_per_call: 10_000,
        ..Limits::default()
    };
    let path = write(
        "s.lua",
        &scenario("function reward() local n = 0 for i = 1, 1000 do n = n + i end return 0 end"),
    );
    let mut s = Scenario::load(&path, limits).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    for _ in 0..100 {
        rows.step(&mut s, 0).unwrap();
    }
    let path = write(
        "s.lua",
        &scenario("function reward() local n = 0 for i = 1, 100000 do n = n + i end return 0 end"),
    );
    let mut s = Scenario::load(&path, limits).unwrap();
    s.bind(&spec(), 1).unwrap();
    let e = rows.step(&mut s, 0).unwrap_err();
    assert_has(
        &e.to_string(),
        "instruction limit exceeded (10000 instructions per hook call)",
    );
}

#[test]
fn a_failed_hook_leaves_the_state_usable() {
    let limits = Limits {
        on_error: OnError::DisableHook,
        ..Limits::default()
    };
    let path = write(
        "s.lua",
        &scenario("function on_tick() while true do end end\nfunction reward() return 2 end"),
    );
    let mut s = Scenario::load(&path, limits).unwrap();
    s.bind(&spec(), 1).unwrap();
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [4.0]);
    assert_eq!(
        s.take_errors().len(),
        1,
        "on_tick is disabled after its first failure"
    );
    assert_eq!(s.hook_names(), ["reward"]);
}

#[test]
fn a_backtracking_pattern_bomb_is_refused() {
    refused(
        "local at = (('a'):rep(60)):find(('.-'):rep(9) .. 'b')",
        "string.find: pattern \".-.-.-.-.-.-.-.-.-b\" is too complex for a 60-byte subject",
    );
    refused(
        "local s = string.gsub(('ab'):rep(1e6), '(.-)*x', '')",
        "string.gsub: pattern",
    );
}

#[test]
fn ordinary_patterns_still_work() {
    let mut s = ready(
        "function reward()\n\
           assert(('  hi  '):match('^%s*(.-)%s*$') == 'hi')\n\
           local t, n = string.gsub(('a b '):rep(1000), '%s+', '_')\n\
           assert(n == 2000)\n\
           assert(string.find(('x'):rep(10000) .. '.-.-', '.-.-', 1, true) == 10001)\n\
           local words = 0\n\
           for w in ('one two three'):gmatch('%a+') do words = words + 1 end\n\
           assert(('[x]'):find('[%]]') == 3 and ('f(x)'):match('%b()') == '(x)')\n\
           return words\n\
         end",
    );
    let mut rows = Rows::new(&spec());
    rows.step(&mut s, 0).unwrap();
    assert_eq!(rows.reward, [3.0]);
}

#[test]
fn c_loops_a_script_controls_are_bounded() {
    refused(
        "local s = string.rep('', 2^62); error('rep returned ' .. #s)",
        "rep returned 0",
    );
    refused(
        "local t = setmetatable({}, {__len = function() return 1 << 40 end}); table.insert(t, 1, 0)",
        "table.insert: 1099511627776 elements is more than the sandbox allows (16777216)",
    );
    refused(
        "table.move({}, 1, 1 << 40, 2)",
        "table.move: 1099511627776 elements is more than the sandbox allows",
    );
    refused(
        "local t = setmetatable({}, {__len = function() return 1 << 40 end}); table.remove(t, 1)",
        "table.remove: ",
    );
}

#[test]
fn odd_error_values_are_reported() {
    let e = hook_error("error({code = 1})");
    assert_has(&e, "in hook reward: ");
    let e = hook_error("error(nil)");
    assert_has(&e, "in hook reward: ");
    let e = hook_error("error(setmetatable({}, {__tostring = function() while true do end end}))");
    assert_has(&e, "in hook reward: ");
    let e = hook_error("error(setmetatable({}, {__tostring = function() return 'custom' end}))");
    assert_has(&e, "in hook reward: ");
}
