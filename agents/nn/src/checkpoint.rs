//! Checkpoints: one safetensors file holding the tensors and, in its `__metadata__`, the JSON
//! [`CheckpointMeta`] (algorithm, EnvSpec fingerprint, step, hyperparameters) and a checksum
//! of the data section. Any safetensors reader can open the file; this one refuses what it
//! cannot trust (a short file, a header that lies about sizes or offsets, a checksum mismatch,
//! a missing or misshapen variable), naming the file and what is wrong.
//!
//! Files are written atomically: to a temporary file in the same folder, synced, then renamed
//! over the target, so an existing checkpoint is either kept whole or replaced whole.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use tch::{Tensor, nn::VarStore};

use crate::NnError;
use crate::safetensors::{bad, decode, encode};
pub use crate::safetensors::{fnv1a64, remove_stale_temporaries, write_atomic};

/// The format tag in the metadata.
pub const FORMAT: &str = "bot-host-checkpoint/1";

/// What identifies the observation/action contract a network was built for.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SpecFingerprint {
    /// FNV-1a 64 of the canonical JSON of the spec's name, planes, vector and action layout.
    pub hash: String,
    /// Human-readable shape, for error messages.
    pub summary: String,
}

impl SpecFingerprint {
    pub fn of(spec: &EnvSpec) -> SpecFingerprint {
        let (p, v, a) = (&spec.planes, &spec.vector, &spec.action);
        let canon = json!({
            "name": spec.name,
            "planes": [p.channels, p.height, p.width, p.dtype, p.low, p.high, p.names],
            "vector": [v.names, v.low, v.high],
            "action": [a.layout, a.nvec, a.cells],
        });
        let summary = format!(
            "{}: planes {:?} {}x{}x{}, vector {}, action {:?} nvec {:?} x {} cells",
            spec.name,
            p.dtype,
            p.channels,
            p.height,
            p.width,
            v.len(),
            a.layout,
            a.nvec,
            a.cells
        )
        .to_lowercase();
        SpecFingerprint {
            hash: format!("{:016x}", fnv1a64(canon.to_string().as_bytes())),
            summary,
        }
    }
}

impl std::fmt::Display for SpecFingerprint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (fingerprint {})", self.summary, self.hash)
    }
}

/// Everything but the tensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckpointMeta {
    pub algorithm: String,
    pub spec: SpecFingerprint,
    pub env_steps: u64,
    pub updates: u64,
    pub wall_s: f64,
    pub hyper: Value,
    /// Learner-specific counters (episodes, cumulative cost, ...).
    #[serde(default)]
    pub extra: Value,
}

#[derive(Debug)]
pub struct Checkpoint {
    pub path: PathBuf,
    pub meta: CheckpointMeta,
    pub tensors: HashMap<String, Tensor>,
}

impl Checkpoint {
    /// Write `tensors` (f32 or i64, any device) and `meta` to `path`, atomically.
    pub fn save(
        path: &Path,
        meta: &CheckpointMeta,
        tensors: &[(String, Tensor)],
    ) -> Result<(), NnError> {
        let meta_json = serde_json::to_string(meta).map_err(|e| bad(path, e.to_string()))?;
        let mut md = serde_json::Map::new();
        md.insert("format".into(), Value::String(FORMAT.into()));
        md.insert("meta".into(), Value::String(meta_json));
        write_atomic(path, &encode(path, md, tensors)?)
    }

