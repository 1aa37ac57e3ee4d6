//! `redress validate`: every finding of every file, and a one-line verdict per file.
//!
//! A file is checked as what its top-level value says it is (`kind.rs`): a tree file, a
//! scenario or the procedure catalog; every kind's findings are a [`Report`], rendered
//! and counted the same way.

mod catalog;
mod checked;
mod kind;
mod located;
mod scenario;
mod tree;
mod tree_tests;

use std::path::{Path, PathBuf};

use checked::{Checked, count};

use crate::cli::diagnostics::JsonDiagnostic;
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Format, Io};
use crate::registry::registry;

/// Arguments of `redress validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Files to check: tree files (their includes are checked with them), scenario files
    /// and procedure catalogs, each recognised by its top-level `TreeFile(..)`,
    /// `Scenario(..)` or `Catalog(..)`.
    #[arg(required = true, value_name = "FILES")]
    files: Vec<PathBuf>,
    /// `text` for people, `json` (an array of findings) for editors.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Count warnings as errors: a file with any fails (exit code 2).
    #[arg(long)]
    deny_warnings: bool,
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let registry = registry();
    let mut failed = false;
    let mut json = Vec::new();
    for path in &args.files {
        let checked = kind::check(path, &registry);
        let report = &checked.report;
        failed |= report.has_errors() || (args.deny_warnings && report.warnings().next().is_some());
        match args.format {
            Format::Json => json.extend(JsonDiagnostic::all(report)),
            Format::Text => {
                write!(io.err, "{}", io.renderer.render_report(report))?;
                writeln!(io.out, "{}", summary(path, &checked, args.deny_warnings))?;
            }
        }
    }
    if args.format == Format::Json {
        serde_json::to_writer_pretty(&mut *io.out, &json)?;
        writeln!(io.out)?;
    }
    Ok(if failed { Exit::Invalid } else { Exit::Success })
}

/// `ok: x.ron (3 trees, main: hip)` or `x.ron: 2 errors, 1 warning`.
fn summary(path: &Path, c: &Checked, deny_warnings: bool) -> String {
    let r = &c.report;
    let (errors, warnings) = (r.errors().count(), r.warnings().count());
    let warned = if warnings > 0 {
        format!(", {}", count(warnings, "warning"))
    } else {
        String::new()
    };
    if errors > 0 {
        return format!("{}: {}{warned}", path.display(), count(errors, "error"));
    }
    if deny_warnings && warnings > 0 {
        return format!(
            "{}: {} (denied by --deny-warnings)",
            path.display(),
            count(warnings, "warning")
        );
    }
    format!("ok: {} ({}){warned}", path.display(), c.what)
}
