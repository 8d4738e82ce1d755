//! Test plugin: a shared library that loads fine but exports no `bot_host_bridge_v1`, so the
//! host must refuse it by name. It must never export the entry symbol.

/// An unrelated export, so the library is not empty.
#[unsafe(no_mangle)]
pub extern "C" fn testkit_no_entry_answer() -> i32 {
    42
}
