//! The C side of [`export_bridge!`](crate::export_bridge): a generic vtable over any [`Bridge`].
//!
//! Every entry point turns raw pointers into checked slices (null pointers and lengths are
//! refused with a message) and runs the safe `PoolCore` under `catch_unwind`. A panic becomes
//! [`Status::PANIC`] with its message and poisons the pool; later calls answer
//! [`Status::POISONED`] until `destroy`.

use std::any::Any;
use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::OnceLock;

use bot_host_abi::{
    ABI_VERSION, BRIDGE_MAGIC, BridgeVTable, ErrorBuf, PoolPtr, Status, StepBuffers, StrView,
};

use crate::out::Planes;
use crate::pool::{PoolCore, Slices};
use crate::{Bridge, BridgeError};

/// The vtable for bridge type `B`, built at compile time by `export_bridge!`.
pub const fn vtable<B: Bridge>() -> BridgeVTable {
    BridgeVTable {
        magic: BRIDGE_MAGIC,
        abi_version: ABI_VERSION,
        struct_size: size_of::<BridgeVTable>() as u32,
        describe: describe::<B>,
        create: create::<B>,
        spec_json: spec_json::<B>,
        info_json: info_json::<B>,
        last_error: last_error::<B>,
        reset: reset::<B>,
        step: step::<B>,
        render: render::<B>,
        destroy: destroy::<B>,
    }
}

/// What a pool handle points at.
struct Pool<B> {
    core: PoolCore<B>,
    spec_json: String,
    info_json: String,
    last_error: String,
    poisoned: bool,
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".to_owned()
    }
}

fn view(s: &str) -> StrView {
    StrView {
        ptr: s.as_ptr(),
        len: s.len(),
    }
}

unsafe extern "C" fn describe<B: Bridge>() -> StrView {
    static DESCRIBE: OnceLock<String> = OnceLock::new();
    let text =
        DESCRIBE.get_or_init(
            || {
                match catch_unwind(|| serde_json::to_string(&B::describe())) {
            Ok(Ok(json)) => json,
            Ok(Err(e)) => serde_json::json!({ "error": format!("describe: {e}") }).to_string(),
            Err(p) => {
                serde_json::json!({ "error": format!("describe panicked: {}", panic_message(&*p)) })
                    .to_string()
            }
        }
            },
        );
    view(text)
}

/// Write `msg` into a host error buffer, truncated at a UTF-8 boundary.
///
/// # Safety
/// `err` is null or points to a valid `ErrorBuf` whose `ptr` is null or valid for `cap` bytes.
unsafe fn write_error(err: *mut ErrorBuf, msg: &str) {
    // SAFETY: the caller guarantees `err` is null or valid and exclusively ours for this call.
    let Some(err) = (unsafe { err.as_mut() }) else {
        return;
    };
    if err.ptr.is_null() {
        return;
    }
    let mut n = msg.len().min(err.cap);
    while !msg.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: `err.ptr` is valid for `err.cap >= n` bytes and does not overlap `msg`.
    unsafe { std::ptr::copy_nonoverlapping(msg.as_ptr(), err.ptr, n) };
    err.len = n;
}

unsafe extern "C" fn create<B: Bridge>(
    config: *const u8,
    config_len: usize,
    num_envs: u32,
    out: *mut PoolPtr,
    err: *mut ErrorBuf,
) -> Status {
    if out.is_null() || (config.is_null() && config_len != 0) {
        // SAFETY: `err` is null or a valid host buffer (ABI contract).
        unsafe { write_error(err, "create: null `out` or `config` pointer") };
        return Status::ERROR;
    }
    let bytes: &[u8] = if config_len == 0 {
        &[]
    } else {
        // SAFETY: non-null and valid for `config_len` bytes for this call (ABI contract).
        unsafe { std::slice::from_raw_parts(config, config_len) }
    };
    let built = catch_unwind(AssertUnwindSafe(|| {
        let core = PoolCore::<B>::create(bytes, num_envs as usize)?;
        let spec_json = serde_json::to_string(&core.spec)?;
        Ok::<_, BridgeError>(Pool {
            core,
            spec_json,
            info_json: String::new(),
            last_error: String::new(),
            poisoned: false,
        })
    }));
    match built {
        Ok(Ok(pool)) => {
            let ptr = Box::into_raw(Box::new(pool)) as *mut c_void;
            // SAFETY: `out` was checked non-null; the host owns it for this call.
            unsafe { *out = ptr };
            Status::OK
        }
        Ok(Err(e)) => {
            // SAFETY: `err` is null or a valid host buffer (ABI contract).
            unsafe { write_error(err, &e.0) };
            Status::ERROR
        }
        Err(p) => {
            let msg = format!("create panicked: {}", panic_message(&*p));
            // SAFETY: `err` is null or a valid host buffer (ABI contract).
            unsafe { write_error(err, &msg) };
            Status::PANIC
        }
    }
}

