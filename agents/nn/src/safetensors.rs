//! The safetensors container (8-byte little-endian header length, JSON header with dtype,
//! shape and data offsets per tensor plus a `__metadata__` object of strings, then the raw
//! little-endian data), written with an FNV-1a checksum of the data in the metadata and read
//! back only after every length, offset and the checksum check out. Plus atomic file writes.

use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};
use tch::{Device, Kind, Tensor};

use crate::NnError;

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

pub(crate) fn bad(path: &Path, what: impl Into<String>) -> NnError {
    NnError::Checkpoint {
        path: path.display().to_string(),
        what: what.into(),
    }
}

/// Write `bytes` to `path` atomically (temporary file, fsync, rename, fsync of the folder).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), NnError> {
    let io = |source| NnError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map_or("file".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Remove the temporaries [`write_atomic`] left in `dir` when its process was killed before
/// the rename (`.<file>.tmp-<pid>`). For a folder only one writer uses.
pub fn remove_stale_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.contains(".tmp-") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

pub fn dtype(kind: Kind) -> Option<&'static str> {
    match kind {
        Kind::Float => Some("F32"),
        Kind::Int64 => Some("I64"),
        _ => None,
    }
}

pub fn kind(dtype: &str) -> Option<Kind> {
    match dtype {
        "F32" => Some(Kind::Float),
        "I64" => Some(Kind::Int64),
        _ => None,
    }
}

/// The bytes of a safetensors file holding `tensors` (f32 or i64, any device, sorted by name)
/// with `metadata` (string values) plus the checksum of the data section.
pub fn encode(
    path: &Path,
    mut metadata: serde_json::Map<String, Value>,
    tensors: &[(String, Tensor)],
) -> Result<Vec<u8>, NnError> {
    let mut named: Vec<&(String, Tensor)> = tensors.iter().collect();
    named.sort_by(|a, b| a.0.cmp(&b.0));
    let mut header = serde_json::Map::new();
    let mut data = Vec::new();
    for (name, t) in named {
        let t = t.detach().to_device(Device::Cpu).contiguous();
        let dt = dtype(t.kind()).ok_or_else(|| {
            bad(
                path,
                format!("tensor `{name}` has unsupported kind {:?}", t.kind()),
            )
        })?;
        let start = data.len();
        let bytes = t.numel() * t.kind().elt_size_in_bytes();
        data.resize(start + bytes, 0);
        t.f_copy_data_u8(&mut data[start..], t.numel())?;
        let entry = json!({"dtype": dt, "shape": t.size(), "data_offsets": [start, data.len()]});
        if header.insert(name.clone(), entry).is_some() {
            return Err(bad(path, format!("tensor `{name}` given twice")));
        }
    }
    metadata.insert(
        "data_fnv1a64".into(),
        Value::String(format!("{:016x}", fnv1a64(&data))),
    );
    header.insert("__metadata__".into(), Value::Object(metadata));
    let mut head = Value::Object(header).to_string().into_bytes();
    while !head.len().is_multiple_of(8) {
        head.push(b' ');
    }
    let mut file = Vec::with_capacity(8 + head.len() + data.len());
    file.extend_from_slice(&(head.len() as u64).to_le_bytes());
    file.extend_from_slice(&head);
    file.extend_from_slice(&data);
    Ok(file)
}

/// `(name, kind, shape, start, end)` of one tensor in the data section.
pub type Entry = (String, Kind, Vec<i64>, usize, usize);

/// A validated file: its metadata, tensor entries (sorted by offset) and data section.
pub type Decoded<'a> = (serde_json::Map<String, Value>, Vec<Entry>, &'a [u8]);

/// Parse and validate `bytes` (read from `path`): the header length, the header JSON, the
/// `format` tag in `__metadata__`, every entry's dtype, shape and offsets (contiguous, no gap,
/// no overlap, no stray bytes) and the data checksum.
pub fn decode<'a>(path: &Path, bytes: &'a [u8], format: &str) -> Result<Decoded<'a>, NnError> {
    if bytes.len() < 8 {
        return Err(bad(
            path,
            format!(
                "truncated: {} bytes, not even the 8-byte header length",
                bytes.len()
            ),
        ));
    }
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap_or_default());
    let avail = (bytes.len() - 8) as u64;
    if n > avail {
        return Err(bad(
            path,
            format!("truncated or not a checkpoint: the header claims {n} bytes, {avail} follow"),
        ));
    }
    let (head, data) = bytes[8..].split_at(n as usize);
    let header: serde_json::Map<String, Value> = serde_json::from_slice(head)
        .map_err(|e| bad(path, format!("corrupt header (not a JSON object: {e})")))?;
    let md = header.get("__metadata__").and_then(Value::as_object);
    let field = |k: &str| md.and_then(|m| m.get(k)).and_then(Value::as_str);
    if field("format") != Some(format) {
        return Err(bad(
            path,
            format!("not a bot-host checkpoint (no `{format}` metadata)"),
        ));
    }
    let mut entries = Vec::new();
    for (name, e) in header.iter().filter(|(k, _)| *k != "__metadata__") {
        let what = |w: &str| bad(path, format!("tensor `{name}`: {w}"));
        let k = e
            .get("dtype")
            .and_then(Value::as_str)
            .and_then(kind)
            .ok_or_else(|| what("unknown dtype"))?;
        let shape: Vec<i64> = e
            .get("shape")
            .and_then(Value::as_array)
            .and_then(|a| {
                a.iter()
                    .map(|d| d.as_u64().and_then(|d| i64::try_from(d).ok()))
                    .collect()
            })
            .ok_or_else(|| what("bad shape"))?;
        let off: Vec<usize> = e
            .get("data_offsets")
            .and_then(Value::as_array)
            .and_then(|a| a.iter().map(|d| d.as_u64().map(|d| d as usize)).collect())
            .filter(|o: &Vec<usize>| o.len() == 2 && o[0] <= o[1])
            .ok_or_else(|| what("bad data_offsets"))?;
        let numel = shape
            .iter()
            .try_fold(1usize, |acc, &d| acc.checked_mul(d as usize));
        let need = numel.and_then(|n| n.checked_mul(k.elt_size_in_bytes()));
        if need != Some(off[1] - off[0]) {
            return Err(what(&format!(
                "shape {shape:?} does not fill its {} bytes",
                off[1] - off[0]
            )));
        }
        entries.push((name.clone(), k, shape, off[0], off[1]));
    }
    entries.sort_by_key(|e| e.3);
    let mut at = 0;
    for e in &entries {
        if e.3 != at || e.4 > data.len() {
            return Err(bad(
                path,
                format!(
                    "truncated or corrupt: tensor `{}` spans bytes {}..{} of a {}-byte data section",
                    e.0,
                    e.3,
                    e.4,
                    data.len()
                ),
            ));
        }
        at = e.4;
    }
    if at != data.len() {
        return Err(bad(
            path,
            format!(
                "corrupt: {} stray bytes after the last tensor",
                data.len() - at
            ),
        ));
    }
    let sum = format!("{:016x}", fnv1a64(data));
    if field("data_fnv1a64") != Some(sum.as_str()) {
        return Err(bad(
            path,
            format!(
                "corrupt: data checksum {sum} does not match the stored {}",
                field("data_fnv1a64").unwrap_or("(none)")
            ),
        ));
    }
    Ok((md.cloned().unwrap_or_default(), entries, data))
}
