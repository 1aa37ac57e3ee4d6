//! Errors other readers locate by line and column (a scenario's, the catalog's), as the
//! tree loader's findings: a [`Report`] with the file's text, rendered the same way.

use std::path::Path;

use bt_core::syntax::{FileId, Sources};
use bt_core::{Diagnostic, Report};

/// A report of `path` with no findings yet (its text read, if it can be).
pub(super) fn report(path: &Path) -> (Report, FileId) {
    let text = std::fs::read(path)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    let mut sources = Sources::default();
    let id = sources.add(path.to_path_buf(), text);
    (
        Report {
            sources,
            ..Report::default()
        },
        id,
    )
}

/// An error at 1-based `line`:`column` of `file`, spanning the word there.
pub(super) fn error_at(
    report: &Report,
    file: FileId,
    code: &'static str,
    (line, column): (usize, usize),
    message: impl Into<String>,
) -> Diagnostic {
    let f = report.sources.get(file);
    let start = f.offset(line, column);
    let word = f.text[start..]
        .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
        .unwrap_or(f.text.len() - start);
    Diagnostic::error(code, file, start..start + word, message)
}
