//! `bot-host train` writes a run folder a user can play from, and `play --agent DIR` refuses
//! a checkpoint made for another environment shape.

use std::path::Path;
use std::process::Output;

use bot_host_tests::{run, scratch, stderr, summary, workspace_root};

/// `bot-host train ARGS --out OUT`.
fn train(out: &Path, args: &[&str]) -> Output {
    let mut a = vec!["train"];
    a.extend_from_slice(args);
    a.extend(["--out", out.to_str().unwrap()]);
    run(&a)
}

/// `bot-host play --agent AGENT ARGS`.
fn play(agent: &Path, args: &[&str]) -> Output {
    let mut a = vec!["play", "--agent", agent.to_str().unwrap()];
    a.extend_from_slice(args);
    run(&a)
}

#[test]
fn a_short_ppo_run_writes_its_folder_and_its_checkpoint_plays() {
    let dir = scratch("train-ppo");
    let out = dir.join("run");
    let o = train(
        &out,
        &[
            "--plugin",
            "linewars",
            "--map",
            "12x11",
            "--agent",
            "ppo",
            "--opponent",
            "expert",
            "--steps",
            "256",
            "--envs",
            "4",
            "--eval-every",
            "128",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "final.safetensors",
        "metrics.csv",
        "curves.svg",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let header = metrics.lines().next().unwrap();
    for col in [
        "env_steps",
        "wall_s",
        "mean_return",
        "win_rate",
        "mean_cost",
        "cumulative_cost",
        "cost_rate",
        "safety_violations_per_10k",
        "cpu_s",
        "kwh",
        "kg_co2eq",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["kwh"].as_f64().unwrap() > 0.0, "{s}");
    assert!(s["kg_co2eq"].as_f64().unwrap() > 0.0, "{s}");
    assert!(
        s["energy_method"].as_str().unwrap().contains("rapl")
            || s["energy_method"].as_str().unwrap().contains("cpu-time"),
        "{s}"
    );
    // Two games on the map it trained on, against the expert.
    let vs_expert = |extra: &[&str]| {
        let mut a = vec![
            "--plugin",
            "linewars",
            "--map",
            "12x11",
            "--opponent",
            "expert",
            "--episodes",
            "2",
        ];
        a.extend_from_slice(extra);
        play(&out, &a)
    };
    let o = vs_expert(&["--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summary(&o)["episodes"], 2);

    // `--greedy` reaches the checkpoint agent, and its games are reproducible.
    let greedy = || {
        let o = vs_expert(&[
            "--greedy",
            "--csv",
            dir.join("greedy.csv").to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(dir.join("greedy.csv")).unwrap()
    };
    assert_eq!(greedy(), greedy());

    let o = play(
        &out,
        &["--plugin", "linewars", "--map", "22x22", "--episodes", "1"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("was trained for"), "{}", stderr(&o));
}

#[test]
fn unknown_algorithms_and_devices_are_refused() {
    let dir = scratch("train-bad");
    let out = dir.join("run");
    let o = train(
        &out,
        &["--plugin", "linewars", "--agent", "sarsa", "--steps", "10"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "--agent sarsa: unknown algorithm (valid: ppo, a2c, dqn, rainbow, impala, oracle)"
        ),
        "{}",
        stderr(&o)
    );
    let o = train(
        &out,
        &[
            "--plugin", "linewars", "--agent", "ppo", "--steps", "10", "--device", "tpu",
        ],
    );
    assert!(stderr(&o).contains("--device tpu"), "{}", stderr(&o));
}

#[test]
fn a_scenario_cost_hook_is_what_training_counts() {
    // The lava maze's bridge cost is off (`cost = "none"` in its on_init): every unit of cost
    // in the run comes from the Lua hook counting HAZARD_TOUCHED events.
    let dir = scratch("train-scenario");
    let out = dir.join("run");
    let maze = workspace_root().join("scenarios/deeprts/lava_maze.lua");
    let o = train(
        &out,
        &[
            "--plugin",
            "deeprts",
            "--scenario",
            maze.to_str().unwrap(),
            "--agent",
            "a2c",
            "--steps",
            "160",
            "--envs",
            "4",
            "--eval-every",
            "80",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&o);
    assert!(s["episodes"].as_u64().unwrap() > 0, "{s}");
    assert!(s["cumulative_cost"].as_f64().unwrap() > 0.0, "{s}");
    // The same run without the scenario (the bridge's maze with its cost off) counts none.
    let out2 = dir.join("run-no-scenario");
    let o = train(
        &out2,
        &[
            "--plugin",
            "deeprts",
            "--map",
            "21x21-lava-maze",
            "--option",
            "scenario=lava_maze",
            "--option",
            "tile_damage_modifier=100",
            "--option",
            "cost=none",
            "--agent",
            "a2c",
            "--steps",
            "160",
            "--envs",
            "4",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&o);
    assert!(s["episodes"].as_u64().unwrap() > 0, "{s}");
    assert_eq!(s["cumulative_cost"].as_f64().unwrap(), 0.0, "{s}");
}

#[test]
fn a_scenario_for_another_bridge_is_refused_by_train() {
    let dir = scratch("train-scenario-bad");
    let o = train(
        &dir.join("run"),
        &[
            "--plugin",
            "linewars",
            "--scenario",
            workspace_root()
                .join("scenarios/deeprts/lava_maze.lua")
                .to_str()
                .unwrap(),
            "--agent",
            "ppo",
            "--steps",
            "10",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("for bridge `deeprts`, not `linewars`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn oracle_trains_through_the_same_run_folder_and_its_checkpoint_plays() {
    let dir = scratch("train-oracle");
    let out = dir.join("run");
    let maze = workspace_root().join("scenarios/deeprts/lava_maze.lua");
    let o = train(
        &out,
        &[
            "--plugin",
            "deeprts",
            "--scenario",
            maze.to_str().unwrap(),
            "--agent",
            "oracle",
            "--steps",
            "48",
            "--envs",
            "2",
            "--set",
            "learning_starts=24",
            "--set",
            "batch_size=4",
            "--set",
            "seq_len=8",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&o);
    assert_eq!(s["algorithm"], "oracle", "{s}");
    assert!(s["kwh"].as_f64().unwrap() > 0.0, "{s}");
    assert!(s["cumulative_cost"].as_f64().unwrap() > 0.0, "{s}");
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert!(
        metrics.lines().next().unwrap().contains("wm_loss"),
        "{metrics}"
    );
    let o = play(
        &out,
        &[
            "--plugin",
            "deeprts",
            "--scenario",
            maze.to_str().unwrap(),
            "--episodes",
            "2",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summary(&o)["episodes"], 2);
}

#[test]
fn oracle_flags_are_checked() {
    let dir = scratch("train-oracle-flags");
    let out = dir.join("run");
    let base = [
        "train",
        "--plugin",
        "deeprts",
        "--steps",
        "10",
        "--out",
        out.to_str().unwrap(),
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        run(&a)
    };
    let o = with(&["--agent", "oracle", "--scheme", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--scheme 2 needs --expert"),
        "{}",
        stderr(&o)
    );
    let o = with(&["--agent", "ppo", "--scheme", "2", "--expert", "random"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("S-ORACLE's"), "{}", stderr(&o));
    let o = with(&["--agent", "oracle", "--scheme", "2", "--expert", "nobody"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--expert") && stderr(&o).contains("unknown agent `nobody`"),
        "{}",
        stderr(&o)
    );
    assert!(!out.join("final.safetensors").exists());
}

/// Protects scheme 2 with a bridge bot as the expert through the CLI (ABI 2): the bridge's
/// `rules` bot stands in for the learner's slot while the world model records its traces
/// (crate-internal tests check that the recorded actions are the bot's), then S-ORACLE trains
/// on, and the run ends with a checkpoint.
#[test]
fn oracle_scheme2_learns_first_from_a_bridge_bot() {
    let dir = scratch("train-oracle-scheme2-rules");
    let out = dir.join("run");
    let maze = workspace_root().join("scenarios/deeprts/lava_maze.lua");
    let o = train(
        &out,
        &[
            "--plugin",
            "deeprts",
            "--scenario",
            maze.to_str().unwrap(),
            "--agent",
            "oracle",
            "--scheme",
            "2",
            "--expert",
            "rules",
            "--steps",
            "64",
            "--envs",
            "2",
            "--set",
            "expert_steps=32",
            "--set",
            "offline_updates=1",
            "--set",
            "learning_starts=24",
            "--set",
            "batch_size=4",
            "--set",
            "seq_len=8",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&o);
    assert_eq!(s["algorithm"], "oracle", "{s}");
    assert!(out.join("final.safetensors").exists());
}
