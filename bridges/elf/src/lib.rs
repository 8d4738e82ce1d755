//! placeholder: the elf bridge is being written.
