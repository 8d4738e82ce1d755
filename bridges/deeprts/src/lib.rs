//! placeholder: the deeprts bridge is being written.
