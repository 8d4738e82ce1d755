//! `bot-host train` writes a run folder a user can play from, and `play --agent DIR` refuses
//! a checkpoint made for another environment shape.

use bot_host_tests::{run, scratch, stderr, summary};

#[test]
fn a_short_ppo_run_writes_its_folder_and_its_checkpoint_plays() {
    let dir = scratch("train-ppo");
    let out = dir.join("run");
    let o = run(&[
        "train",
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
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["final.safetensors", "metrics.csv", "summary.json"] {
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
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--map",
        "12x11",
        "--agent",
        out.to_str().unwrap(),
        "--opponent",
        "expert",
        "--episodes",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summary(&o)["episodes"], 2);

    let o = run(&[
        "play",
        "--plugin",
        "linewars",
        "--map",
        "22x22",
        "--agent",
        out.to_str().unwrap(),
        "--episodes",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("was trained for"), "{}", stderr(&o));
}

#[test]
fn unknown_algorithms_and_devices_are_refused() {
    let dir = scratch("train-bad");
    let out = dir.join("run");
    let o = run(&[
        "train",
        "--plugin",
        "linewars",
        "--agent",
        "sarsa",
        "--steps",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown algorithm `sarsa`"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "train",
        "--plugin",
        "linewars",
        "--agent",
        "ppo",
        "--steps",
        "10",
        "--device",
        "tpu",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(stderr(&o).contains("--device tpu"), "{}", stderr(&o));
}