/// # Safety
/// `pool` is null or a live handle from `create::<B>`, not used concurrently.
unsafe fn pool_mut<'a, B>(pool: PoolPtr) -> Option<&'a mut Pool<B>> {
    // SAFETY: guaranteed by the caller.
    unsafe { (pool as *mut Pool<B>).as_mut() }
}

unsafe extern "C" fn spec_json<B: Bridge>(pool: PoolPtr) -> StrView {
    // SAFETY: ABI contract for pool handles.
    match unsafe { pool_mut::<B>(pool) } {
        Some(p) => view(&p.spec_json),
        None => view(""),
    }
}

unsafe extern "C" fn info_json<B: Bridge>(pool: PoolPtr) -> StrView {
    // SAFETY: ABI contract for pool handles.
    let Some(p) = (unsafe { pool_mut::<B>(pool) }) else {
        return view("");
    };
    if !p.poisoned {
        match catch_unwind(AssertUnwindSafe(|| p.core.bridge.info().to_string())) {
            Ok(json) => p.info_json = json,
            Err(payload) => {
                p.poisoned = true;
                p.last_error = format!("info panicked: {}", panic_message(&*payload));
                p.info_json = serde_json::json!({ "error": p.last_error }).to_string();
            }
        }
    }
    view(&p.info_json)
}

unsafe extern "C" fn last_error<B: Bridge>(pool: PoolPtr, buf: *mut u8, cap: usize) -> usize {
    // SAFETY: ABI contract for pool handles.
    let Some(p) = (unsafe { pool_mut::<B>(pool) }) else {
        return 0;
    };
    let mut e = ErrorBuf {
        ptr: buf,
        cap,
        len: 0,
    };
    // SAFETY: the host passes `buf` null or valid for `cap` bytes.
    unsafe { write_error(&mut e, &p.last_error) };
    e.len
}

/// Run `f` on a live, unpoisoned pool, turning errors and panics into a status + `last_error`.
///
/// # Safety
/// `pool` is null or a live handle from `create::<B>`.
unsafe fn guarded<B: Bridge>(
    pool: PoolPtr,
    what: &str,
    f: impl FnOnce(&mut PoolCore<B>) -> Result<(), BridgeError>,
) -> Status {
    // SAFETY: guaranteed by the caller.
    let Some(p) = (unsafe { pool_mut::<B>(pool) }) else {
        return Status::ERROR;
    };
    if p.poisoned {
        return Status::POISONED;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut p.core))) {
        Ok(Ok(())) => Status::OK,
        Ok(Err(e)) => {
            p.last_error = format!("{what}: {e}");
            Status::ERROR
        }
        Err(payload) => {
            p.poisoned = true;
            p.last_error = format!("{what} panicked: {}", panic_message(&*payload));
            Status::PANIC
        }
    }
}

/// A host slice of `len` elements, checked against the pool's `want`.
///
/// # Safety
/// `ptr` is valid for `len` elements of `T` for `'a`, unaliased.
unsafe fn slice<'a, T>(
    name: &str,
    ptr: *mut T,
    len: usize,
    want: usize,
) -> Result<&'a mut [T], BridgeError> {
    if len != want {
        return Err(BridgeError(format!(
            "buffer `{name}` has {len} elements, the pool needs {want}"
        )));
    }
    if want == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(BridgeError(format!("buffer `{name}` is null")));
    }
    // SAFETY: non-null, and the caller guarantees validity for `len` elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// # Safety
