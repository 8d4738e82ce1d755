//! Test plugin: exports the entry symbol, but its vtable starts with the wrong magic number,
//! so the host must refuse it before reading any other field.

use bot_host_abi::BridgeVTable;

/// Not a `BridgeVTable` at all: only its first bytes are ever read by a correct host.
#[repr(C)]
#[derive(Debug)]
pub struct NotAVTable {
    magic: u64,
    abi_version: u32,
    struct_size: u32,
}

static TABLE: NotAVTable = NotAVTable {
    magic: u64::from_le_bytes(*b"NOTABOTH"),
    abi_version: bot_host_abi::ABI_VERSION,
    struct_size: 0,
};

/// Entry point with the right name and the wrong contents.
#[unsafe(no_mangle)]
pub extern "C" fn bot_host_bridge_v1() -> *const BridgeVTable {
    (&raw const TABLE).cast()
}
