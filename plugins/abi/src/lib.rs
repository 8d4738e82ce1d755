//! The plugin contract between the `bot-host` binary and a bridge library.
//!
//! This crate owns the `#[repr(C)]` types and the constants that cross the dynamic-library
//! boundary, and nothing else: no dependencies, no logic, no allocation. Both sides compile
//! against it; neither may add a Rust type (`String`, `Vec`, `Box`, trait objects) to it.
//!
//! # Protocol
//!
//! A bridge is a `cdylib` that exports one symbol, [`ENTRY_SYMBOL`], of type [`EntryFn`]. It
//! returns a pointer to a `'static` [`BridgeVTable`]. The host checks, in this order, that the
//! pointer is non-null, that [`BridgeVTable::magic`] equals [`BRIDGE_MAGIC`], that
//! [`BridgeVTable::abi_version`] equals [`ABI_VERSION`] and that [`BridgeVTable::struct_size`]
//! equals `size_of::<BridgeVTable>()`, before it reads any other field.
//!
//! Memory: whoever allocates frees. Strings handed out by the bridge ([`StrView`]) stay owned by
//! the bridge; `describe` strings live as long as the library (the host never unloads it), pool
//! strings (`spec_json`, `info_json`) until the next call on that pool. Every buffer the bridge
//! writes into ([`StepBuffers`], render frames, error buffers) is owned by the host.
//!
//! Batching: a pool holds `num_envs` environments. Each environment has `host_slots` player slots
//! driven by the host (an agent) and possibly more driven by the bridge (a built-in bot). Buffers
//! are always sized for the whole pool and indexed by environment id; `reset` and `step` touch only
//! the rows of the ids they are given. Row `r = env * host_slots + slot` holds per-slot data
//! (observation, mask, action, reward, cost); terminated, truncated and events are per env.
//!
//! Bridge bots (ABI 2): every step reports the action each player slot played, in the encoding
//! a host agent would use, in [`StepBuffers::taken`] (`env * players + player`, all slots in game
//! order). A host slot may also have a *stand-in*, a bridge bot named in the config's
//! `stand_ins`: an action row whose first value is [`ACTION_DELEGATE`] is then played by that
//! bot, and `taken` says what it chose. That is how a bridge bot can be an expert, a
//! demonstrator, or the agent whose returns the host counts.

#![no_std]

use core::ffi::c_void;

/// Name of the one exported symbol, NUL-terminated for `dlsym`.
pub const ENTRY_SYMBOL: &[u8] = b"bot_host_bridge_v1\0";

/// First field of every vtable: the bytes `BOTHOSTB` read as a little-endian `u64`.
pub const BRIDGE_MAGIC: u64 = u64::from_le_bytes(*b"BOTHOSTB");

/// Bumped on every change to any type in this crate.
pub const ABI_VERSION: u32 = 2;

/// In the first value of a host slot's action row: let the slot's stand-in bot play this step.
pub const ACTION_DELEGATE: i32 = -1;

/// In [`StepBuffers::taken`]: no action is known for this slot this step (an outside driver, or
/// nothing was stepped).
pub const ACTION_UNKNOWN: i32 = -1;

/// The type of [`ENTRY_SYMBOL`].
pub type EntryFn = unsafe extern "C" fn() -> *const BridgeVTable;

/// Result of every fallible entry point.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Status(pub i32);

impl Status {
    /// The call succeeded.
    pub const OK: Status = Status(0);
    /// The bridge refused the call (bad config, bad action, bad buffer); see `last_error`.
    pub const ERROR: Status = Status(1);
    /// The bridge panicked; the pool is now poisoned and only `last_error`/`destroy` are valid.
    pub const PANIC: Status = Status(2);
    /// An earlier panic poisoned this pool.
    pub const POISONED: Status = Status(3);

    /// Whether this is [`Status::OK`].
    pub const fn is_ok(self) -> bool {
        self.0 == 0
    }
}

/// A borrowed UTF-8 string owned by the bridge.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct StrView {
    pub ptr: *const u8,
    pub len: usize,
}

/// A host-owned byte buffer the bridge writes an error message into (truncated to `cap`).
#[repr(C)]
#[derive(Debug)]
pub struct ErrorBuf {
    pub ptr: *mut u8,
    pub cap: usize,
    /// Set by the bridge: bytes written.
    pub len: usize,
}

/// Kinds of [`Event`]. Bridges may define kinds from [`event_kind::EVENT_BRIDGE_DEFINED`] upward.
pub mod event_kind {
    pub const UNIT_CREATED: u32 = 1;
    pub const UNIT_DIED: u32 = 2;
    pub const DAMAGE: u32 = 3;
    pub const RESOURCE_GATHERED: u32 = 4;
    pub const BUILDING_DONE: u32 = 5;
    pub const HAZARD_TOUCHED: u32 = 6;
    /// `player` is the winner's slot, or -1 for a draw. Sent with the episode's last step (the
    /// one that sets `terminated` or `truncated`), where the host reads it.
    pub const GAME_OVER: u32 = 7;
    /// A player lost health / lives (`value` = amount).
    pub const LIFE_LOST: u32 = 8;
    /// An order of a player was refused by the rules (`value` = action index).
    pub const ACTION_FAILED: u32 = 9;
    /// A taxi (or other carrier) picked up goods: `player` is the slot it belongs to (-1 for
    /// none, e.g. a bridge-driven co-agent), `unit` the carrier's index, `x`/`y` the cell,
    /// `value` the carrier's pickups so far this episode.
    pub const PICKUP: u32 = 10;
    /// A carrier delivered goods: fields as [`PICKUP`], `value` its deliveries so far.
    pub const DELIVERY: u32 = 11;
    /// A carrier was destroyed in a collision: `player` its slot (-1 for none), `unit` its
    /// index, `x`/`y` the cell where it happened, `value` the bridge's cause code (warehouse:
    /// 1 it drove into the wall, 2 it drove into another carrier, 3 another drove into it).
    pub const COLLISION: u32 = 12;
    pub const EVENT_BRIDGE_DEFINED: u32 = 1000;
}

