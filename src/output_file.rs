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

/// Most numbered names tried by [`create_new_numbered`] before giving up.
const MAX_NUMBERED: u32 = 10_000;

/// Create `path` as a new empty file, or when it exists the first free `stem-2.ext`,
/// `stem-3.ext`, … beside it, and return the path created: an earlier run's output is
/// never overwritten. Creating the file reserves its name, so two writers at once (the
/// cases of one batch, two batches in one folder) never pick the same one. Its folder is
/// made if missing.
pub fn create_new_numbered(path: &Path) -> io::Result<std::path::PathBuf> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    for n in 1..=MAX_NUMBERED {
        let candidate = if n == 1 {
            path.to_path_buf()
        } else {
            path.with_file_name(format!("{stem}-{n}{ext}"))
        };
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&candidate)
        {
            Ok(_) => return Ok(candidate),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(
        io::ErrorKind::AlreadyExists,
        format!(
            "{} and {MAX_NUMBERED} numbered names beside it exist already",
            path.display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_taken_gets_the_next_number_and_nothing_is_overwritten() {
        let d = tempfile::tempdir().unwrap();
        let want = d.path().join("runs").join("case.mcap");
        let first = create_new_numbered(&want).unwrap();
        assert_eq!(first, want);
        std::fs::write(&first, "kept").unwrap();
        let second = create_new_numbered(&want).unwrap();
        assert_eq!(second, d.path().join("runs").join("case-2.mcap"));
        assert_eq!(std::fs::read_to_string(&first).unwrap(), "kept");
        let third = create_new_numbered(&want).unwrap();
        assert_eq!(third, d.path().join("runs").join("case-3.mcap"));
    }
}
