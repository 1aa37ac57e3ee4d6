//! The real-robot drivers behind `--hal` talking to fake devices on loopback (an ATI Net
//! F/T and an RH56 hand over Modbus-TCP), their preflight (`redress check`), and a
//! console run on them (`redress serve --hal`).
//!
//! Their verdicts depend on the wall clock: a fake F/T streams 7000 records/s and the
//! hand is polled every 10 ms. They have their own test binary, and take turns in it, so
//! that no simulation or browser test shares the 2 cores with them (cargo runs test
//! binaries one after another). In the command-line binary, next to the simulation
//! tests, a starved fake hand once missed its 30 ms deadline in 5 of 372 looks.

#[path = "../common/mod.rs"]
mod common;
// The console's test server, for `redress serve --hal` on the fakes.
#[allow(dead_code)]
#[path = "../cli/console/server.rs"]
mod console_server;

mod check;
mod console;
mod real_hal;
mod rig;

/// Held by every test here for its whole length: one at a time.
static ALONE: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// [`ALONE`], whether or not a test that held it failed.
pub(crate) fn alone() -> std::sync::MutexGuard<'static, ()> {
    ALONE.lock().unwrap_or_else(|p| p.into_inner())
}

/// How many times a check that must pass is tried. A virtual machine can stall a fake's
/// thread for longer than the F/T's 20 ms deadline (measured on an otherwise idle
/// machine: 4 of 11 runs of this binary failed once, two of them on 20.2 and 21.9 ms
/// gaps), and the preflight rightly fails on one such gap. A broken driver or preflight
/// fails every attempt.
const ATTEMPTS: usize = 3;

/// Run `redress ARGS` until it exits 0, at most [`ATTEMPTS`] times; the last output.
/// Each failed attempt is printed, so that a flaky rig shows in the test's log.
pub(crate) fn until_it_passes(args: &[&str]) -> std::process::Output {
    let mut last = common::redress(args);
    for attempt in 2..=ATTEMPTS {
        if last.status.success() {
            break;
        }
        eprintln!(
            "attempt {} of {ATTEMPTS} failed:\n{}",
            attempt - 1,
            common::all(&last)
        );
        last = common::redress(args);
    }
    last
}
