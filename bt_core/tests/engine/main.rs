//! bt_core's integration tests, one binary: the engine through its public API, with the
//! scripted leaves of `common`.

mod alloc_free;
mod common;
mod controls;
mod decorators;
mod estimates;
mod fuzz_loader;
mod halting;
mod loader_errors;
mod port_checks;
mod ports_runtime;
mod procedure_file;
mod renamed_ports;
mod subtrees;
mod tree_ports;