/// `out` is null or points to host buffers valid for their stated lengths during the call.
unsafe fn slices<'a, B: Bridge>(
    core: &PoolCore<B>,
    out: *const StepBuffers,
) -> Result<Slices<'a>, BridgeError> {
    // SAFETY: guaranteed by the caller.
    let Some(b) = (unsafe { out.as_ref() }) else {
        return Err(BridgeError::new("null output buffers"));
    };
    if (b.planes_f32 != 0) != core.planes_f32 {
        return Err(BridgeError(format!(
            "buffer `planes`: the pool writes {} planes",
            if core.planes_f32 { "f32" } else { "u8" }
        )));
    }
    let z = core.sizes();
    // SAFETY: for every `slice` call below, the host guarantees each pointer valid for its
    // stated length, and `slice` checks that length against the pool's own size.
    unsafe {
        let planes = if core.planes_f32 {
            Planes::F32(slice(
                "planes",
                b.planes as *mut f32,
                b.planes_len,
                z.planes,
            )?)
        } else {
            Planes::U8(slice(
                "planes",
                b.planes as *mut u8,
                b.planes_len,
                z.planes,
            )?)
        };
        Ok(Slices {
            planes,
            vector: slice("vector", b.vector, b.vector_len, z.vector)?,
            mask: slice("mask", b.mask, b.mask_len, z.mask)?,
            reward: slice("reward", b.reward, b.reward_len, z.rows)?,
            cost: slice("cost", b.cost, b.cost_len, z.rows)?,
            terminated: slice("terminated", b.terminated, b.terminated_len, z.envs)?,
            truncated: slice("truncated", b.truncated, b.truncated_len, z.envs)?,
            events: slice("events", b.events, b.events_len, z.events)?,
            event_counts: slice("event_counts", b.event_counts, b.event_counts_len, z.envs)?,
            taken: slice("taken", b.taken, b.taken_len, z.taken)?,
        })
    }
}

/// # Safety
/// `ptr` is null or valid for `n` elements.
unsafe fn input<'a, T>(name: &str, ptr: *const T, n: usize) -> Result<&'a [T], BridgeError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(BridgeError(format!("null `{name}`")));
    }
    // SAFETY: non-null and valid for `n` elements (guaranteed by the caller).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

unsafe extern "C" fn reset<B: Bridge>(
    pool: PoolPtr,
    ids: *const u32,
    n_ids: usize,
    seeds: *const u64,
    out: *const StepBuffers,
) -> Status {
    // SAFETY: `pool` is a live handle and the pointers are valid for their lengths (ABI contract).
    unsafe {
        guarded::<B>(pool, "reset", |core| {
            let ids = input("ids", ids, n_ids)?;
            let seeds = input("seeds", seeds, n_ids)?;
            let mut s = slices(core, out)?;
            core.reset(ids, seeds, &mut s)
        })
    }
}

unsafe extern "C" fn step<B: Bridge>(
    pool: PoolPtr,
    ids: *const u32,
    n_ids: usize,
    actions: *const i32,
    actions_len: usize,
    out: *const StepBuffers,
) -> Status {
    // SAFETY: `pool` is a live handle and the pointers are valid for their lengths (ABI contract).
    unsafe {
        guarded::<B>(pool, "step", |core| {
            let ids = input("ids", ids, n_ids)?;
            let actions = input("actions", actions, actions_len)?;
            let mut s = slices(core, out)?;
            core.step(ids, actions, &mut s)
        })
    }
}

unsafe extern "C" fn render<B: Bridge>(
    pool: PoolPtr,
    env: u32,
    rgb: *mut u8,
    len: usize,
) -> Status {
    // SAFETY: `pool` is a live handle; `rgb` is valid for `len` bytes (ABI contract).
    unsafe {
        guarded::<B>(pool, "render", |core| {
            if env as usize >= core.num_envs {
                return Err(BridgeError(format!(
                    "env id {env} out of range (pool has {})",
                    core.num_envs
                )));
            }
            let Some(r) = core.spec.render else {
                return Err(BridgeError::new("this bridge does not render"));
            };
            let frame = slice("rgb", rgb, len, r.width * r.height * 3)?;
            core.bridge.render(env as usize, frame)
        })
    }
}

unsafe extern "C" fn destroy<B: Bridge>(pool: PoolPtr) {
    if pool.is_null() {
        return;
    }
    // SAFETY: `pool` came from `Box::into_raw` in `create::<B>` and is destroyed once.
    let boxed = unsafe { Box::from_raw(pool as *mut Pool<B>) };
    // A panicking Drop must not unwind into C; what is left leaks in that case.
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}
