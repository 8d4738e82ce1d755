//! placeholder: the scenario runtime is being written.
