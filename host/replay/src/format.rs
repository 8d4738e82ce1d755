//! The replay file: one line of JSON (the [`Replay`]), then one line `fnv1a64 HEX`, the
//! FNV-1a hash of the first line's bytes.

use std::path::Path;

use bot_host_sdk::{EnvSpec, PoolBuffers};
use serde::{Deserialize, Serialize};

/// The `format` field of every replay.
pub const FORMAT: &str = "bot-host-replay";
/// Bumped on every change to the fields of [`Replay`] or [`End`].
pub const FORMAT_VERSION: u32 = 1;

/// One recorded episode: what it ran from, every step's actions, how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    pub head: Head,
    /// Per step: the host's rows as sent (`host_slots * action_len`, delegations included),
    /// then what every player slot played (`players * action_len`, the bridge's `taken`). In
    /// the file each step is sparse: the index and value of each non-zero entry, in turn.
    pub steps: Vec<Vec<i32>>,
    pub end: End,
}

/// What a replay ran from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Head {
    /// [`FORMAT`].
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub version: u32,
    /// The bridge as it described itself.
    pub bridge: String,
    pub bridge_version: String,
    /// [`spec_hash`] of the pool's spec: a bridge whose observations or actions changed shape
    /// refuses the file even at the same version.
    pub spec_hash: String,
    /// The config the pool was created with (line-up, stand-ins, options; `auto_reset` off).
    pub config: serde_json::Value,
    /// The Lua scenario the episode ran under, if any (a note: re-simulation does not run it).
    pub scenario: Option<String>,
    /// The episode's seed (the pool's `reset` seed).
    pub seed: u64,
    /// Player slots, host slots and `i32`s in an action row, from the spec.
    pub players: usize,
    pub host_slots: usize,
    pub action_len: usize,
    /// [`obs_hash`] of the first observation.
    pub start_hash: String,
}

impl Head {
    /// `i32`s in one dense step.
    pub fn step_len(&self) -> usize {
        (self.host_slots + self.players) * self.action_len
    }
}

#[derive(Serialize)]
struct Out<'a> {
    #[serde(flatten)]
    head: &'a Head,
    steps: Vec<Vec<i64>>,
    end: &'a End,
}

#[derive(Deserialize)]
struct In {
    #[serde(flatten)]
    head: Head,
    steps: Vec<Vec<i64>>,
    end: End,
}

/// A dense step as (index, value) pairs of its non-zero entries, flattened.
fn sparse(step: &[i32]) -> Vec<i64> {
    step.iter()
        .enumerate()
        .filter(|(_, v)| **v != 0)
        .flat_map(|(i, v)| [i as i64, i64::from(*v)])
        .collect()
}

/// The dense step of `len` values from its pairs.
fn dense(pairs: &[i64], len: usize) -> Result<Vec<i32>, String> {
    if !pairs.len().is_multiple_of(2) {
        return Err("an odd number of values (index, value pairs expected)".into());
    }
    let mut step = vec![0i32; len];
    let mut last = None;
    for pair in pairs.chunks_exact(2) {
        let i = usize::try_from(pair[0])
            .ok()
            .filter(|&i| i < len && last.is_none_or(|l| i > l))
            .ok_or_else(|| {
                format!(
                    "index {} is out of order or past the {len} values of a step",
                    pair[0]
                )
            })?;
        step[i] = i32::try_from(pair[1]).map_err(|_| format!("value {} is not an i32", pair[1]))?;
        last = Some(i);
    }
    Ok(step)
}

/// How the recorded episode ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct End {
    /// The bridge's flags on the last step (both false when a scenario or the host cut it).
    pub terminated: bool,
    pub truncated: bool,
    /// The winner's slot from the bridge's GAME_OVER event (-1 a draw), if it sent one.
    pub winner: Option<i32>,
    /// Per host slot: the sum of the bridge's rewards (before any scenario shaping).
    pub bridge_return: Vec<f64>,
    /// [`obs_hash`] of the observation the episode ended on.
    pub final_hash: String,
}

/// Why a replay cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error("{path}: {what}")]
    File { path: String, what: String },
}

fn file_error(path: &Path, what: impl Into<String>) -> ReplayError {
    ReplayError::File {
        path: path.display().to_string(),
        what: what.into(),
    }
}

/// 64-bit FNV-1a, fed incrementally.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fnv(u64);

