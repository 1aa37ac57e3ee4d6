//! The results as JUnit, through the evaluations' writer: one suite per test file, one
//! case per test and seed; a case that missed an expectation fails with the first miss
//! as its message and every miss, located, and the recording in its text.

use std::path::PathBuf;

use super::runner::CaseResult;
use crate::eval::common::junit::{Case, CaseResult as JUnitResult, Suite};

/// The document's name.
pub const DOCUMENT: &str = "redress test";

/// A suite per test file, in the order of `results`.
pub fn tests_junit(results: &[CaseResult]) -> Vec<Suite> {
    let mut files: Vec<&PathBuf> = Vec::new();
    for r in results {
        if !files.contains(&&r.file) {
            files.push(&r.file);
        }
    }
    files
        .into_iter()
        .map(|f| Suite {
            name: f.display().to_string(),
            cases: results
                .iter()
                .filter(|r| &r.file == f)
                .map(|r| Case {
                    name: r.name(),
                    classname: classname(f),
                    time_s: r.result.as_ref().map_or(0.0, |j| j.robot_time_s),
                    result: match &r.result {
                        Ok(j) if j.misses.is_empty() => JUnitResult::Passed,
                        Ok(j) => JUnitResult::Failed {
                            message: j
                                .misses
                                .first()
                                .map(|m| {
                                    format!(
                                        "{}: expected {}, measured {}",
                                        m.at, m.expectation, m.measured
                                    )
                                })
                                .unwrap_or_default(),
                            details: j
                                .misses
                                .iter()
                                .map(|m| {
                                    format!(
                                        "{}: expected {}\n  measured: {}\n",
                                        m.at, m.expectation, m.measured
                                    )
                                })
                                .chain([
                                    format!("result: {}\n", j.result),
                                    format!("recording: {}\n", j.recording.display()),
                                ])
                                .collect(),
                        },
                        Err(e) => JUnitResult::Error { message: e.clone() },
                    },
                })
                .collect(),
        })
        .collect()
}

/// `redress.test.trees.procedures.leg` for `trees/procedures/leg.test.ron`: the file's
/// path dotted, as CI systems group cases by class.
fn classname(f: &std::path::Path) -> String {
    let text = f.display().to_string();
    let text = text.strip_suffix(super::discover::SUFFIX).unwrap_or(&text);
    let parts: Vec<String> = text
        .split(['/', '\\'])
        .filter(|p| !p.is_empty() && *p != "." && *p != "..")
        .map(|p| p.replace('.', "_"))
        .collect();
    format!("redress.test.{}", parts.join("."))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_names_are_the_files_dotted() {
        assert_eq!(
            classname(std::path::Path::new("trees/procedures/leg.test.ron")),
            "redress.test.trees.procedures.leg"
        );
        assert_eq!(
            classname(std::path::Path::new("../x/a.b.test.ron")),
            "redress.test.x.a_b"
        );
    }
}