    /// Read and validate `path`.
    pub fn load(path: &Path) -> Result<Checkpoint, NnError> {
        let bytes = std::fs::read(path).map_err(|source| NnError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Checkpoint::from_bytes(path, &bytes)
    }

    /// Validate the contents of a checkpoint file read from `path` (named in errors).
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Checkpoint, NnError> {
        let (md, entries, data) = decode(path, bytes, FORMAT)?;
        let meta: CheckpointMeta =
            serde_json::from_str(md.get("meta").and_then(Value::as_str).unwrap_or(""))
                .map_err(|e| bad(path, format!("corrupt metadata: {e}")))?;
        let mut tensors = HashMap::new();
        for (name, k, shape, start, end) in entries {
            let t = Tensor::f_from_data_size(&data[start..end], &shape, k)?;
            tensors.insert(name, t);
        }
        Ok(Checkpoint {
            path: path.to_owned(),
            meta,
            tensors,
        })
    }

    /// Copy the variables of `vs` from the tensors named `prefix + name`; every variable must
    /// be there with its shape, and no other tensor under `prefix` and the same top-level scope
    /// (`model.` for `model.enc.conv0.weight`) may be left over.
    pub fn load_vars(&self, vs: &VarStore, prefix: &str) -> Result<(), NnError> {
        let _g = tch::no_grad_guard();
        let vars = vs.variables();
        for (name, mut var) in vars.iter().map(|(n, v)| (n, v.shallow_clone())) {
            let key = format!("{prefix}{name}");
            let src = self
                .tensors
                .get(&key)
                .ok_or_else(|| bad(&self.path, format!("tensor `{key}` is missing")))?;
            if src.size() != var.size() || src.kind() != var.kind() {
                return Err(bad(
                    &self.path,
                    format!(
                        "tensor `{key}` is {:?} {:?}; the network needs {:?} {:?}",
                        src.kind(),
                        src.size(),
                        var.kind(),
                        var.size()
                    ),
                ));
            }
            var.copy_(src);
        }
        // Tensors under the same top-level scopes as the store's variables must all be used.
        let first = |n: &str| n.split('.').next().unwrap_or("").to_owned();
        let scopes: std::collections::HashSet<String> = vars.keys().map(|n| first(n)).collect();
        if let Some(extra) = self
            .tensors
            .keys()
            .filter_map(|k| k.strip_prefix(prefix))
            .filter(|n| scopes.contains(&first(n)))
            .find(|n| !vars.contains_key(*n))
        {
            return Err(bad(
                &self.path,
                format!(
                    "tensor `{prefix}{extra}` has no place in this network (built with other hyperparameters?)"
                ),
            ));
        }
        Ok(())
    }
}

/// The variables of `vs` as `(prefix + name, tensor)`.
pub fn var_tensors(vs: &VarStore, prefix: &str) -> Vec<(String, Tensor)> {
    vs.variables()
        .into_iter()
        .map(|(n, t)| (format!("{prefix}{n}"), t))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta() -> CheckpointMeta {
        CheckpointMeta {
            algorithm: "ppo".into(),
            spec: SpecFingerprint {
                hash: "00".into(),
                summary: "s".into(),
            },
            env_steps: 7,
            updates: 1,
            wall_s: 0.5,
            hyper: json!({"lr": 1e-3}),
            extra: Value::Null,
        }
    }

    /// Protects the format: tensors and metadata survive a round trip bit for bit, and every
    /// kind of damage (truncation anywhere, a flipped data byte, a foreign file) is refused
    /// with the file named.
    #[test]
    fn round_trip_and_damage_is_refused() {
        let dir = std::env::temp_dir().join(format!("bh-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.safetensors");
        let w = Tensor::from_slice(&[1.5f32, -2.0, 3.25, 0.0, 9.0, 1e-7]).view([2, 3]);
        let s = Tensor::from_slice(&[42i64]);
        Checkpoint::save(
            &path,
            &meta(),
            &[("model.w".into(), w.shallow_clone()), ("steps".into(), s)],
        )
        .unwrap();
        let c = Checkpoint::load(&path).unwrap();
        assert_eq!(c.meta, meta());
        assert!(c.tensors["model.w"].equal(&w));
        assert_eq!(i64::try_from(&c.tensors["steps"]).unwrap(), 42);

        let good = std::fs::read(&path).unwrap();
        let check = |bytes: &[u8], want: &str| {
            let p = dir.join("bad.safetensors");
            std::fs::write(&p, bytes).unwrap();
            let e = Checkpoint::load(&p).unwrap_err().to_string();
            assert!(e.contains("bad.safetensors") && e.contains(want), "{e}");
        };
        for cut in [0, 5, 8, 40, good.len() - 1] {
            check(
                &good[..cut],
                if cut > 8 && cut > good.len() - 10 {
                    "truncated"
                } else {
                    ""
                },
            );
        }
        let mut flipped = good.clone();
        *flipped.last_mut().unwrap() ^= 1;
        check(&flipped, "checksum");
        check(b"{\"not\": \"a checkpoint\"}....", "");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Protects the spec check: shapes and names enter the fingerprint, drivers do not.
    #[test]
    fn fingerprint_sees_shapes_not_opponents() {
        use bot_host_sdk::spec::*;
        let mut spec = EnvSpec {
            name: "g".into(),
            players: vec![],
            planes: PlanesSpec {
                channels: 2,
                height: 3,
                width: 4,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec!["a".into(), "b".into()],
            },
            vector: VectorSpec {
                names: vec![],
                low: vec![],
                high: vec![],
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![5],
                cells: 1,
                names: vec![],
            },
            max_events_per_step: 0,
            max_episode_steps: None,
            render: None,
        };
        let a = SpecFingerprint::of(&spec);
        spec.players.push(PlayerSlot {
            name: "p".into(),
            driver: bot_host_sdk::spec::SlotDriver::Host,
        });
        assert_eq!(a, SpecFingerprint::of(&spec));
        spec.planes.width = 5;
        let b = SpecFingerprint::of(&spec);
        assert_ne!(a.hash, b.hash);
        assert!(b.summary.contains("2x3x5"), "{}", b.summary);
    }
}
