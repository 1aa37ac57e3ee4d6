//! `redress demos export --lerobot DIR` and `redress demos import --lerobot DIR`: the
//! printing around `demos::lerobot`, or, in a build without the `lerobot` feature, the
//! error that says how to get it.

use std::path::Path;

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};

/// Write the demonstration file `demos` as a LeRobot dataset in `dir`.
#[cfg(feature = "lerobot")]
pub(super) fn export(demos: &Path, dir: &Path, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let (episodes, meta) = match crate::demos::read_episodes(demos) {
        Ok(x) => x,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    match crate::demos::lerobot::export(dir, &episodes, &meta) {
        Ok(x) => {
            writeln!(
                io.out,
                "{} episodes, {} frames, {} data file{}, {:.1} MB: LeRobot dataset {} ({})",
                x.episodes,
                x.frames,
                x.data_files,
                if x.data_files == 1 { "" } else { "s" },
                x.bytes as f64 / 1e6,
                crate::demos::lerobot::CODEBASE_VERSION,
                dir.display()
            )?;
            Ok(Exit::Success)
        }
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            Ok(Exit::Invalid)
        }
    }
}

/// Read the LeRobot dataset in `dir` into the new demonstration file `out`.
#[cfg(feature = "lerobot")]
pub(super) fn import(dir: &Path, out: &Path, io: &mut Io<'_>) -> Result<Exit, CliError> {
    if let Err(e) = crate::output_file::refuse_existing(out) {
        writeln!(io.err, "error: {e}")?;
        return Ok(Exit::Invalid);
    }
    let (episodes, meta) = match crate::demos::lerobot::import(dir) {
        Ok(x) => x,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    if let Some(parent) = out.parent().filter(|d| !d.as_os_str().is_empty())
        && let Err(e) = std::fs::create_dir_all(parent)
    {
        writeln!(io.err, "error: cannot create {}: {e}", parent.display())?;
        return Ok(Exit::Invalid);
    }
    if let Err(e) = crate::demos::write_episodes(out, &episodes, &meta) {
        writeln!(io.err, "error: {e}")?;
        return Ok(Exit::Invalid);
    }
    let steps: usize = episodes.iter().map(|e| e.steps.len()).sum();
    writeln!(
        io.out,
        "{} episodes, {steps} steps: {}",
        episodes.len(),
        out.display()
    )?;
    Ok(Exit::Success)
}

#[cfg(not(feature = "lerobot"))]
fn without_feature(io: &mut Io<'_>) -> Result<Exit, CliError> {
    writeln!(
        io.err,
        "error: this redress was built without LeRobot datasets; build it with `cargo build --release --features lerobot`"
    )?;
    Ok(Exit::Invalid)
}

/// Without the `lerobot` feature: says how to get it.
#[cfg(not(feature = "lerobot"))]
pub(super) fn export(_: &Path, _: &Path, io: &mut Io<'_>) -> Result<Exit, CliError> {
    without_feature(io)
}

/// Without the `lerobot` feature: says how to get it.
#[cfg(not(feature = "lerobot"))]
pub(super) fn import(_: &Path, _: &Path, io: &mut Io<'_>) -> Result<Exit, CliError> {
    without_feature(io)
}