impl Fnv {
    pub(crate) fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    pub(crate) fn bytes(mut self, bytes: &[u8]) -> Fnv {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
        self
    }
    pub(crate) fn hex(self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The hash of env `env`'s observation in `b`: its host rows' planes, vector and masks.
pub fn obs_hash(spec: &EnvSpec, b: &PoolBuffers, env: usize) -> String {
    let slots = spec.host_slots();
    let rows = |per_row: usize| env * slots * per_row..(env + 1) * slots * per_row;
    let pl = spec.planes.len();
    let mut h = Fnv::new();
    if b.planes_f32.is_empty() {
        h = h.bytes(&b.planes_u8[rows(pl)]);
    } else {
        for v in &b.planes_f32[rows(pl)] {
            h = h.bytes(&v.to_bits().to_le_bytes());
        }
    }
    for v in &b.vector[rows(spec.vector.len())] {
        h = h.bytes(&v.to_bits().to_le_bytes());
    }
    h.bytes(&b.mask[rows(spec.action.mask_len())]).hex()
}

/// The hash of a spec's JSON form.
pub fn spec_hash(spec: &EnvSpec) -> String {
    let json = serde_json::to_string(spec).expect("an EnvSpec serialises");
    Fnv::new().bytes(json.as_bytes()).hex()
}

impl Replay {
    /// The file's text: the JSON line and its checksum line.
    pub fn to_text(&self) -> String {
        let out = Out {
            head: &self.head,
            steps: self.steps.iter().map(|s| sparse(s)).collect(),
            end: &self.end,
        };
        let body = serde_json::to_string(&out).expect("a replay serialises");
        let sum = Fnv::new().bytes(body.as_bytes()).hex();
        format!("{body}\nfnv1a64 {sum}\n")
    }

    /// Parse a file's text, checking its checksum, format and version, and that every step
    /// has the length its slots give.
    pub fn from_text(text: &str, path: &Path) -> Result<Replay, ReplayError> {
        let (body, rest) = text
            .split_once('\n')
            .ok_or_else(|| file_error(path, "not a replay: no checksum line"))?;
        let sum = rest.trim_end().strip_prefix("fnv1a64 ").ok_or_else(|| {
            file_error(path, "not a replay: its second line is not `fnv1a64 HEX`")
        })?;
        let actual = Fnv::new().bytes(body.as_bytes()).hex();
        if sum != actual {
            return Err(file_error(
                path,
                format!(
                    "damaged: its checksum says {sum}, its contents hash to {actual} (the file \
                     was changed or cut after it was written)"
                ),
            ));
        }
        let head: serde_json::Value = serde_json::from_str(body)
            .map_err(|e| file_error(path, format!("not a replay: {e}")))?;
        if head.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(file_error(
                path,
                format!("not a replay: `format` is not {FORMAT:?}"),
            ));
        }
        let version = head.get("version").and_then(|v| v.as_u64());
        if version != Some(u64::from(FORMAT_VERSION)) {
            return Err(file_error(
                path,
                format!(
                    "replay format version {}, this bot-host reads version {FORMAT_VERSION}",
                    version.map_or_else(|| "missing".to_owned(), |v| v.to_string())
                ),
            ));
        }
        let r: In = serde_json::from_value(head)
            .map_err(|e| file_error(path, format!("malformed replay: {e}")))?;
        let len = r.head.step_len();
        let steps = r
            .steps
            .iter()
            .enumerate()
            .map(|(i, s)| {
                dense(s, len).map_err(|e| file_error(path, format!("step {}: {e}", i + 1)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if r.end.bridge_return.len() != r.head.host_slots {
            return Err(file_error(
                path,
                "`end.bridge_return` needs one value per host slot",
            ));
        }
        Ok(Replay {
            head: r.head,
            steps,
            end: r.end,
        })
    }

    /// Read and check a replay file.
    pub fn read(path: &Path) -> Result<Replay, ReplayError> {
        let text = std::fs::read_to_string(path).map_err(|e| file_error(path, e.to_string()))?;
        Replay::from_text(&text, path)
    }

    /// Write the file atomically (a temporary file beside it, synced, renamed).
    pub fn write(&self, path: &Path) -> Result<(), ReplayError> {
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into());
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let write = || -> std::io::Result<()> {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(self.to_text().as_bytes())?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            file_error(path, e.to_string())
        })
    }

    /// The host's sent rows and every slot's played rows of step `i` (0-based).
    pub fn step(&self, i: usize) -> (&[i32], &[i32]) {
        self.steps[i].split_at(self.head.host_slots * self.head.action_len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Replay {
        Replay {
            head: Head {
                format: FORMAT.into(),
                version: FORMAT_VERSION,
                bridge: "toy".into(),
                bridge_version: "0.1.0".into(),
                spec_hash: "00".into(),
                config: serde_json::json!({"players": ["host", "random"]}),
                scenario: None,
                seed: 7,
                players: 2,
                host_slots: 1,
                action_len: 2,
                start_hash: "aa".into(),
            },
            steps: vec![vec![1, 0, 1, 0, 3, 2], vec![-1, 0, 2, 2, 0, 0]],
            end: End {
                terminated: true,
                truncated: false,
                winner: Some(0),
                bridge_return: vec![1.5],
                final_hash: "bb".into(),
            },
        }
    }

    #[test]
    fn a_replay_reads_back_as_written() {
        let r = sample();
        let back = Replay::from_text(&r.to_text(), Path::new("x.replay")).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.step(1), (&[-1, 0][..], &[2, 2, 0, 0][..]));
    }

    #[test]
    fn a_changed_byte_fails_the_checksum() {
        let text = sample()
            .to_text()
            .replacen("[0,1,2,1,4,3,5,2]", "[0,1,2,1,4,3,5,3]", 1);
        let e = Replay::from_text(&text, Path::new("x.replay")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("x.replay: damaged: its checksum says"),
            "{e}"
        );
    }

    #[test]
    fn files_that_are_not_replays_or_of_another_version_are_refused_by_name() {
        let p = Path::new("game.replay");
        let e = Replay::from_text("{}", p).unwrap_err().to_string();
        assert_eq!(e, "game.replay: not a replay: no checksum line");
        let mut r = sample();
        r.head.version = 99;
        let e = Replay::from_text(&r.to_text(), p).unwrap_err().to_string();
        assert_eq!(
            e,
            "game.replay: replay format version 99, this bot-host reads version 1"
        );
        let mut r = sample();
        r.head.action_len = 1;
        let e = Replay::from_text(&r.to_text(), p).unwrap_err().to_string();
        assert_eq!(
            e,
            "game.replay: step 1: index 4 is out of order or past the 3 values of a step"
        );
        let cut = &sample().to_text()[..40];
        assert!(Replay::from_text(cut, p).is_err());
    }
}
