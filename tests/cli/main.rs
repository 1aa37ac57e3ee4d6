//! The `redress` command line end to end: what each command prints and its exit code,
//! every kind of bad input refused with its place, the readers fuzzed, and the real-robot
//! drivers behind `--hal` talking to fake devices, and their preflight (`redress check`).

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/fuzz.rs"]
mod fuzz_harness;

mod bad_input;
mod check;
mod commands;
mod console;
mod coverage;
mod eval_args;
mod fuzz_inputs;
mod real_hal;
mod tree_format;
mod tree_tests;
