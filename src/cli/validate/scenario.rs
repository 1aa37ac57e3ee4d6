//! A scenario file, read as `redress run --scenario` reads it, and the mesh it names.

use std::path::Path;

use bt_core::Registry;
use hal::input_file::locate;
use sim_hal::{Scenario, SimError};

use super::checked::Checked;
use super::located::{error_at, report};
use crate::run::Robot;

/// Check a scenario file: its values, and that its mesh (relative to it) is a file.
pub(super) fn check(path: &Path, _: &Registry<Robot>) -> Checked {
    let (mut report, file) = report(path);
    let what = match Scenario::load(path) {
        Ok(s) => {
            if let Some(mesh) = s.mesh.as_ref().filter(|m| !m.is_file()) {
                let at = locate(&report.sources.get(file).text, "mesh");
                let d = error_at(
                    &report,
                    file,
                    "missing-file",
                    at,
                    format!(
                        "mesh: no file {} (the path is relative to the scenario file)",
                        mesh.display()
                    ),
                );
                report.diagnostics.push(d);
            }
            format!("scenario: {:?}, seed {}", s.site, s.seed)
        }
        Err(e) => {
            let (at, message) = match e {
                SimError::Scenario {
                    line,
                    column,
                    message,
                    ..
                } => ((line, column), message),
                other => ((1, 1), other.to_string()),
            };
            let d = error_at(&report, file, "scenario", at, message);
            report.diagnostics.push(d);
            "scenario".into()
        }
    };
    Checked { report, what }
}
