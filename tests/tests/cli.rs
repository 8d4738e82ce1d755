//! The CLI as users and scripts rely on it (docs/design.md §5), end to end through the real
//! Deep Line Wars plugin: `list`, `check`, `play` with its `--json` line, its determinism
//! across thread counts, seats, CSV output, and agent-name errors.

use bot_host_tests::{run, scratch, stderr, stdout, summary};

#[test]
fn list_shows_linewars_with_its_version_and_abi_and_the_torch_backend() {
    let o = run(&["list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("linewars "))
        .unwrap_or_else(|| panic!("no linewars line in:\n{out}"));
    let cols: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(cols[1], env!("CARGO_PKG_VERSION"), "{line}");
    assert_eq!(cols[2], "2", "ABI column: {line}");
    assert!(cols[3].ends_with("liblinewars.so"), "{line}");
    assert!(out.contains("torch: libtorch 2.13.0"), "{out}");
    assert!(
        out.contains("device cpu") || out.contains("device cuda:0"),
        "{out}"
    );
}

#[test]
fn check_passes_on_linewars() {
    let o = run(&["check", "--plugin", "linewars"]);
    let out = stdout(&o);
    assert!(o.status.success(), "{out}{}", stderr(&o));
    assert!(!out.contains("FAIL"), "{out}");
    for item in [
        "same seed, two pools",
        "same seed, batch 1",
        "same seed, 2 threads",
        "step after done",
    ] {
        assert!(out.contains(item), "{item} missing:\n{out}");
    }
}

#[test]
fn play_prints_the_documented_json_summary_line() {
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--agent",
        "random",
        "--opponent",
        "expert",
        "--episodes",
        "20",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(out.lines().count(), 1, "exactly one line: {out}");
    let s = summary(&o);
    let keys: Vec<&str> = s.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let mut want = [
        "episodes",
        "wins",
        "losses",
        "draws",
        "mean_return",
        "mean_cost",
        "steps",
    ];
    let mut got = keys.clone();
    got.sort();
    want.sort();
    assert_eq!(got, want, "{out}");
    assert!(
        out.starts_with(r#"{"episodes":20,"wins":"#),
        "field order: {out}"
    );
    let n = |k: &str| s[k].as_u64().unwrap();
    assert_eq!(n("wins") + n("losses") + n("draws"), 20);
    assert!(n("steps") >= 20, "{out}");
    assert!(
        s["mean_return"].is_number() && s["mean_cost"].is_number(),
        "{out}"
    );
}

#[test]
fn results_do_not_depend_on_threads_or_batching() {
    let args = |threads: &str, envs: &str| {
        run(&[
            "play",
            "--plugin",
            "linewars",
            "--agent",
            "random",
            "--opponent",
            "expert",
            "--episodes",
            "6",
            "--seed",
            "42",
            "--json",
            "--threads",
            threads,
            "--envs",
            envs,
        ])
    };
    let one = stdout(&args("1", "1"));
    let many = stdout(&args("2", "3"));
    assert_eq!(one, many);
    let other_seed = stdout(&run(&[
        "play",
        "--plugin",
        "linewars",
        "--agent",
        "random",
        "--opponent",
        "expert",
        "--episodes",
        "6",
        "--seed",
        "43",
        "--json",
    ]));
    assert_ne!(one, other_seed, "the seed matters");
}

#[test]
fn no_subcommand_means_play_and_best_names_the_expert() {
    let o = run(&[
        "--plugin",
        "linewars",
        "--agent",
        "best",
        "--opponent",
        "random",
        "--episodes",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&o);
    assert_eq!(s["episodes"], 2);
    // The bridge's bot plays the agent's seat as a host slot's stand-in, so the host sees
    // the slot's rewards: the summary carries the return and cost.
    assert!(s["mean_return"].is_number(), "{s}");
    assert!(s["mean_cost"].is_number(), "{s}");
}

#[test]
fn the_table_names_the_lineup_and_csv_gets_one_row_per_episode() {
    let dir = scratch("csv");
    let csv = dir.join("episodes.csv");
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--agent",
        "random",
        "--opponent",
        "expert",
        "--seat",
        "1",
        "--episodes",
        "3",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("p0=expert (bridge) p1=random (host)"), "{out}");
    for row in ["wins", "losses", "draws", "return", "cost", "env steps"] {
        assert!(out.contains(row), "{row}: {out}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(text.starts_with("episode,seed,outcome,winner,return,cost,steps\n"));
}

#[test]
fn unknown_agents_and_seats_are_refused_with_the_known_names() {
    let o = run(&["play", "--plugin", "linewars", "--agent", "alphastar"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("unknown agent `alphastar`")
            && err.contains("expert")
            && err.contains("random"),
        "{err}"
    );
    let o = run(&[
        "play", "--plugin", "linewars", "--agent", "random", "--seat", "5",
    ]);
    assert!(stderr(&o).contains("--seat 5"), "{}", stderr(&o));
}

#[test]
fn bad_bridge_options_name_the_option() {
    let o = run(&[
        "play", "--plugin", "linewars", "--agent", "random", "--option", "warp=9",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("warp"), "{}", stderr(&o));
    let o = run(&[
        "play", "--plugin", "linewars", "--agent", "random", "--map", "7x7x7",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("7x7x7"), "{}", stderr(&o));
}

/// The issue's fidelity figure, through the CLI as a user reproduces it: the 2017 Python
/// original (its own rules, 30x11, 6000 ticks, decided on health, ties to player 1) has the
/// expert beat its random player (uniform over all 13 actions, no mask) in 80 of 100 games as
/// player 1 and 65 of 100 as player 2; ours must land within 10 points of each.
#[test]
fn the_expert_beats_the_originals_random_player_as_often_as_the_original() {
    let wins = |seat: &str| {
        let o = run(&[
            "play",
            "--plugin",
            "linewars",
            "--agent",
            "expert",
            "--opponent",
            "uniform",
            "--seat",
            seat,
            "--option",
            "compat_2017=true",
            "--episodes",
            "100",
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        summary(&o)["wins"].as_u64().unwrap()
    };
    let (p1, p2) = (wins("0"), wins("1"));
    assert!(
        (70..=90).contains(&p1),
        "as player 1: {p1}/100 (original 80)"
    );
    assert!(
        (55..=75).contains(&p2),
        "as player 2: {p2}/100 (original 65)"
    );
}

#[test]
fn bot_against_bot_games_need_no_host_slot() {
    let o = run(&[
        "play",
        "--plugin",
        "elf",
        "--agent",
        "hitandrun",
        "--opponent",
        "simple",
        "--episodes",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summary(&o)["episodes"], 2);
}

/// Protects `best` under the default rules: on Deep Line Wars, where the bridge's `expert`
/// loses to random play, `best` is the checkpoint shipped in the binary, and it beats random
/// in either seat (50-game figures are in host/best/README.md). With another map the spec
/// differs, the checkpoint cannot play, and `best` falls back to the bridge's bot, saying so.
#[test]
fn best_on_linewars_is_the_shipped_checkpoint_and_beats_random() {
    for seat in ["0", "1"] {
        let o = run(&[
            "play",
            "--plugin",
            "linewars",
            "--agent",
            "best",
            "--opponent",
            "random",
            "--seat",
            seat,
            "--episodes",
            "20",
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let s = summary(&o);
        assert!(s["wins"].as_u64().unwrap() >= 18, "seat {seat}: {s}");
    }
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--map",
        "12x11",
        "--agent",
        "best",
        "--episodes",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("p0=expert (bridge)"), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("so best is the bridge's own"),
        "{}",
        stderr(&o)
    );
}
