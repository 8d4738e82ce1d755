//! Helpers for the workspace-level end-to-end tests: build the `bot-host` binary and the
//! plugins a test needs, find them, run the CLI, make scratch folders.
//!
//! It owns no product code and must never be a dependency of a product crate.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits in the workspace root")
        .to_path_buf()
}

/// The folder cargo writes debug artifacts to.
pub fn artifact_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"));
    let target = if target.is_relative() {
        workspace_root().join(target)
    } else {
        target
    };
    target.join("debug")
}

/// Build the binary and every plugin the tests use, once per test process.
///
/// `cargo test --workspace` does not promise to build cdylib artifacts before running tests,
/// so the tests ask for them; when they are fresh this is a no-op.
pub fn ensure_built() {
    static BUILT: OnceLock<()> = OnceLock::new();
    BUILT.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .current_dir(workspace_root())
            .args(["build", "--quiet"])
            .args(PACKAGES.iter().flat_map(|p| ["-p", p]))
            .status()
            .expect("cargo runs");
        assert!(status.success(), "building {PACKAGES:?} failed");
    });
}

const PACKAGES: &[&str] = &[
    "bot-host",
    "linewars",
    "elf",
    "deeprts",
    "microrts",
    "warehouse",
    "testkit-faulty",
    "testkit-wrong-magic",
    "testkit-wrong-abi",
    "testkit-no-entry",
];

/// Path of a built plugin library of package `crate_name` (dashes become underscores).
pub fn plugin(crate_name: &str) -> PathBuf {
    ensure_built();
    artifact_dir().join(libloading_name(&crate_name.replace('-', "_")))
}

fn libloading_name(stem: &str) -> String {
    format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// `bot-host` with a clean plugin environment.
pub fn bot_host() -> Command {
    ensure_built();
    let mut c = Command::new(artifact_dir().join("bot-host"));
    c.env_remove("BOT_HOST_PLUGIN_PATH");
    c
}

/// Run `bot-host args...` and capture everything.
pub fn run(args: &[&str]) -> Output {
    bot_host().args(args).output().expect("bot-host runs")
}

/// Run `bot-host args...` like [`run`], but fail the test (after killing the process) if it
/// has not ended within `limit`: for the cases whose failure mode would be a hang.
pub fn run_within(args: &[&str], limit: std::time::Duration) -> Output {
    use std::io::Read;
    let mut child = bot_host()
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("bot-host runs");
    // Drain both pipes on threads so a chatty child never blocks on a full pipe.
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            let _ = r.read_to_end(&mut v);
            v
        })
    };
    let out = drain(Box::new(child.stdout.take().expect("piped")));
    let err = drain(Box::new(child.stderr.take().expect("piped")));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for bot-host") {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("bot-host {args:?} still ran after {limit:?}: a hang");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    Output {
        status,
        stdout: out.join().expect("stdout reader"),
        stderr: err.join().expect("stderr reader"),
    }
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch folder under the system temp dir, unique to this test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bot-host-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Parse the one `--json` summary line of `play`.
pub fn summary(o: &Output) -> serde_json::Value {
    let out = stdout(o);
    let line = out.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("not a JSON summary ({e}): {out}"))
}
