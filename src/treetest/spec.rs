//! What a test file says, read and checked: the tests, the world each runs in and the
//! expectations, each expectation with the place it is written.

use std::fmt;
use std::ops::Range;
use std::path::PathBuf;
use std::time::Duration;

use sim_hal::Scenario;

use crate::catalog::Procedure;

/// Where something is written: `file:line:column` (1-based; columns in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct At {
    /// The file, as found.
    pub file: String,
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
}

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// A test file: its tests, in the file's order.
#[derive(Clone, Debug)]
pub struct TestFile {
    /// The file, as found.
    pub path: PathBuf,
    /// Its tests.
    pub tests: Vec<TreeTest>,
}

/// What a test runs: a catalog procedure (its tree, parameters and world), or a tree file.
#[derive(Clone, Debug)]
pub enum Target {
    /// A procedure of the catalog.
    Procedure(Box<Procedure>),
    /// A tree file (resolved against the test file) and the tree in it to run (its
    /// `main` when `None`).
    Tree {
        /// The tree file.
        path: PathBuf,
        /// The tree to run.
        main: Option<String>,
    },
}

/// One test: a target in a world, run once per seed, and what must hold afterwards.
#[derive(Clone, Debug)]
pub struct TreeTest {
    /// Its name (unique in its file).
    pub name: String,
    /// Where it is written.
    pub at: At,
    /// What runs.
    pub target: Target,
    /// The world, faults and dispenser shift applied (the seed is set per case).
    pub world: Scenario,
    /// The scenario file the world came from.
    pub scenario: PathBuf,
    /// The faults the test injects (in `world`, after the scenario's own).
    pub faults: Vec<sim_hal::Fault>,
    /// The seeds, one case each (empty: one case with the world's own seed).
    pub seeds: Vec<u64>,
    /// The run is halted when still running after this much robot time.
    pub time_limit: Duration,
    /// What must hold.
    pub expect: Vec<Expectation>,
}

impl TreeTest {
    /// The seeds its cases run with.
    pub fn case_seeds(&self) -> Vec<u64> {
        if self.seeds.is_empty() {
            vec![self.world.seed]
        } else {
            self.seeds.clone()
        }
    }
}

/// One expectation and where it is written.
#[derive(Clone, Debug, PartialEq)]
pub struct Expectation {
    /// What must hold.
    pub check: Check,
    /// Where it is written.
    pub at: At,
    /// Its byte range in the test file.
    pub span: Range<usize>,
}

/// How a run ended, as a test expects it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The tree succeeded.
    Success,
    /// The tree failed.
    Failure,
    /// The tree was still running at the time limit.
    TimedOut,
    /// The robot's control loop failed.
    RobotFailure,
}

impl Outcome {
    /// Every outcome's name as written.
    pub const NAMES: [&'static str; 4] = ["Success", "Failure", "TimedOut", "RobotFailure"];

    /// The outcome of its name.
    pub fn from_name(name: &str) -> Option<Outcome> {
        [
            Outcome::Success,
            Outcome::Failure,
            Outcome::TimedOut,
            Outcome::RobotFailure,
        ]
        .into_iter()
        .find(|o| o.name() == name)
    }

    /// Its name as written.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Success => "Success",
            Outcome::Failure => "Failure",
            Outcome::TimedOut => "TimedOut",
            Outcome::RobotFailure => "RobotFailure",
        }
    }
}

/// A failure as a test expects it: each part given must match.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FailureMatch {
    /// The failure's code (`not_lifted`).
    pub code: Option<String>,
    /// The node it started at or lies in: its path, or names along it in order
    /// (`remove_dressing/peel`).
    pub node: Option<String>,
    /// Text its message must hold, each.
    pub message_contains: Vec<String>,
}

/// Which steps.
#[derive(Clone, Debug, PartialEq)]
pub enum Steps {
    /// Every step of the tree but those the test expects not to run.
    All,
    /// These.
    Named(Vec<String>),
}

/// A force bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForceBound {
    /// At most this, N.
    Newtons(f64),
    /// Below the body region's limit (ISO/TS 15066), as the envelope is set for it.
    RegionLimit,
}

impl Check {
    /// The field of `expect` it is written as.
    pub fn field(&self) -> &'static str {
        match self {
            Check::Outcome(_) => "outcome",
            Check::SafetyFault(_) => "safety_fault",
            Check::Failure(_) => "failure",
            Check::Cause(_) => "cause",
            Check::FailureSeen(_) => "failures_seen",
            Check::FaultStruck(_) => "fault_struck",
            Check::BreachesMax(_) => "breaches_max",
            Check::ArmsStill(_) => "arms_still",
            Check::StepsRun(_) => "steps_run",
            Check::StepsNotRun(_) => "steps_not_run",
            Check::StepsSucceeded(_) => "steps_succeeded",
            Check::CoverageMin(_) => "coverage_min",
            Check::WrinklesMax(_) => "wrinkles_max",
            Check::Strips(_) => "strips",
            Check::StripsReleased(_) => "strips_released",
            Check::StripLengthMinMm(_) => "strip_length_min_mm",
            Check::StripLengthMaxMm(_) => "strip_length_max_mm",
            Check::DressingOff(_) => "dressing_off",
            Check::PadOffsetMaxMm(_) => "pad_offset_max_mm",
            Check::PadFlatMin(_) => "pad_flat_min",
            Check::PeakSkinForceMax(_) => "peak_skin_force_max_n",
            Check::TimeMaxS(_) => "time_max_s",
        }
    }
}

/// What must hold after a run.
#[derive(Clone, Debug, PartialEq)]
pub enum Check {
    /// How the run ended.
    Outcome(Outcome),
    /// Whether a safety fault is still active at the end.
    SafetyFault(bool),
    /// The failure the run ended with.
    Failure(FailureMatch),
    /// The failure that made the tree abort (the one before its `SafeAbort`).
    Cause(FailureMatch),
    /// A failure seen during the run (a retried step's, the abort's cause, the end).
    FailureSeen(FailureMatch),
    /// Whether an injected fault struck.
    FaultStruck(bool),
    /// Force breaches the envelope let last longer than one control step, at most.
    BreachesMax(u64),
    /// Whether both arms stand still at the end.
    ArmsStill(bool),
    /// These steps started.
    StepsRun(Vec<String>),
    /// These steps never started.
    StepsNotRun(Vec<String>),
    /// These steps succeeded, each with the skin force it put measured (simulated).
    StepsSucceeded(Steps),
    /// Every strip's coverage, at least (0–1).
    CoverageMin(f64),
    /// Every strip's wrinkles, at most.
    WrinklesMax(usize),
    /// Strips on the skin at the end.
    Strips(usize),
    /// Whether every strip was let go of.
    StripsReleased(bool),
    /// Every strip's length, at least, mm.
    StripLengthMinMm(f64),
    /// Every strip's length, at most, mm.
    StripLengthMaxMm(f64),
    /// Whether the old dressing came off whole, its gauze with it.
    DressingOff(bool),
    /// The new pad's distance from the wound's centre, at most, mm.
    PadOffsetMaxMm(f64),
    /// The share of the new pad lying on the skin, at least (0–1).
    PadFlatMin(f64),
    /// The peak true force on the skin.
    PeakSkinForceMax(ForceBound),
    /// The run's robot time, at most, s.
    TimeMaxS(f64),
}
