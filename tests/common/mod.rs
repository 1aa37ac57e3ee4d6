//! Running the `redress` binary from end-to-end tests.

// Each test file uses the helpers it needs.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Run `redress ARGS` without colours. A `run` records only where a test asks it to
/// (`--record`): parallel tests must not all write `runs/<tree>-0.mcap` in the repository.
pub fn redress(args: &[&str]) -> Output {
    let mut args = args.to_vec();
    if args.first() == Some(&"run") && !args.contains(&"--record") && !args.contains(&"--no-record")
    {
        args.push("--no-record");
    }
    Command::new(env!("CARGO_BIN_EXE_redress"))
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("the redress binary runs")
}

/// Its exit code.
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exited normally")
}

/// Its standard output.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Its standard error.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Both streams, for assertion messages.
pub fn all(o: &Output) -> String {
    format!("--- stdout\n{}--- stderr\n{}", stdout(o), stderr(o))
}
