//! `ScenarioError`: every failure of a scenario, naming the file, the line and the hook.

use std::path::{Path, PathBuf};

/// What went wrong, for callers that react differently (tests, `check`, hot reload).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file (or a required module) could not be read.
    Io,
    /// The Lua source does not parse (or is a binary chunk).
    Syntax,
    /// A Lua error raised while running (including every sandbox refusal).
    Runtime,
    /// The hook call exceeded [`crate::Limits::instructions_per_call`].
    InstructionLimit,
    /// The state exceeded [`crate::Limits::memory_bytes`].
    MemoryLimit,
    /// The scenario broke the API: bad `scenario.info`, bad return value, bad `cfg` field.
    Api,
    /// The scenario does not fit the pool it is bound to (other bridge, not bound yet).
    Binding,
}

/// A scenario error; displays as `file:line: in hook <name>: message`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{}{}: in hook {}: {}",
    .file.display(),
    .line.map(|l| format!(":{l}")).unwrap_or_default(),
    .hook,
    .message
)]
pub struct ScenarioError {
    /// The file the error is in (the scenario or one of its modules).
    pub file: PathBuf,
    /// The line, when Lua knows it.
    pub line: Option<u32>,
    /// `load` (the file's top level and its `require`s), `on_init`, `reward`, `on_event(KIND)`…
    pub hook: String,
    pub kind: ErrorKind,
    pub message: String,
}

/// Where an error happened, to turn an `mlua::Error` into a [`ScenarioError`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Origin<'a> {
    /// The scenario file; its folder holds every module.
    pub main: &'a Path,
    pub hook: &'a str,
    /// Line reported when the error carries none (the hook's first line).
    pub fallback_line: Option<u32>,
    /// Whether the instruction budget ran out during the call.
    pub out_of_instructions: bool,
    pub memory_limit: usize,
}

impl Origin<'_> {
    /// An error the runtime itself raises about the scenario (no Lua position).
    pub(crate) fn error(&self, kind: ErrorKind, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.main.to_owned(),
            line: self.fallback_line,
            hook: self.hook.to_owned(),
            kind,
            message: message.into(),
        }
    }

    pub(crate) fn lua(&self, err: &mlua::Error) -> ScenarioError {
        let (message, traceback, mut kind) = flatten(err);
        if self.out_of_instructions {
            kind = ErrorKind::InstructionLimit;
        }
        let message = if kind == ErrorKind::MemoryLimit {
            format!(
                "memory limit exceeded ({} bytes per scenario state): {message}",
                self.memory_limit
            )
        } else {
            message
        };
        let dir = self.main.parent().unwrap_or(Path::new("."));
        let known = |chunk: &str| -> Option<PathBuf> {
            let is_module = chunk.ends_with(".lua") && !chunk.contains(['/', '\\']);
            is_module.then(|| dir.join(chunk))
        };
        if let Some((chunk, line, rest)) = split_location(&message)
            && let Some(file) = known(chunk)
        {
            return ScenarioError {
                file,
                line: Some(line),
                hook: self.hook.to_owned(),
                kind,
                message: rest.to_owned(),
            };
        }
        let from_trace = traceback.as_deref().and_then(|tb| {
            tb.lines().find_map(|l| {
                let (chunk, line, _) = split_location(l.trim_start())?;
                Some((known(chunk)?, line))
            })
        });
        let (file, line) = match from_trace {
            Some((file, line)) => (file, Some(line)),
            None => (self.main.to_owned(), self.fallback_line),
        };
        ScenarioError {
            file,
            line,
            hook: self.hook.to_owned(),
            kind,
            message,
        }
    }
}

/// The root message of an error chain, its traceback if any, and its kind.
fn flatten(err: &mlua::Error) -> (String, Option<String>, ErrorKind) {
    use mlua::Error as E;
    match err {
        E::CallbackError { traceback, cause } => {
            let (m, tb, k) = flatten(cause);
            (m, tb.or_else(|| Some(traceback.clone())), k)
        }
        E::WithContext { cause, .. } => flatten(cause),
        E::SyntaxError { message, .. } => (message.clone(), None, ErrorKind::Syntax),
        E::MemoryError(m) => (m.clone(), None, ErrorKind::MemoryLimit),
        E::RuntimeError(m) => {
            let (msg, tb) = match m.split_once("\nstack traceback:") {
                Some((msg, tb)) => (msg.to_owned(), Some(tb.to_owned())),
                None => (m.clone(), None),
            };
            let kind = if msg.contains("not enough memory") {
                ErrorKind::MemoryLimit
            } else {
                ErrorKind::Runtime
            };
            (msg, tb, kind)
        }
        other => (other.to_string(), None, ErrorKind::Runtime),
    }
}

/// Split `chunk:line: rest` (Lua's position prefix) into its parts.
pub(crate) fn split_location(msg: &str) -> Option<(&str, u32, &str)> {
    let first_line = msg.lines().next()?;
    let bytes = first_line.as_bytes();
    let mut i = 0;
    while let Some(off) = first_line[i..].find(':') {
        let colon = i + off;
        let digits = bytes[colon + 1..]
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count();
        let end = colon + 1 + digits;
        if colon > 0 && digits > 0 && bytes.get(end) == Some(&b':') {
            let line = first_line[colon + 1..end].parse().ok()?;
            let rest = msg[end + 1..].trim_start();
            return Some((&first_line[..colon], line, rest));
        }
        i = colon + 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_lua_positions() {
        assert_eq!(
            split_location("a.lua:12: boom"),
            Some(("a.lua", 12, "boom"))
        );
        assert_eq!(
            split_location("[string \"x:y\"]:3: bad"),
            Some(("[string \"x:y\"]", 3, "bad"))
        );
        assert_eq!(split_location("no position here"), None);
    }

    #[test]
    fn displays_file_line_and_hook() {
        let e = ScenarioError {
            file: "s/x.lua".into(),
            line: Some(4),
            hook: "reward".into(),
            kind: ErrorKind::Runtime,
            message: "boom".into(),
        };
        assert_eq!(e.to_string(), "s/x.lua:4: in hook reward: boom");
    }
}