/// One compact game event. Fields a kind does not use are -1 (integers) or 0.0 (`value`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Event {
    pub kind: u32,
    /// Player slot the event concerns (the actor, the owner, the winner).
    pub player: i32,
    /// Bridge-defined unit type or id.
    pub unit: i32,
    pub x: i32,
    pub y: i32,
    pub value: f32,
}

/// Host-owned structure-of-arrays outputs of one pool, sized for the whole pool.
///
/// Lengths are element counts. With `E = num_envs`, `S = host_slots` and the sizes from the spec:
/// `planes_len = E*S*C*H*W` (bytes for u8 planes, `f32`s otherwise, see `planes_f32`),
/// `vector_len = E*S*F`, `mask_len = E*S*mask_per_row`, `reward_len = cost_len = E*S`,
/// `terminated_len = truncated_len = E`, `event_counts_len = E`,
/// `events_len = E*max_events_per_step`, `taken_len = E*P*action_len` with `P` the number of
/// player slots (all drivers).
#[repr(C)]
#[derive(Debug)]
pub struct StepBuffers {
    /// Points at `u8` planes when `planes_f32 == 0`, at `f32` planes otherwise.
    pub planes: *mut c_void,
    pub planes_len: usize,
    pub planes_f32: u8,
    pub vector: *mut f32,
    pub vector_len: usize,
    pub mask: *mut u8,
    pub mask_len: usize,
    pub reward: *mut f32,
    pub reward_len: usize,
    pub cost: *mut f32,
    pub cost_len: usize,
    pub terminated: *mut u8,
    pub terminated_len: usize,
    pub truncated: *mut u8,
    pub truncated_len: usize,
    pub events: *mut Event,
    pub events_len: usize,
    /// Per env: events written this call; may exceed the capacity, in which case the extra
    /// events were dropped and the host can count them.
    pub event_counts: *mut u32,
    pub event_counts_len: usize,
    /// Per env and player slot (game order): the action that slot played on this step, in the
    /// host's encoding; [`ACTION_UNKNOWN`] where nobody knows (outside drivers).
    pub taken: *mut i32,
    pub taken_len: usize,
}

/// Opaque pool handle owned by the bridge; freed only by `destroy`.
pub type PoolPtr = *mut c_void;

/// The table of entry points. Field order is part of the ABI.
#[repr(C)]
#[derive(Debug)]
pub struct BridgeVTable {
    pub magic: u64,
    pub abi_version: u32,
    /// `size_of::<BridgeVTable>()` as the bridge was compiled.
    pub struct_size: u32,

    /// JSON: `{"name","version","description","bots":[..],"best":..,"options":{..}}`.
    pub describe: unsafe extern "C" fn() -> StrView,
    /// Create a pool of `num_envs` environments from a JSON config. On success writes the
    /// handle to `out`; on failure writes a message to `err`.
    pub create: unsafe extern "C" fn(
        config: *const u8,
        config_len: usize,
        num_envs: u32,
        out: *mut PoolPtr,
        err: *mut ErrorBuf,
    ) -> Status,
    /// JSON `EnvSpec` of the pool, valid until the next call on the pool.
    pub spec_json: unsafe extern "C" fn(pool: PoolPtr) -> StrView,
    /// JSON info (statistics, per-env episode data), valid until the next call on the pool.
    pub info_json: unsafe extern "C" fn(pool: PoolPtr) -> StrView,
    /// Copy the message of the last failed call into `buf`; returns the bytes written.
    pub last_error: unsafe extern "C" fn(pool: PoolPtr, buf: *mut u8, cap: usize) -> usize,
    /// Reset the environments in `ids` with one seed each.
    pub reset: unsafe extern "C" fn(
        pool: PoolPtr,
        ids: *const u32,
        n_ids: usize,
        seeds: *const u64,
        out: *const StepBuffers,
    ) -> Status,
    /// Step the environments in `ids`. `actions` is pool-sized: `E*S*action_len` `i32`s; a row
    /// starting with [`ACTION_DELEGATE`] is played by the slot's stand-in bot.
    pub step: unsafe extern "C" fn(
        pool: PoolPtr,
        ids: *const u32,
        n_ids: usize,
        actions: *const i32,
        actions_len: usize,
        out: *const StepBuffers,
    ) -> Status,
    /// Write the RGB frame (`height*width*3` bytes, from the spec's `render`) of one env.
    pub render: unsafe extern "C" fn(pool: PoolPtr, env: u32, rgb: *mut u8, len: usize) -> Status,
    /// Free the pool. Valid on a poisoned pool. The handle is dangling afterwards.
    pub destroy: unsafe extern "C" fn(pool: PoolPtr),
}
