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
        let text = f.line_text(line);
        let width = f
            .text
            .get(self.span.clone())
            .map(|s| s.chars().take_while(|c| *c != '\n').count())
            .unwrap_or(1);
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
