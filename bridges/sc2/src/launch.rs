//! Finding and starting a local StarCraft II (docs/sc2.md §2.1 to §2.3).
//!
//! The install is `$SC2PATH`, else `~/StarCraftII`; the executable is
//! `Versions/Base<build>/SC2_x64`, the newest build unless option `base_build` names one. The
//! game is started with `-listen -port -dataDir -tempDir [-dataVersion]` and polled until it
//! answers. Without an install the error says where it looked and how to point at one.

use std::path::{Path, PathBuf};
use std::process::Stdio;

use bot_host_sdk::BridgeError;
use tokio::process::{Child, Command};

/// A located game: its root and the executable of the chosen build.
#[derive(Debug, Clone)]
pub struct Install {
    pub root: PathBuf,
    pub base_build: u32,
    pub exe: PathBuf,
}

/// Where SC2 is looked for, in order: `$SC2PATH`, then `~/StarCraftII`.
pub fn candidates() -> Vec<PathBuf> {
    let mut v = Vec::new();
    if let Some(p) = std::env::var_os("SC2PATH") {
        v.push(PathBuf::from(p));
    }
    if let Some(h) = std::env::var_os("HOME") {
        v.push(Path::new(&h).join("StarCraftII"));
    }
    v
}

/// Locate the game, choosing `base_build` when given, else the newest `Base<N>` folder.
pub fn find(base_build: Option<u32>) -> Result<Install, BridgeError> {
    let places = candidates();
    let Some(root) = places.iter().find(|p| p.join("Versions").is_dir()) else {
        let looked: Vec<String> = places
            .iter()
            .map(|p| format!("{}/Versions", p.display()))
            .collect();
        return Err(BridgeError(format!(
            "StarCraft II not found: looked in {} (SC2PATH {}). Install the Linux package \
             (e.g. SC2.4.10) to ~/StarCraftII, or set SC2PATH=/path/to/StarCraftII, or attach to \
             a running game with --connect HOST:PORT",
            if looked.is_empty() {
                "nowhere (neither SC2PATH nor HOME is set)".to_owned()
            } else {
                looked.join(", ")
            },
            if std::env::var_os("SC2PATH").is_some() {
                "is set"
            } else {
                "is not set"
            }
        )));
    };
    let versions = root.join("Versions");
    let mut builds: Vec<u32> = std::fs::read_dir(&versions)
        .map_err(|e| BridgeError(format!("{}: cannot list: {e}", versions.display())))?
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().to_str()?.strip_prefix("Base")?.parse().ok())
        .collect();
    builds.sort_unstable();
    let chosen = match base_build {
        Some(b) if builds.contains(&b) => b,
        Some(b) => {
            return Err(BridgeError(format!(
                "option base_build={b}: {} has no Base{b} (found: {:?})",
                versions.display(),
                builds
            )));
        }
        None => *builds.last().ok_or_else(|| {
            BridgeError(format!(
                "{} has no Base<build> folder: the install is incomplete",
                versions.display()
            ))
        })?,
    };
    let exe = versions.join(format!("Base{chosen}")).join("SC2_x64");
    if !exe.is_file() {
        return Err(BridgeError(format!(
            "{}: no such executable",
            exe.display()
        )));
    }
    Ok(Install {
        root: root.clone(),
        base_build: chosen,
        exe,
    })
}

/// A free loopback port, as the OS hands it out.
pub fn free_port() -> Result<u16, BridgeError> {
    let l = std::net::TcpListener::bind("127.0.0.1:0")
        .map_err(|e| BridgeError(format!("cannot find a free port: {e}")))?;
    Ok(l.local_addr()
        .map_err(|e| BridgeError(e.to_string()))?
        .port())
}

/// A started game process; killed when dropped.
#[derive(Debug)]
pub struct Process {
    pub child: Child,
    pub port: u16,
    pub temp_dir: PathBuf,
}

/// Start `install` listening on `127.0.0.1:port`.
pub fn start(
    install: &Install,
    port: u16,
    data_version: Option<&str>,
) -> Result<Process, BridgeError> {
    let temp_dir = std::env::temp_dir().join(format!("SC2_bot-host_{}_{port}", std::process::id()));
    std::fs::create_dir_all(&temp_dir)
        .map_err(|e| BridgeError(format!("{}: cannot create: {e}", temp_dir.display())))?;
    let mut cmd = Command::new(&install.exe);
    cmd.arg("-listen")
        .arg("127.0.0.1")
        .arg("-port")
        .arg(port.to_string())
        .arg("-dataDir")
        .arg(&install.root)
        .arg("-tempDir")
        .arg(&temp_dir);
    if let Some(v) = data_version {
        cmd.arg("-dataVersion").arg(v);
    }
    if let Some(dir) = install.exe.parent() {
        cmd.current_dir(dir);
        let libs = install.root.join("Libs");
        let mut ld = libs.into_os_string();
        if let Some(old) = std::env::var_os("LD_LIBRARY_PATH") {
            ld.push(":");
            ld.push(old);
        }
        cmd.env("LD_LIBRARY_PATH", ld);
    }
    cmd.stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .kill_on_drop(true);
    let child = cmd
        .spawn()
        .map_err(|e| BridgeError(format!("{}: cannot start: {e}", install.exe.display())))?;
    Ok(Process {
        child,
        port,
        temp_dir,
    })
}

impl Process {
    /// An error when the game has already exited (so retries stop early).
    pub fn check_alive(&mut self) -> Result<(), BridgeError> {
        match self.child.try_wait() {
            Ok(Some(status)) => Err(BridgeError(format!(
                "SC2 on port {} exited before answering ({status})",
                self.port
            ))),
            _ => Ok(()),
        }
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.child.start_kill();
        let _ = std::fs::remove_dir_all(&self.temp_dir);
    }
}
