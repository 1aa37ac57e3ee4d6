//! Writing a result file (a CSV, a JSON report, a JUnit file) through a buffer.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Write `path` (created or truncated) with `write`, through a buffer.
pub fn write_file(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    write(&mut w)?;
    w.flush()
}

/// Write `value` to `path` as pretty-printed JSON.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> io::Result<()> {
    write_file(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(io::Error::other)
    })
}

/// Refuse `path` if something is there already: an output is never overwritten silently.
pub fn refuse_existing(path: &Path) -> io::Result<()> {
    if std::fs::symlink_metadata(path).is_ok() {
        return Err(exists(path));
    }
    Ok(())
}

/// Write `path`, which must not exist yet, with `write`, through a buffer.
pub fn write_new_file(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let file = File::options()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| match e.kind() {
            io::ErrorKind::AlreadyExists => exists(path),
            _ => io::Error::new(e.kind(), format!("{}: {e}", path.display())),
        })?;
    let mut w = BufWriter::new(file);
    write(&mut w)?;
    w.flush()
}

fn exists(path: &Path) -> io::Error {
    io::Error::new(
        io::ErrorKind::AlreadyExists,
        format!(
            "{} already exists: remove it or name another file (outputs are never overwritten)",
            path.display()
        ),
    )
}
