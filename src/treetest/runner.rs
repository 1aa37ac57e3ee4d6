//! Running a plan: every case on the evaluations' trial pool ([`in_parallel`]), each
//! recorded to a file of its own that no earlier run's file is overwritten by, each judged
//! against its test's expectations. A case is deterministic: its world and seed alone
//! decide its run, whatever runs beside it.

use std::path::{Path, PathBuf};

use super::case::run_case;
use super::check::{Miss, check};
use super::load::{CaseSpec, Plan};
use super::spec::At;
use crate::eval::common::trials::in_parallel;
use crate::output_file::create_new_numbered;

/// How to run a plan.
#[derive(Clone, Debug)]
pub struct Options {
    /// The folder the recordings go in (one subfolder per test file).
    pub recordings: PathBuf,
    /// Cases run at once.
    pub jobs: usize,
    /// The command, for the recordings.
    pub command: String,
}

/// How a case went.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// The test file.
    pub file: PathBuf,
    /// The test's name.
    pub test: String,
    /// Where the test is written.
    pub at: At,
    /// The world's seed.
    pub seed: u64,
    /// What it measured, or why it could not run.
    pub result: Result<Judged, String>,
}

impl CaseResult {
    /// Its name in reports: the test's and the seed.
    pub fn name(&self) -> String {
        format!("{} (seed {})", self.test, self.seed)
    }

    /// Whether it ran and every expectation held.
    pub fn passed(&self) -> bool {
        self.result.as_ref().is_ok_and(|j| j.misses.is_empty())
    }
}

/// A case that ran, judged.
#[derive(Clone, Debug)]
pub struct Judged {
    /// The expectations that did not hold.
    pub misses: Vec<Miss>,
    /// How the run ended, in words (the report's).
    pub result: String,
    /// Robot time, s.
    pub robot_time_s: f64,
    /// Its recording.
    pub recording: PathBuf,
}

/// Run every case of `plan` on `o.jobs` threads; `done` is called after each.
pub fn run_plan(
    plan: &Plan,
    o: &Options,
    done: impl Fn() + Sync,
) -> Result<Vec<CaseResult>, rayon::ThreadPoolBuildError> {
    let cases = plan.cases();
    in_parallel(
        &cases,
        o.jobs,
        "test",
        done,
        |c| Ok(run_one(plan, c, o)),
        |panic: String| panic,
    )
    .map(|results| {
        results
            .into_iter()
            .zip(&cases)
            .map(|(r, c)| match r {
                Ok(done) => done,
                Err(panic) => result_of(plan, c, Err(format!("panicked: {panic}"))),
            })
            .collect()
    })
}

fn result_of(plan: &Plan, c: &CaseSpec, result: Result<Judged, String>) -> CaseResult {
    let test = plan.test(c);
    CaseResult {
        file: plan.files[c.file].path.clone(),
        test: test.name.clone(),
        at: test.at.clone(),
        seed: c.seed,
        result,
    }
}

fn run_one(plan: &Plan, c: &CaseSpec, o: &Options) -> CaseResult {
    let test = plan.test(c);
    let file = &plan.files[c.file].path;
    let want = recording_path(&o.recordings, file, &test.name, c.seed);
    let result = create_new_numbered(&want)
        .map_err(|e| format!("cannot create the recording {}: {e}", want.display()))
        .and_then(|path| {
            let command = format!("{} ({}, seed {})", o.command, test.name, c.seed);
            run_case(test, c.seed, &path, &command).map_err(|e| e.to_string())
        })
        .map(|m| Judged {
            misses: check(&test.expect, &m),
            result: m.report.result.clone(),
            robot_time_s: m.report.robot_time_s,
            recording: m.recording,
        });
    result_of(plan, c, result)
}

/// `DIR/<test file's name>/<test's name>-seed<N>.mcap`, with only file-safe characters.
fn recording_path(dir: &Path, file: &Path, test: &str, seed: u64) -> PathBuf {
    let safe = |s: &str| -> String {
        let t: String = s
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "-_".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if t.is_empty() { "test".into() } else { t }
    };
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("tests");
    let stem = name.strip_suffix(super::discover::SUFFIX).unwrap_or(name);
    dir.join(safe(stem))
        .join(format!("{}-seed{seed}.mcap", safe(test)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recordings_are_named_for_their_file_test_and_seed() {
        assert_eq!(
            recording_path(
                Path::new("runs/tests"),
                Path::new("trees/procedures/leg.test.ron"),
                "leg succeeds: five seeds",
                3
            ),
            PathBuf::from("runs/tests/leg/leg_succeeds__five_seeds-seed3.mcap")
        );
    }
}
