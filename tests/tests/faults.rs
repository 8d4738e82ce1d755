//! `kill -9` at random moments during `train`, then `--resume`, round after round: every
//! checkpoint left in the folder loads and validates (checksum, shapes, metadata), every
//! resume starts from the newest of them, and metrics.csv is always whole. Three rounds run
//! in the ordinary suite; `KILL9_ROUNDS=50 cargo test -p bot-host-tests --test faults --
//! --nocapture` is the long loop (it prints one `KILL9` line with the counts).

use std::path::Path;
use std::process::Stdio;
use std::time::Duration;

use bot_host_nn::checkpoint::Checkpoint;
use bot_host_tests::{bot_host, scratch};

/// Checkpoint files of `dir` by env steps, and the stray files (what a kill leaves: a
/// temporary file that was never renamed into place).
fn folder(dir: &Path) -> (Vec<(u64, std::path::PathBuf)>, Vec<String>) {
    let mut stray = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let known = name == "metrics.csv"
            || name == "summary.json"
            || name == "final.safetensors"
            || (name.starts_with("checkpoint-") && name.ends_with(".safetensors"));
        if !known {
            stray.push(name);
        }
    }
    (bot_host_learners::checkpoints(dir), stray)
}

#[test]
fn kill_9_during_training_never_loses_or_corrupts_a_checkpoint() {
    let rounds: usize = std::env::var("KILL9_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let out = scratch("kill9");
    let out_s = out.to_str().unwrap();
    // A small LCG: the kill moments differ round to round but the test is repeatable.
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next_ms = |lo: u64, hi: u64| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        lo + (state >> 33) % (hi - lo)
    };
    let (mut resumed_right, mut checked, mut strays) = (0, 0, 0);
    let mut newest: Option<u64> = None;
    for round in 0..rounds {
        let mut cmd = bot_host();
        cmd.args(["train", "--plugin", "linewars", "--agent", "ppo"])
            .args([
                "--steps",
                "10000000",
                "--envs",
                "4",
                "--checkpoint-every",
                "256",
            ])
            .args(["--set", "num_steps=32", "--seed", "3", "--out", out_s])
            .env("OMP_NUM_THREADS", "1")
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        if round > 0 {
            cmd.arg("--resume");
        }
        let mut child = cmd.spawn().expect("bot-host train runs");
        std::thread::sleep(Duration::from_millis(next_ms(1_500, 6_000)));
        child.kill().expect("SIGKILL"); // std's kill is SIGKILL on Unix
        let done = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert!(
            !done.status.success(),
            "round {round}: train ended before the kill"
        );
        if round > 0 {
            let want = match newest {
                Some(n) => format!("checkpoint-{n}.safetensors ({n} env steps)"),
                None => "nothing to resume".to_owned(),
            };
            assert!(
                stderr.contains(&want),
                "round {round}: resume should start from {want}: {stderr}"
            );
            resumed_right += 1;
        }
        let (ckpts, stray) = folder(&out);
        for (steps, path) in &ckpts {
            let c = Checkpoint::load(path)
                .unwrap_or_else(|e| panic!("round {round}: a checkpoint loads wrong: {e}"));
            assert_eq!(c.meta.env_steps, *steps, "{}", path.display());
            checked += 1;
        }
        strays += stray.len();
        let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap_or_default();
        let mut lines = metrics.lines();
        if let Some(header) = lines.next() {
            let cols = header.split(',').count();
            for l in lines {
                assert_eq!(
                    l.split(',').count(),
                    cols,
                    "round {round}: torn metrics row {l:?}"
                );
            }
        }
        newest = ckpts.last().map(|(n, _)| *n);
    }
    eprintln!(
        "KILL9 rounds={rounds} resumes_from_newest={resumed_right}/{} checkpoint_loads_ok={checked} \
         stray_files_seen={strays} final_checkpoint_steps={newest:?}",
        rounds.saturating_sub(1)
    );
}
