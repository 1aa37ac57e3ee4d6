//! One case run: a test's target in its world with one seed, recorded, through the run
//! machinery every command uses ([`run_procedure`], [`Run::execute`]), and what it left
//! to judge: the report, the simulator's truth at the end and the telemetry's counts.

use std::path::{Path, PathBuf};

use bt_core::Status;

use super::spec::{Outcome, Target, TreeTest};
use crate::error::Error;
use crate::run::{
    EndTruth, Finish, Recording, Run, RunReport, Settings, World, end_truth, load_tree,
    run_procedure,
};

/// What a case's run left to judge.
#[derive(Clone, Debug)]
pub struct Measured {
    /// How it ended.
    pub outcome: Outcome,
    /// Its report.
    pub report: RunReport,
    /// What the simulator knows at the end.
    pub truth: EndTruth,
    /// Whether an injected fault struck.
    pub fault_struck: bool,
    /// Force breaches the envelope let last longer than one control step.
    pub breaches: u64,
    /// The recording.
    pub recording: PathBuf,
}

/// Run `test` with `seed`, recorded to `recording` (`command` says why, in it).
pub fn run_case(
    test: &TreeTest,
    seed: u64,
    recording: &Path,
    command: &str,
) -> Result<Measured, Error> {
    let mut world = test.world.clone();
    world.seed = seed;
    let settings = Settings {
        max_time: test.time_limit,
        ..Settings::default()
    };
    let (ran, truth) = match &test.target {
        Target::Procedure(p) => run_procedure(p, world, Some(recording), settings)?,
        Target::Tree { path, main } => {
            let mut loaded = load_tree(path, main.as_deref())?;
            let mut w = World::simulated(world, Some(&test.scenario))?;
            let ran = Run::new(settings)
                .record(Recording {
                    path: recording.to_path_buf(),
                    command: command.to_owned(),
                    files: loaded.files,
                })
                .execute(&mut loaded.tree, &mut w)?;
            (ran, end_truth(&mut w))
        }
    };
    let outcome = match ran.outcome.finish {
        Finish::Done(Status::Success) => Outcome::Success,
        Finish::Done(Status::Failure) => Outcome::Failure,
        Finish::Done(Status::Running) | Finish::StillRunning => Outcome::TimedOut,
        Finish::Backend(_) => Outcome::RobotFailure,
    };
    Ok(Measured {
        outcome,
        fault_struck: !ran.telemetry.faults.is_empty(),
        breaches: ran.telemetry.breaches,
        report: ran.report,
        truth,
        recording: recording.to_path_buf(),
    })
}
