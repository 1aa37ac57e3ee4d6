//! A tree-test file (`*.test.ron`), read as `redress test` reads it: its tests, the trees,
//! procedures and worlds they name, and their expectations.

use std::path::Path;

use bt_core::Registry;

use super::checked::{Checked, count};
use super::located::report;
use crate::catalog;
use crate::run::Robot;
use crate::treetest::load;

/// Check a tree-test file; a `procedure:` of a file that names no catalog is looked up in
/// the catalog `redress test` would use.
pub(super) fn check(path: &Path, _: &Registry<Robot>) -> Checked {
    let default = catalog::find(None).unwrap_or_else(|_| catalog::DEFAULT_PATH.into());
    match load(&[path.to_path_buf()], &default) {
        Ok(plan) => Checked {
            report: report(path).0,
            what: format!("tree tests: {}", count(plan.cases().len(), "case")),
        },
        Err(e) => Checked {
            report: e.report,
            what: "tree tests".into(),
        },
    }
}
