//! Finding, opening and checking bridge libraries, and driving their pools.
//!
//! `unsafe` in the host lives here and only here: every call into a bridge goes through
//! [`Plugin`] (library + checked vtable) or [`Pool`] (a live pool handle + host-owned buffers).

mod crash;
mod discovery;
mod library;
mod pool;

pub use bot_host_sdk::PoolError;
pub use discovery::{SearchPath, find_plugin, plugin_file_name};
pub use library::{LoadError, Plugin};
pub use pool::{PluginPools, Pool};
