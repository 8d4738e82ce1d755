//! placeholder: the microrts bridge is being written.
