//! `--agent best`: the strongest agent shipped for a bridge under its default rules.
//!
//! Where a trained checkpoint beats every scripted bot of a bridge (Deep Line Wars, whose
//! `expert` loses to random play under the default rules; ELF Mini-RTS), that checkpoint is
//! compiled into the binary (`host/best/<bridge>.safetensors`, each with the command that
//! trained it and its results in `host/best/README.md`) and `best` means it. It was trained
//! for one spec: when the options make another one (another map, another action set), `best`
//! falls back to the bridge's own `describe().best`, and says so. Elsewhere `best` is the
//! bridge's `describe().best`.

use std::path::PathBuf;

use bot_host_sdk::EnvSpec;

/// Checkpoints shipped as `best`, by bridge name.
const SHIPPED: &[(&str, &[u8])] = &[("linewars", include_bytes!("../best/linewars.safetensors"))];

/// The bytes of the checkpoint shipped as `best` for `bridge`, if any.
pub fn shipped(bridge: &str) -> Option<&'static [u8]> {
    SHIPPED.iter().find(|(b, _)| *b == bridge).map(|(_, c)| *c)
}

/// What `best` is for `bridge` with a pool of spec `spec`: the shipped checkpoint (written
/// once to the cache folder, named by its content) when it was trained for this spec, else
/// `None` (the bridge's own best), with the reason on stderr when a checkpoint exists.
/// Without the `learn` feature no checkpoint can play: `best` is the bridge's own.
#[cfg(feature = "learn")]
pub fn checkpoint_for(bridge: &str, spec: &EnvSpec) -> anyhow::Result<Option<PathBuf>> {
    use anyhow::Context;
    use bot_host_nn::checkpoint::{Checkpoint, SpecFingerprint};
    let Some(bytes) = shipped(bridge) else {
        return Ok(None);
    };
    let path = materialise(bridge, bytes)?;
    let meta = Checkpoint::load(&path)
        .with_context(|| format!("the `best` checkpoint shipped for {bridge}"))?
        .meta;
    let here = SpecFingerprint::of(spec);
    if meta.spec.hash != here.hash {
        eprintln!(
            "note: best: the {bridge} checkpoint shipped as `best` was trained for {}; these \
             options make {here}, so best is the bridge's own",
            meta.spec
        );
        return Ok(None);
    }
    Ok(Some(path))
}

/// Without the `learn` feature `best` is always the bridge's own.
#[cfg(not(feature = "learn"))]
pub fn checkpoint_for(_bridge: &str, _spec: &EnvSpec) -> anyhow::Result<Option<PathBuf>> {
    Ok(None)
}

/// Write `bytes` to `$XDG_CACHE_HOME/bot-host/best/<bridge>-<hash>.safetensors` (or under
/// `~/.cache`, else the temp folder) unless it is there already; a write goes to a temporary
/// file first and is renamed into place, so a reader never sees half a file.
#[cfg(feature = "learn")]
fn materialise(bridge: &str, bytes: &[u8]) -> anyhow::Result<PathBuf> {
    use anyhow::Context;
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    let root = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    let dir = root.join("bot-host").join("best");
    let path = dir.join(format!("{bridge}-{hash:016x}.safetensors"));
    if std::fs::metadata(&path).is_ok_and(|m| m.len() == bytes.len() as u64) {
        return Ok(path);
    }
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create {} for the shipped checkpoint", dir.display()))?;
    let tmp = dir.join(format!(".{bridge}-{hash:016x}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, &path).with_context(|| format!("cannot rename to {}", path.display()))?;
    Ok(path)
}
