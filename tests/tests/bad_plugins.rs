//! Bad plugin files give a clear error that names the file and the cause, and the host
//! survives: not a library, no entry symbol, wrong magic, wrong ABI version, a bridge that
//! returns an error, a bridge that panics inside `step`, an unknown plugin name. A bridge
//! that kills the process (SIGSEGV, abort) cannot be survived in process: `play` and `train`
//! then die of that signal at once, never hang, after one stderr line naming the plugin.

use std::os::unix::process::ExitStatusExt;
use std::time::Duration;

use bot_host::plugin::{LoadError, Plugin, Pool};
use bot_host_sdk::RawPool;
use bot_host_tests::{plugin, run, run_within, scratch, stderr};

fn assert_clean_failure(o: &std::process::Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit code 2 (not a crash); stderr: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "stderr should mention {n:?}: {err}");
    }
}

#[test]
fn a_file_that_is_not_a_library() {
    let dir = scratch("not-a-library");
    let fake = dir.join("libnotalib.so");
    std::fs::write(&fake, "this is a text file, not an ELF object\n").unwrap();
    let o = run(&["check", "--plugin", fake.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        &[fake.to_str().unwrap(), "not a loadable shared library"],
    );
    assert!(fake.exists(), "the bad file is left alone");
}

#[test]
fn a_library_without_the_entry_symbol() {
    let lib = plugin("testkit-no-entry");
    let o = run(&["check", "--plugin", lib.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        &[lib.to_str().unwrap(), "no `bot_host_bridge_v1` symbol"],
    );
}

#[test]
fn a_wrong_magic_number() {
    let lib = plugin("testkit-wrong-magic");
    let o = run(&[
        "play",
        "--plugin",
        lib.to_str().unwrap(),
        "--agent",
        "random",
    ]);
    assert_clean_failure(&o, &[lib.to_str().unwrap(), "vtable magic is 0x"]);
}

#[test]
fn a_wrong_abi_version_names_both_versions() {
    let lib = plugin("testkit-wrong-abi");
    let o = run(&["check", "--plugin", lib.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        &[
            lib.to_str().unwrap(),
            "ABI version 1,",
            "this host speaks version 2",
        ],
    );
    match Plugin::load(&lib) {
        Err(LoadError::AbiVersion {
            found: 1,
            expected: 2,
            ..
        }) => {}
        other => panic!("expected an ABI version error, got {other:?}"),
    }
}

#[test]
fn a_bridge_that_returns_an_error() {
    let lib = plugin("testkit-faulty");
    let lib_s = lib.to_str().unwrap();
    let o = run(&[
        "play",
        "--plugin",
        lib_s,
        "--agent",
        "random",
        "--option",
        "fail=create-error",
    ]);
    assert_clean_failure(&o, &[lib_s, "create failed", "failed on purpose"]);
    let o = run(&[
        "play",
        "--plugin",
        lib_s,
        "--agent",
        "random",
        "--option",
        "fail=step-error",
        "--option",
        "after=3",
    ]);
    assert_clean_failure(&o, &[lib_s, "step failed", "step failed on purpose"]);
}

#[test]
fn a_bridge_that_panics_inside_step() {
    let lib = plugin("testkit-faulty");
    let lib_s = lib.to_str().unwrap();
    let o = run(&[
        "play",
        "--plugin",
        lib_s,
        "--agent",
        "random",
        "--episodes",
        "3",
        "--option",
        "fail=step-panic",
        "--option",
        "after=5",
    ]);
    assert_clean_failure(
        &o,
        &[
            lib_s,
            "step panicked in the bridge",
            "step panicked on purpose",
        ],
    );
}

/// `bot-host args` against a faulty plugin that dies of `signal`: it ends within a minute,
/// of that signal, and its last stderr line names the plugin, its file and the call.
fn assert_crash_reported(args: &[&str], signal: i32, name: &str) {
    let lib = plugin("testkit-faulty");
    let lib_s = lib.to_str().unwrap();
    let mut all = args.to_vec();
    all.extend(["--plugin", lib_s]);
    let o = run_within(&all, Duration::from_secs(60));
    let err = stderr(&o);
    assert_eq!(o.status.signal(), Some(signal), "{:?}: {err}", o.status);
    let want = format!(
        "bot-host: fatal signal {name} inside plugin `faulty` ({lib_s}), during `step`: \
         the bridge crashed the process"
    );
    assert!(err.contains(&want), "stderr should say {want:?}: {err}");
}

#[test]
fn a_bridge_that_segfaults_is_named_by_play_and_train() {
    for threads in ["1", "2"] {
        assert_crash_reported(
            &[
                "play",
                "--agent",
                "random",
                "--episodes",
                "5",
                "--envs",
                "4",
                "--threads",
                threads,
                "--option",
                "fail=step-segfault",
                "--option",
                "after=7",
            ],
            libc_signal::SEGV,
            "SIGSEGV (invalid memory access)",
        );
    }
    let out = scratch("segfault-train");
    assert_crash_reported(
        &[
            "train",
            "--agent",
            "ppo",
            "--steps",
            "2000",
            "--option",
            "fail=step-segfault",
            "--option",
            "after=100",
            "--out",
            out.to_str().unwrap(),
        ],
        libc_signal::SEGV,
        "SIGSEGV (invalid memory access)",
    );
}

#[test]
fn a_bridge_that_aborts_is_named_by_play() {
    assert_crash_reported(
        &[
            "play",
            "--agent",
            "random",
            "--episodes",
            "5",
            "--envs",
            "8",
            "--option",
            "fail=step-abort",
        ],
        libc_signal::ABRT,
        "SIGABRT (abort)",
    );
}

/// Linux's signal numbers (the tests need no libc for two constants).
mod libc_signal {
    pub const ABRT: i32 = 6;
    pub const SEGV: i32 = 11;
}

#[test]
fn a_panic_poisons_only_its_pool_and_the_host_carries_on() {
    let p = Plugin::load(&plugin("testkit-faulty")).unwrap();
    let panicky = serde_json::json!({ "players": ["host"], "options": { "fail": "step-panic" } });
    let mut pool = Pool::create(&p, &panicky, 2).unwrap();
    pool.reset(&[0, 1], &[1, 2]).unwrap();
    let actions = vec![0; pool.action_buffer_len()];
    let first = pool.step(&[0, 1], &actions).unwrap_err();
    assert!(first.is_panic(), "{first}");
    assert!(first.message.contains("panicked on purpose"), "{first}");
    let second = pool.step(&[0, 1], &actions).unwrap_err();
    assert!(second.to_string().contains("poisoned"), "{second}");
    drop(pool); // destroy is valid on a poisoned pool

    let healthy = serde_json::json!({ "players": ["host"] });
    let mut other = Pool::create(&p, &healthy, 1).unwrap();
    other.reset(&[0], &[3]).unwrap();
    other.step(&[0], &[1]).unwrap();
    assert_eq!(
        other.buffers.vector[0], 1.0,
        "a fresh pool of the same plugin works"
    );
}

#[test]
fn a_panic_inside_create_is_an_error_too() {
    let p = Plugin::load(&plugin("testkit-faulty")).unwrap();
    let cfg = serde_json::json!({ "options": { "fail": "create-panic" } });
    let e = Pool::create(&p, &cfg, 1).unwrap_err();
    assert!(
        e.is_panic() && e.message.contains("create panicked on purpose"),
        "{e}"
    );
}

#[test]
fn an_unknown_plugin_name_lists_what_was_searched() {
    let dir = scratch("search");
    let o = bot_host_tests::bot_host()
        .args([
            "play",
            "--plugin",
            "nosuchgame",
            "--agent",
            "random",
            "--plugin-dir",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("plugin `nosuchgame` not found; searched:"),
        "{err}"
    );
    assert!(
        err.contains(&dir.join("libnosuchgame.so").display().to_string()),
        "{err}"
    );
}

#[test]
fn the_plugin_path_variable_is_searched() {
    let dir = scratch("env-path");
    let o = bot_host_tests::bot_host()
        .args(["play", "--plugin", "nosuchgame", "--agent", "random"])
        .env("BOT_HOST_PLUGIN_PATH", &dir)
        .output()
        .unwrap();
    assert!(stderr(&o).contains(&dir.join("libnosuchgame.so").display().to_string()));
}

#[test]
fn bad_flags_get_clap_errors() {
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--agent",
        "random",
        "--episodes",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--episodes"), "{}", stderr(&o));
    let o = run(&["play", "--plugin", "linewars"]);
    assert!(stderr(&o).contains("--agent"), "{}", stderr(&o));
    let o = run(&[
        "play", "--plugin", "linewars", "--agent", "random", "--option", "novalue",
    ]);
    assert!(stderr(&o).contains("is not KEY=VALUE"), "{}", stderr(&o));
}
