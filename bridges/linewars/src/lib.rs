//! placeholder: the linewars bridge is being written.
