//! The summary for people: one line per test file, then every case that failed with each
//! expectation that did not hold (as written, with its `file:line:col`), what was
//! measured, and the path of the run's recording; then the totals.

use std::io::{self, Write};
use std::path::PathBuf;
use std::time::Duration;

use super::runner::CaseResult;

/// The counts of a batch of results.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Totals {
    /// Cases.
    pub cases: usize,
    /// Cases whose every expectation held.
    pub passed: usize,
    /// Cases that ran and missed an expectation.
    pub failed: usize,
    /// Cases that could not run.
    pub errors: usize,
}

impl Totals {
    /// The counts of `results`.
    pub fn of(results: &[CaseResult]) -> Totals {
        let mut t = Totals {
            cases: results.len(),
            ..Totals::default()
        };
        for r in results {
            match &r.result {
                Ok(j) if j.misses.is_empty() => t.passed += 1,
                Ok(_) => t.failed += 1,
                Err(_) => t.errors += 1,
            }
        }
        t
    }

    /// Whether every case passed.
    pub fn all_passed(&self) -> bool {
        self.passed == self.cases
    }
}

/// Write the summary of `results`; `wall` is how long they took, when known.
pub fn write_summary(
    out: &mut dyn Write,
    results: &[CaseResult],
    wall: Option<Duration>,
) -> io::Result<()> {
    let mut files: Vec<&PathBuf> = Vec::new();
    for r in results {
        if !files.contains(&&r.file) {
            files.push(&r.file);
        }
    }
    for f in &files {
        let of: Vec<CaseResult> = results.iter().filter(|r| &r.file == *f).cloned().collect();
        let t = Totals::of(&of);
        writeln!(
            out,
            "{}: {} case(s), {} passed{}",
            f.display(),
            t.cases,
            t.passed,
            match (t.failed, t.errors) {
                (0, 0) => String::new(),
                (n, 0) => format!(", {n} FAILED"),
                (0, e) => format!(", {e} could not run"),
                (n, e) => format!(", {n} FAILED, {e} could not run"),
            }
        )?;
    }
    for r in results.iter().filter(|r| !r.passed()) {
        writeln!(out)?;
        match &r.result {
            Ok(j) => {
                writeln!(out, "FAILED {} at {}", r.name(), r.at)?;
                for m in &j.misses {
                    writeln!(out, "  {}: expected {}", m.at, m.expectation)?;
                    writeln!(out, "      measured: {}", m.measured)?;
                }
                writeln!(out, "  result: {}", j.result)?;
                writeln!(out, "  recording: {}", j.recording.display())?;
            }
            Err(e) => {
                writeln!(out, "ERROR {} at {}: {e}", r.name(), r.at)?;
            }
        }
    }
    let t = Totals::of(results);
    let sim: f64 = results
        .iter()
        .filter_map(|r| r.result.as_ref().ok())
        .map(|j| j.robot_time_s)
        .sum();
    writeln!(out)?;
    write!(
        out,
        "{} case(s) in {} file(s): {} passed, {} failed, {} could not run; {sim:.0} s of robot time simulated",
        t.cases,
        files.len(),
        t.passed,
        t.failed,
        t.errors
    )?;
    match wall {
        Some(w) => writeln!(out, " in {:.1} s", w.as_secs_f64()),
        None => writeln!(out),
    }
}
