//! Naming the bridge that crashed the process.
//!
//! Bridges run in the host's process (ARCHITECTURE.md, "Bridges run in process"): a bridge
//! that dereferences a bad pointer or aborts takes the process with it, and nothing can
//! undo that. What this module guarantees is that the death is never silent and never a
//! hang: a handler for the fatal signals (SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT) writes
//! one line to stderr naming the plugin (name and file) and the ABI call the faulting thread
//! was in, or, for a fault outside every plugin call, the plugins that were loaded. It then
//! hands the signal on: to the handler that was there before (Rust's stack-overflow report)
//! and finally to the default action, so the process still dies of that signal, with its
//! exit status and core dump.
//!
//! The signals it handles are synchronous (delivered to the faulting thread), so the call in
//! flight is a thread-local word that [`CallGuard`] sets around every call into a bridge:
//! no lock, no shared cache line on the step path. The handler only reads statics and that
//! word and calls `write(2)`, `sigaction(2)` and `raise(3)`, all async-signal-safe.

use std::cell::Cell;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// How many loaded plugins a crash report can name (more still load; they go unnamed).
const SLOTS: usize = 16;

/// The signals whose default action kills the process for a fault in the code it ran.
const FATAL: [(libc::c_int, &str); 5] = [
    (libc::SIGSEGV, "SIGSEGV (invalid memory access)"),
    (libc::SIGBUS, "SIGBUS (bus error)"),
    (libc::SIGILL, "SIGILL (illegal instruction)"),
    (libc::SIGFPE, "SIGFPE (arithmetic fault)"),
    (libc::SIGABRT, "SIGABRT (abort)"),
];

/// The file of every registered plugin, set before it is opened.
static FILES: [OnceLock<Box<[u8]>>; SLOTS] = [const { OnceLock::new() }; SLOTS];
/// The name its `describe` gives, set once that has been read.
static NAMES: [OnceLock<Box<[u8]>>; SLOTS] = [const { OnceLock::new() }; SLOTS];
static REGISTERED: AtomicUsize = AtomicUsize::new(0);
/// The handlers that were installed before ours, one per entry of [`FATAL`].
static PREVIOUS: [OnceLock<libc::sigaction>; FATAL.len()] =
    [const { OnceLock::new() }; FATAL.len()];
/// Only the first fatal signal is reported (an abort after a stack-overflow report is not).
static REPORTED: AtomicBool = AtomicBool::new(false);
/// Set once that report is written: a second faulting thread (every worker of a pool can hit
/// the same bug at once) waits for it rather than killing the process mid-line.
static WRITTEN: AtomicBool = AtomicBool::new(false);

thread_local! {
    /// `slot << 8 | call` of the bridge call this thread is in; 0 outside every call.
    static IN_CALL: Cell<u32> = const { Cell::new(0) };
}

/// The ABI calls a crash can be attributed to.
#[derive(Debug, Clone, Copy)]
#[repr(u8)]
pub(crate) enum Call {
    Load = 1,
    Create,
    Reset,
    Step,
    Info,
    Render,
    Destroy,
    LastError,
}

impl Call {
    fn name(code: u32) -> &'static str {
        match code {
            1 => "loading (entry point or describe)",
            2 => "create",
            3 => "reset",
            4 => "step",
            5 => "info_json",
            6 => "render",
            7 => "destroy",
            8 => "last_error",
            _ => "an ABI call",
        }
    }
}

/// The report slot of one loaded plugin; `None` once [`SLOTS`] plugins are registered.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Slot(Option<u32>);

/// Install the handlers (once per process) and register a plugin file about to be opened.
pub(crate) fn register(path: &std::path::Path) -> Slot {
    install();
    let i = REGISTERED.fetch_add(1, Ordering::Relaxed);
    if i >= SLOTS {
        return Slot(None);
    }
    let _ = FILES[i].set(bytes(&path.display().to_string()));
    Slot(Some(i as u32 + 1))
}

impl Slot {
    /// Record the name the plugin's `describe` gave.
    pub(crate) fn named(self, name: &str) {
        if let Some(s) = self.0 {
            let _ = NAMES[s as usize - 1].set(bytes(name));
        }
    }
}

fn bytes(s: &str) -> Box<[u8]> {
    s.as_bytes().into()
}

/// Marks this thread as inside `call` of a plugin until dropped.
#[derive(Debug)]
pub(crate) struct CallGuard(u32);

impl CallGuard {
    #[inline]
    pub(crate) fn enter(slot: Slot, call: Call) -> CallGuard {
        let word = slot.0.map_or(0, |s| s << 8 | call as u32);
        CallGuard(IN_CALL.replace(word))
    }
}

impl Drop for CallGuard {
    #[inline]
    fn drop(&mut self) {
        IN_CALL.set(self.0);
    }
}

fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        for (i, &(sig, _)) in FATAL.iter().enumerate() {
            // SAFETY: a zeroed `sigaction` is a valid value (no handler, empty mask) that
            // `sigaction(2)` overwrites with the current disposition.
            let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
            // SAFETY: as above; `new` is filled in below before use.
            let mut new: libc::sigaction = unsafe { std::mem::zeroed() };
            new.sa_sigaction = on_fatal as *const () as usize;
            new.sa_flags = libc::SA_SIGINFO | libc::SA_ONSTACK;
            // SAFETY: `new.sa_mask` is a valid sigset to initialise; `sigaction` reads `new`
            // and writes `old`, both valid for the call; the handler has the SA_SIGINFO
            // signature.
            let ok = unsafe {
                libc::sigemptyset(&mut new.sa_mask);
                libc::sigaction(sig, &new, &mut old) == 0
            };
            if ok {
                let _ = PREVIOUS[i].set(old);
            }
        }
    });
}

/// Write `bytes` to stderr, ignoring errors (there is nobody left to tell).
fn say(bytes: &[u8]) {
    // SAFETY: `bytes` is valid for its length; write(2) is async-signal-safe.
    let _ = unsafe { libc::write(2, bytes.as_ptr().cast(), bytes.len()) };
}

extern "C" fn on_fatal(sig: libc::c_int, info: *mut libc::siginfo_t, ctx: *mut libc::c_void) {
    let Some(i) = FATAL.iter().position(|&(s, _)| s == sig) else {
        return;
    };
    if !REPORTED.swap(true, Ordering::AcqRel) {
        report(FATAL[i].1, IN_CALL.get());
        WRITTEN.store(true, Ordering::Release);
    } else {
        let pause = libc::timespec {
            tv_sec: 0,
            tv_nsec: 10_000_000,
        };
        for _ in 0..200 {
            if WRITTEN.load(Ordering::Acquire) {
                break;
            }
            // SAFETY: nanosleep(2) is async-signal-safe; `pause` is valid for the call.
            unsafe { libc::nanosleep(&pause, std::ptr::null_mut()) };
        }
    }
    if let Some(old) = PREVIOUS[i].get() {
        let handler = old.sa_sigaction;
        if handler != libc::SIG_DFL && handler != libc::SIG_IGN {
            if old.sa_flags & libc::SA_SIGINFO != 0 {
                // SAFETY: the previous handler was installed with SA_SIGINFO, so it has this
                // signature; it gets the arguments this handler got.
                let f: extern "C" fn(libc::c_int, *mut libc::siginfo_t, *mut libc::c_void) =
                    unsafe { std::mem::transmute(handler) };
                f(sig, info, ctx);
            } else {
                // SAFETY: without SA_SIGINFO the handler has the one-argument signature.
                let f: extern "C" fn(libc::c_int) = unsafe { std::mem::transmute(handler) };
                f(sig);
            }
        }
    }
    // The previous handler returned (or there was none): die of the signal itself.
    // SAFETY: resetting to the default action and raising are async-signal-safe, and the
    // zeroed `sigaction` with SIG_DFL is a valid argument.
    unsafe {
        let mut dfl: libc::sigaction = std::mem::zeroed();
        dfl.sa_sigaction = libc::SIG_DFL;
        libc::sigaction(sig, &dfl, std::ptr::null_mut());
        libc::raise(sig);
    }
}

/// The one line of a crash report (several `write`s, no allocation).
fn report(signal: &str, in_call: u32) {
    say(b"\nbot-host: fatal signal ");
    say(signal.as_bytes());
    let slot = (in_call >> 8) as usize;
    if (1..=SLOTS).contains(&slot) && FILES[slot - 1].get().is_some() {
        say(b" inside ");
        plugin(slot - 1);
        say(b", during `");
        say(Call::name(in_call & 0xff).as_bytes());
        say(b"`: the bridge crashed the process\n");
        return;
    }
    say(b" outside every plugin call; plugins loaded:");
    let mut any = false;
    for i in (0..SLOTS).filter(|&i| FILES[i].get().is_some()) {
        say(if any { b", " } else { b" " });
        plugin(i);
        any = true;
    }
    if !any {
        say(b" none");
    }
    say(b"\n");
}

/// `plugin `name` (file)`, or `plugin file` before its name is known.
fn plugin(i: usize) {
    say(b"plugin ");
    if let Some(name) = NAMES[i].get() {
        say(b"`");
        say(name);
        say(b"` (");
        say(FILES[i].get().map_or(&[][..], |f| &f[..]));
        say(b")");
    } else {
        say(FILES[i].get().map_or(&[][..], |f| &f[..]));
    }
}
