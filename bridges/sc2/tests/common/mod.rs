//! Shared test fixtures: the cached Python venv for the test server, the server process, and
//! the `bot-host` binary built from this workspace.

#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;

/// Pinned versions of the test server's Python packages (docs/sc2.md §4).
const PACKAGES: &[&str] = &[
    "s2clientprotocol==5.0.17.98310.0",
    "websockets==15.0.1",
    "protobuf==5.29.5",
];

fn home() -> PathBuf {
    PathBuf::from(std::env::var_os("HOME").expect("HOME is set"))
}

/// `~/.cache/bot-host/sc2-testserver-venv/bin/python`, created and filled on first use.
pub fn python() -> &'static Path {
    static PY: OnceLock<PathBuf> = OnceLock::new();
    PY.get_or_init(|| {
        let venv = home().join(".cache/bot-host/sc2-testserver-venv");
        let py = venv.join("bin/python");
        let stamp = venv.join("bot-host-packages.txt");
        let want = PACKAGES.join("\n");
        if std::fs::read_to_string(&stamp).ok().as_deref() != Some(want.as_str()) {
            if !py.exists() {
                let ok = Command::new("python3")
                    .args(["-m", "venv"])
                    .arg(&venv)
                    .status()
                    .expect("python3 runs");
                assert!(ok.success(), "python3 -m venv {} failed", venv.display());
            }
            let ok = Command::new(&py)
                .args(["-m", "pip", "install", "-q"])
                .args(PACKAGES)
                .status()
                .expect("pip runs");
            assert!(ok.success(), "pip install {PACKAGES:?} failed");
            std::fs::write(&stamp, &want).expect("stamp written");
        }
        py
    })
}

/// A running test server; killed when dropped.
#[derive(Debug)]
pub struct TestServer {
    child: Child,
    pub port: u16,
    pub log: PathBuf,
}

impl TestServer {
    pub fn start(args: &[&str]) -> TestServer {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("testserver/sc2_test_server.py");
        let log = std::env::temp_dir().join(format!(
            "sc2-testserver-{}-{}.log",
            std::process::id(),
            unique()
        ));
        let _ = std::fs::remove_file(&log);
        let mut child = Command::new(python())
            .arg(&script)
            .arg("--log")
            .arg(&log)
            .args(args)
            .env("PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION", "python")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("test server starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("piped"))
            .read_line(&mut line)
            .expect("server prints its port");
        let port = line
            .trim()
            .strip_prefix("PORT ")
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("test server said `{line}`, not PORT <n>"));
        TestServer { child, port, log }
    }

    pub fn addr(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    /// The server's JSON-lines log: every request it received and what it noted.
    pub fn log_lines(&self) -> Vec<serde_json::Value> {
        std::fs::read_to_string(&self.log)
            .unwrap_or_default()
            .lines()
            .map(|l| serde_json::from_str(l).expect("log line is JSON"))
            .collect()
    }

    /// Names of the requests received, in order.
    pub fn requests(&self) -> Vec<String> {
        self.log_lines()
            .iter()
            .filter_map(|v| v.get("request")?.as_str().map(str::to_owned))
            .collect()
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.log);
    }
}

fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    N.fetch_add(1, Ordering::SeqCst)
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"))
}

/// `target/debug/bot-host`, built (with this plugin) once per test run.
pub fn bot_host() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let ok = Command::new(cargo)
            .args(["build", "-p", "bot-host", "-p", "sc2"])
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
            .status()
            .expect("cargo runs");
        assert!(ok.success(), "cargo build -p bot-host -p sc2 failed");
        target_dir().join("debug/bot-host")
    })
}

/// Run `bot-host` with `args`; (exit success, stdout, stderr).
pub fn run_host(args: &[&str], env: &[(&str, &str)]) -> (bool, String, String) {
    let mut cmd = Command::new(bot_host());
    cmd.args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("bot-host runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
