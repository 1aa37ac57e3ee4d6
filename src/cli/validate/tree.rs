//! A tree file and its includes, with the world it names checked as a scenario.

use std::path::Path;

use bt_core::syntax::FsProvider;
use bt_core::{Diagnostic, Registry};
use sim_hal::{Scenario, SimError};

use super::checked::{Checked, count};
use crate::run::Robot;

/// Check a tree file: every tree built, every finding of every file.
pub(super) fn check(path: &Path, registry: &Registry<Robot>) -> Checked {
    let mut report = bt_core::validate(registry, &FsProvider, path);
    if let Some(w) = report.world.clone()
        && w.path.is_file()
        && let Err(e) = Scenario::load(&w.path)
    {
        // The scenario's own error, at the `world` that names it.
        let why = match e {
            SimError::Scenario {
                path,
                line,
                column,
                message,
            } => format!("{path}:{line}:{column}: {message}"),
            other => other.to_string(),
        };
        report.diagnostics.push(
            Diagnostic::error("world", w.file, w.span, format!("world: {why}"))
                .with_help("`redress validate` the scenario file for the whole picture"),
        );
    }
    let main = match &report.main {
        Some(m) => format!("main: {m}"),
        None => "no main".into(),
    };
    let what = format!("{}, {main}", count(report.trees.len(), "tree"));
    Checked { report, what }
}
