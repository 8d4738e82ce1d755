//! Test plugin: exports a vtable with the right magic but ABI version 1, as a bridge built
//! against the SDK before ABI 2 (bridge bots reporting their actions) would, so the host must
//! refuse it naming both versions instead of reading a vtable of another shape.

use bot_host_abi::BridgeVTable;

/// The header of a vtable from ABI version 1; a correct host reads nothing past it.
#[repr(C)]
#[derive(Debug)]
pub struct FutureHeader {
    magic: u64,
    abi_version: u32,
    struct_size: u32,
}

static TABLE: FutureHeader = FutureHeader {
    magic: bot_host_abi::BRIDGE_MAGIC,
    abi_version: 1,
    struct_size: 4096,
};

/// Entry point of a bridge built for an ABI this host no longer speaks.
#[unsafe(no_mangle)]
pub extern "C" fn bot_host_bridge_v1() -> *const BridgeVTable {
    (&raw const TABLE).cast()
}
