//! The `redress` command line end to end: what each command prints and its exit code,
//! every kind of bad input refused with its place, the readers fuzzed, and the real-robot
//! drivers behind `--hal` talking to fake devices, and their preflight (`redress check`).

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/fuzz.rs"]
mod fuzz_harness;

/// Held by the tests whose verdict depends on the wall clock (the real drivers' streaming
/// rates against fake devices on loopback) and by the ones that load both cores for
/// seconds (a browser): a 2-core machine runs the test threads side by side, and a fake
/// F/T sensor starved by Chromium misses its 20 ms deadline.
pub(crate) static WALL_CLOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// [`WALL_CLOCK`], whether or not a test that held it failed.
pub(crate) fn wall_clock() -> std::sync::MutexGuard<'static, ()> {
    WALL_CLOCK.lock().unwrap_or_else(|p| p.into_inner())
}

mod bad_input;
mod check;
mod commands;
mod console;
mod coverage;
mod eval_args;
mod fuzz_inputs;
mod lerobot;
mod real_hal;
mod tree_format;
mod tree_tests;
