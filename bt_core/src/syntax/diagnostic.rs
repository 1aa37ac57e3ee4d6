//! Load-time findings: errors and warnings, each with a file, a span and a sentence.

use std::fmt::Write;
use std::ops::Range;

use serde::Serialize;

use super::source::{FileId, Sources};

/// How bad a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Severity {
    /// The tree cannot be run.
    Error,
    /// The tree runs, but probably not as meant.
    Warning,
}

/// One finding of the loader, located in a source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Stable short code, e.g. `unknown-node`, `syntax`, `port-type`.
    pub code: &'static str,
    /// File it is in.
    pub file: FileId,
    /// Byte range in that file.
    pub span: Range<usize>,
    /// What is wrong and what was expected.
    pub message: String,
    /// A suggestion ("did you mean …").
    pub help: Option<String>,
}

impl Diagnostic {
    /// An error.
    pub fn error(
        code: &'static str,
        file: FileId,
        span: Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        Diagnostic {
            severity: Severity::Error,
            code,
            file,
            span,
            message: message.into(),
            help: None,
        }
    }
    /// A warning.
    pub fn warning(
        code: &'static str,
        file: FileId,
        span: Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            code,
            file,
            span,
            message: message.into(),
            help: None,
        }
    }
    /// Attach a suggestion.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
    /// Attach a suggestion if there is one.
    pub fn with_help_opt(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }

    /// 1-based line and column of the start.
    pub fn line_col(&self, sources: &Sources) -> (usize, usize) {
        sources.get(self.file).line_col(self.span.start)
    }

    /// Plain-text rendering: `path:line:col: error[code]: message`, the source line, a caret
    /// line and the help. (The CLI renders the same data with colours through miette.)
    pub fn render(&self, sources: &Sources) -> String {
        let f = sources.get(self.file);
        let (line, col) = self.line_col(sources);
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let mut out = format!(
            "{}:{line}:{col}: {kind}[{}]: {}\n",
            f.path.display(),
            self.code,
            self.message
        );
        let width = f
            .text
            .get(self.span.clone())
            .map(|s| s.chars().take_while(|c| *c != '\n').count())
            .unwrap_or(1);
        let (text, col, width) = window(f.line_text(line), col, width);
        let _ = writeln!(out, "{line:>5} | {text}");
        let _ = writeln!(
            out,
            "      | {}{}",
            " ".repeat(col - 1),
            "^".repeat(width.max(1))
        );
        if let Some(h) = &self.help {
            let _ = writeln!(out, "      = help: {h}");
        }
        out
    }
}

/// Longest source line shown whole; a longer one is cut to a window around the column.
pub const MAX_SHOWN_LINE: usize = 200;

/// A line of at most about [`MAX_SHOWN_LINE`] characters around 1-based column `col`, with
/// `…` where it was cut, and the column and caret width within it: a finding on a
/// megabyte-long line shows the part that matters, not the megabyte.
pub fn window(line: &str, col: usize, width: usize) -> (String, usize, usize) {
    let n = line.chars().count();
    if n <= MAX_SHOWN_LINE {
        return (line.to_string(), col.max(1), width);
    }
    let at = col.saturating_sub(1).min(n);
    let from = at.saturating_sub(MAX_SHOWN_LINE / 4);
    let to = (from + MAX_SHOWN_LINE).min(n);
    let mut text: String = if from > 0 {
        "…".into()
    } else {
        String::new()
    };
    text.extend(line.chars().skip(from).take(to - from));
    if to < n {
        text.push('…');
    }
    let col = at - from + 1 + usize::from(from > 0);
    (text, col, width.min(to.saturating_sub(at)).max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_are_cut_to_a_window_around_the_column() {
        assert_eq!(window("abc", 2, 1), ("abc".to_string(), 2, 1));
        let line = "x".repeat(100_000) + "ERR" + &"y".repeat(100_000);
        let (text, col, width) = window(&line, 100_001, 3);
        assert!(text.chars().count() <= MAX_SHOWN_LINE + 2, "{}", text.len());
        assert!(text.starts_with('…') && text.ends_with('…'));
        assert_eq!(
            text.chars().skip(col - 1).take(width).collect::<String>(),
            "ERR"
        );
        let (text, col, _) = window(&line, 1, 1);
        assert!(!text.starts_with('…') && text.ends_with('…'));
        assert_eq!(col, 1);
        let (text, col, width) = window(&line, 500_000, 7);
        assert!(text.starts_with('…'));
        assert_eq!(
            (col, width),
            (text.chars().count() + 1, 1),
            "past the end of the line: just after it"
        );
    }
}
