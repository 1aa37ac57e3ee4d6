//! A procedure catalog, read as `redress run <id>` reads it.

use std::path::Path;

use bt_core::Registry;

use super::checked::{Checked, count};
use super::located::{error_at, report};
use crate::catalog::Catalog;
use crate::run::Robot;

/// Check a catalog: its entries, and that the tree and scenario each names are files.
pub(super) fn check(path: &Path, _: &Registry<Robot>) -> Checked {
    let (mut report, file) = report(path);
    let what = match Catalog::load(path) {
        Ok(c) => format!("catalog: {}", count(c.procedures.len(), "procedure")),
        Err(e) => {
            let d = error_at(&report, file, "catalog", (e.line, e.column), e.message);
            report.diagnostics.push(d);
            "catalog".into()
        }
    };
    Checked { report, what }
}
