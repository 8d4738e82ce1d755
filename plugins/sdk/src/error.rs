//! The error a bridge returns; it crosses the ABI as a message.

use std::fmt;

/// A refusal from a bridge, carried to the host as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BridgeError(pub String);

impl BridgeError {
    pub fn new(message: impl Into<String>) -> Self {
        BridgeError(message.into())
    }
}

impl fmt::Display for BridgeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BridgeError {}

impl From<serde_json::Error> for BridgeError {
    fn from(e: serde_json::Error) -> Self {
        BridgeError(e.to_string())
    }
}

/// `bail!`-style early return with a formatted [`BridgeError`].
#[macro_export]
macro_rules! bridge_bail {
    ($($arg:tt)*) => { return Err($crate::BridgeError(format!($($arg)*))) };
}
