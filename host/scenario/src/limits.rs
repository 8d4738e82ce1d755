//! The two resource limits of a scenario state (instructions per hook call, memory per state),
//! what happens when a hook fails, and the instruction budget that enforces the first limit.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicI64, Ordering};

use mlua::{HookTriggers, Lua, VmState};

/// What the runtime does when a hook raises an error or exceeds a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OnError {
    /// The call returns the error; the caller stops the run (results written so far are kept).
    #[default]
    Stop,
    /// The failing hook (or event handler) is switched off for the rest of the state's life,
    /// the error is kept for [`crate::Scenario::take_errors`], and the step goes on without it.
    DisableHook,
}

/// Resource limits of one scenario state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Lua VM instructions one hook call may execute (the file's top level, `on_init` and each
    /// hook or event handler call count separately; `require`d modules count towards the call
    /// that requires them). Enforced to within 1% (the count is checked every
    /// `max(1, min(limit / 100, 10_000))` instructions). 0 means no limit.
    pub instructions_per_call: u64,
    /// Bytes the whole Lua state may allocate. 0 means no limit.
    pub memory_bytes: usize,
    pub on_error: OnError,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            instructions_per_call: 1_000_000,
            memory_bytes: 64 << 20,
            on_error: OnError::Stop,
        }
    }
}

/// Counts the instructions of the current hook call; shared with the VM hook.
#[derive(Debug)]
pub(crate) struct Budget {
    per_call: u64,
    /// Instructions between two checks.
    stride: u32,
    remaining: AtomicI64,
    exceeded: AtomicBool,
    /// The limit error of the current call, re-raised by the sandbox's `pcall`.
    message: Mutex<String>,
}

impl Budget {
    pub(crate) fn new(per_call: u64) -> Budget {
        let stride = (per_call / 100).clamp(1, 10_000) as u32;
        Budget {
            per_call,
            stride,
            remaining: AtomicI64::new(per_call.min(i64::MAX as u64) as i64),
            exceeded: AtomicBool::new(false),
            message: Mutex::new(String::new()),
        }
    }

    /// A new hook call starts with the full budget.
    pub(crate) fn start_call(&self) {
        self.remaining
            .store(self.per_call.min(i64::MAX as u64) as i64, Ordering::Relaxed);
        self.exceeded.store(false, Ordering::Relaxed);
    }

    /// Whether the current call ran out of instructions.
    pub(crate) fn exceeded(&self) -> bool {
        self.exceeded.load(Ordering::Relaxed)
    }

    /// The limit error of the current call, if it ran out (the sandbox's `pcall` re-raises it).
    pub(crate) fn message(&self) -> Option<String> {
        self.exceeded()
            .then(|| crate::sandbox::lock(&self.message).clone())
    }

    /// Install the VM hook on `lua`. Coroutines created from Lua inherit it.
    pub(crate) fn install(lua: &Lua, budget: std::sync::Arc<Budget>) -> mlua::Result<()> {
        if budget.per_call == 0 {
            return Ok(());
        }
        let triggers = HookTriggers::new().every_nth_instruction(budget.stride);
        lua.set_global_hook(triggers, move |_, debug| {
            let left = budget
                .remaining
                .fetch_sub(budget.stride as i64, Ordering::Relaxed)
                - budget.stride as i64;
            if left > 0 {
                return Ok(VmState::Continue);
            }
            let src = debug.source();
            let file = src.short_src.as_deref().unwrap_or("?").to_owned();
            let line = debug.current_line().unwrap_or(0);
            let message = format!(
                "{file}:{line}: instruction limit exceeded ({} instructions per hook call)",
                budget.per_call
            );
            *crate::sandbox::lock(&budget.message) = message.clone();
            budget.exceeded.store(true, Ordering::Relaxed);
            Err(mlua::Error::RuntimeError(message))
        })
    }
}
