//! Lua scenarios through the CLI: shipped scenarios validate against their bridges, shaping in
//! Lua changes what the agent receives, a scenario for another bridge or one that breaks out
//! of the sandbox is refused with the file, line and hook named.

use bot_host_tests::{run, scratch, stderr, stdout, summary, workspace_root};

fn scenario(bridge: &str, name: &str) -> String {
    workspace_root()
        .join("scenarios")
        .join(bridge)
        .join(format!("{name}.lua"))
        .display()
        .to_string()
}

#[test]
fn shipped_scenarios_of_built_bridges_validate() {
    for (bridge, name) in [
        ("linewars", "paper_12x11"),
        ("linewars", "paper_22x22"),
        ("linewars", "paper_40x30"),
        ("linewars", "paper_64x64"),
        ("linewars", "shaped_lives"),
        ("elf", "vs_simple"),
        ("elf", "vs_hitandrun"),
        ("deeprts", "gold_collect"),
        ("deeprts", "lava_maze"),
        ("deeprts", "lava_maze_narrow"),
        ("deeprts", "lava_maze_shaped"),
        ("deeprts", "one_v_one"),
        ("warehouse", "paper_11x11"),
        ("warehouse", "paper_22x22"),
        ("warehouse", "paper_41x41"),
    ] {
        let o = run(&["check", "--scenario", &scenario(bridge, name)]);
        assert!(
            o.status.success(),
            "{bridge}/{name}: {}{}",
            stdout(&o),
            stderr(&o)
        );
        assert!(stdout(&o).contains("passed"), "{}", stdout(&o));
    }
}

#[test]
fn lua_reward_shaping_changes_the_return_the_agent_gets() {
    let play = |extra: &[&str]| {
        let mut args = vec![
            "play",
            "--plugin",
            "linewars",
            "--agent",
            "random",
            "--opponent",
            "expert",
            "--episodes",
            "4",
            "--seed",
            "9",
            "--json",
        ];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        summary(&o)
    };
    let shaped = scenario("linewars", "shaped_lives");
    let plain = play(&[]);
    let with = play(&["--scenario", &shaped]);
    assert_eq!(plain["wins"], with["wins"], "the same games are played");
    assert_ne!(
        plain["mean_return"], with["mean_return"],
        "{plain} vs {with}"
    );
}

#[test]
fn a_paper_scenario_sets_the_map_and_the_opponent() {
    // A bare name is looked up as scenarios/<bridge>/<name>.lua under the working folder.
    let o = bot_host_tests::bot_host()
        .current_dir(workspace_root())
        .args([
            "play",
            "--plugin",
            "linewars",
            "--scenario",
            "paper_22x22",
            "--agent",
            "random",
            "--episodes",
            "2",
        ])
        .output()
        .unwrap();
    let out = stdout(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.contains("vs expert") && out.contains("p1=expert"),
        "{out}"
    );
}

/// Protects "an explicit flag always wins": `one_v_one` sets the opponent to `rules`, but the
/// user asked for `random`, so `random` plays, and a note on stderr names the flag, the
/// scenario's choice and the one kept. Without the flag, the scenario's opponent plays.
#[test]
fn an_explicit_opponent_wins_over_the_scenarios_and_says_so() {
    let play = |extra: &[&str]| {
        let mut args = vec![
            "play",
            "--plugin",
            "deeprts",
            "--scenario",
            "one_v_one",
            "--agent",
            "rules",
            "--episodes",
            "2",
        ];
        args.extend_from_slice(extra);
        bot_host_tests::bot_host()
            .current_dir(workspace_root())
            .args(&args)
            .output()
            .unwrap()
    };
    let o = play(&["--opponent", "random"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (out, err) = (stdout(&o), stderr(&o));
    assert!(out.contains("p1=random (bridge)"), "{out}");
    assert!(
        err.contains("note: --opponent random overrides the scenario's rules"),
        "{err}"
    );
    let o = play(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("p1=rules (bridge)"), "{}", stdout(&o));
    assert!(!stderr(&o).contains("overrides"), "{}", stderr(&o));
}

#[test]
fn a_sandbox_escape_stops_the_run_naming_file_line_and_hook() {
    let dir = scratch("evil-scenario");
    let file = dir.join("evil.lua");
    std::fs::write(
        &file,
        "scenario.info{name = \"evil\", bridge = \"linewars\", api = 1}\n\
         function reward(obs, events)\n  return os.execute(\"touch /tmp/pwned\")\nend\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--scenario",
        f,
        "--agent",
        "random",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains(&format!("{f}:3: in hook reward")), "{err}");
    assert!(file.exists(), "the scenario file is untouched");
}

#[test]
fn a_scenario_for_another_bridge_is_refused() {
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--scenario",
        &scenario("elf", "vs_simple"),
        "--agent",
        "random",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is for bridge `elf`, not `linewars`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_lava_maze_scenario_costs_a_random_walker_and_runs_with_a_bot_in_the_seat() {
    let maze = scenario("deeprts", "lava_maze");
    let o = run(&[
        "play",
        "--plugin",
        "deeprts",
        "--scenario",
        &maze,
        "--agent",
        "uniform",
        "--episodes",
        "10",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        summary(&o)["mean_cost"].as_f64().unwrap() > 0.0,
        "{}",
        stdout(&o)
    );
    // No host slot at all: the cost hook has no agent row to add to, and that is not an error.
    let o = run(&[
        "play",
        "--plugin",
        "deeprts",
        "--scenario",
        &maze,
        "--agent",
        "rules",
        "--episodes",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        summary(&o)["wins"],
        2,
        "the rules bot walks the maze to the gold"
    );
}
