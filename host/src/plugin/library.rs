//! Opening a bridge library and checking its vtable before anything else is called.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use bot_host_abi::{ABI_VERSION, BRIDGE_MAGIC, BridgeVTable, ENTRY_SYMBOL, EntryFn};
use bot_host_sdk::Describe;

use super::crash::{self, Call, CallGuard, Slot};

/// Why a file could not be used as a plugin. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("plugin `{name}` not found; searched:\n{}", list(searched))]
    NotFound {
        name: String,
        searched: Vec<PathBuf>,
    },
    #[error("{}: no such plugin file", path.display())]
    Missing { path: PathBuf },
    #[error("{}: not a loadable shared library: {source}", path.display())]
    NotALibrary {
        path: PathBuf,
        source: libloading::Error,
    },
    #[error(
        "{}: not a bot-host bridge: the library has no `{}` symbol",
        path.display(),
        symbol()
    )]
    NoEntry { path: PathBuf },
    #[error("{}: the bridge entry point returned a null vtable", path.display())]
    NullVTable { path: PathBuf },
    #[error(
        "{}: not a bot-host bridge: vtable magic is {found:#018x}, expected {expected:#018x}",
        path.display()
    )]
    BadMagic {
        path: PathBuf,
        found: u64,
        expected: u64,
    },
    #[error(
        "{}: the bridge speaks plugin ABI version {found}, this host speaks version {expected}; \
         rebuild the bridge against this host's SDK",
        path.display()
    )]
    AbiVersion {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    #[error(
        "{}: vtable is {found} bytes, ABI version {ABI_VERSION} needs {expected}",
        path.display()
    )]
    StructSize {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    #[error("{}: describe() returned invalid JSON: {message}", path.display())]
    Describe { path: PathBuf, message: String },
}

fn list(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("  {}", p.display()))
        .collect::<Vec<_>>()
        .join("\n")
}

fn symbol() -> &'static str {
    std::str::from_utf8(&ENTRY_SYMBOL[..ENTRY_SYMBOL.len() - 1]).unwrap_or("?")
}

/// The first fields of every vtable, read before the full table is trusted.
#[repr(C)]
struct Header {
    magic: u64,
    abi_version: u32,
    struct_size: u32,
}

/// An opened, checked bridge library. Cheap to clone through `Arc`; never unloaded.
#[derive(Debug)]
pub struct Plugin {
    path: PathBuf,
    /// Kept alive by every handle: the vtable and every pool point into this library.
    _library: libloading::Library,
    vtable: *const BridgeVTable,
    describe: Describe,
    /// Where a crash report finds this plugin's name.
    slot: Slot,
}

// SAFETY: the vtable is immutable static data in a library that stays loaded as long as this
// value lives; its functions are callable from any thread (pools are `Send` by the SDK contract).
unsafe impl Send for Plugin {}
// SAFETY: as above; `Plugin` exposes no interior mutability.
unsafe impl Sync for Plugin {}

impl Plugin {
    /// Open `path`, check magic, ABI version and vtable size, and read `describe`.
    pub fn load(path: &Path) -> Result<Arc<Plugin>, LoadError> {
        let path = path.to_path_buf();
        if !path.exists() {
            return Err(LoadError::Missing { path });
        }
        let slot = crash::register(&path);
        let _in_load = CallGuard::enter(slot, Call::Load);
        // SAFETY: loading a library runs its initialisers; a bot-host bridge has none beyond
        // Rust's own. This is the documented trust boundary: the user chose this file.
        let library = unsafe { libloading::Library::new(&path) }.map_err(|source| {
            LoadError::NotALibrary {
                path: path.clone(),
                source,
            }
        })?;
        // SAFETY: the symbol is declared with the ABI's `EntryFn` type; a library exporting the
        // name with another type is outside the contract (and caught by the magic check below
        // in the usual case of a data symbol).
        let entry: EntryFn = match unsafe { library.get::<EntryFn>(ENTRY_SYMBOL) } {
            Ok(sym) => *sym,
            Err(_) => return Err(LoadError::NoEntry { path }),
        };
        // SAFETY: calling the entry point is the contract's first step; it takes no arguments.
        let vtable = unsafe { entry() };
        if vtable.is_null() {
            return Err(LoadError::NullVTable { path });
        }
        // SAFETY: every vtable of every ABI version starts with this 16-byte header, so reading
        // it is valid before the version is known.
        let header = unsafe { std::ptr::read(vtable as *const Header) };
        if header.magic != BRIDGE_MAGIC {
            return Err(LoadError::BadMagic {
                path,
                found: header.magic,
                expected: BRIDGE_MAGIC,
            });
        }
        if header.abi_version != ABI_VERSION {
            return Err(LoadError::AbiVersion {
                path,
                found: header.abi_version,
                expected: ABI_VERSION,
            });
        }
        let expected = size_of::<BridgeVTable>() as u32;
        if header.struct_size != expected {
            return Err(LoadError::StructSize {
                path,
                found: header.struct_size,
                expected,
            });
        }
        // SAFETY: magic, version and size checked: the pointer is a `'static` vtable of ours.
        let describe_fn = unsafe { (*vtable).describe };
        // SAFETY: `describe` returns a view of a string that lives as long as the library.
        let text = unsafe { view_to_string(describe_fn()) };
        let describe: Describe = match serde_json::from_str(&text) {
            Ok(d) => d,
            Err(e) => {
                return Err(LoadError::Describe {
                    path,
                    message: format!("{e}: {}", truncate(&text, 200)),
                });
            }
        };
        slot.named(&describe.name);
        Ok(Arc::new(Plugin {
            path,
            _library: library,
            vtable,
            describe,
            slot,
        }))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn describe(&self) -> &Describe {
        &self.describe
    }

    pub fn name(&self) -> &str {
        &self.describe.name
    }

    /// Marks the calling thread as inside `call` of this plugin, for a crash report.
    #[inline]
    pub(crate) fn enter(&self, call: Call) -> CallGuard {
        CallGuard::enter(self.slot, call)
    }

    pub(crate) fn vtable(&self) -> &BridgeVTable {
        // SAFETY: checked in `load`; the library outlives `self`.
        unsafe { &*self.vtable }
    }
}

/// Copy a bridge-owned string.
///
/// # Safety
/// `v.ptr` is null or valid for `v.len` bytes for the duration of the call.
pub(crate) unsafe fn view_to_string(v: bot_host_abi::StrView) -> String {
    if v.ptr.is_null() || v.len == 0 {
        return String::new();
    }
    // SAFETY: guaranteed by the caller.
    let bytes = unsafe { std::slice::from_raw_parts(v.ptr, v.len) };
    String::from_utf8_lossy(bytes).into_owned()
}

fn truncate(s: &str, n: usize) -> &str {
    match s.char_indices().nth(n) {
        Some((i, _)) => &s[..i],
        None => s,
    }
}
