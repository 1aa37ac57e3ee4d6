//! The `redress` command line end to end: what each command prints and its exit code,
//! every kind of bad input refused with its place, and the readers fuzzed. The real-robot
//! drivers against fake devices, whose verdicts depend on the wall clock, are in
//! `tests/realtime`.

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/fuzz.rs"]
mod fuzz_harness;

/// Held by the tests that load both cores for seconds (a browser each), so that two
/// Chromiums never run side by side on a 2-core machine.
pub(crate) static ONE_BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// [`ONE_BROWSER`], whether or not a test that held it failed.
pub(crate) fn one_browser() -> std::sync::MutexGuard<'static, ()> {
    ONE_BROWSER.lock().unwrap_or_else(|p| p.into_inner())
}

mod bad_input;
mod commands;
mod console;
mod coverage;
mod eval_args;
mod fuzz_inputs;
mod lerobot;
mod tree_format;
mod tree_tests;
