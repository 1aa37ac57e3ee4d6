//! One stress trial — a catalog procedure run whole in its randomized world — and all of
//! them in parallel, collected in input order.

use std::path::{Path, PathBuf};
use std::time::Duration;

use bt_core::Status;
use serde::{Deserialize, Serialize};

use super::spec::{Phase, StressSpec};
use crate::catalog::Procedure;
use crate::eval::common::trials::in_parallel;
use crate::run::{Finish, Ran, Settings, run_procedure};
use sim_hal::Scenario;

/// Robot time after which a trial is halted as hung: the slowest procedure (hip, four
/// strips) takes about 265 s, and retries can add a few minutes.
pub const MAX_TIME: Duration = Duration::from_secs(900);

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// The tree succeeded and no safety fault was left.
    Success,
    /// The tree failed (most often in its safe abort).
    Failure,
    /// Still running at [`MAX_TIME`].
    Timeout,
    /// The simulator's control loop failed.
    Simulator,
    /// The tree succeeded, but the safety envelope's fault was still active.
    Fault,
}

impl Verdict {
    /// The word in the CSV.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Success => "success",
            Verdict::Failure => "failure",
            Verdict::Timeout => "timeout",
            Verdict::Simulator => "simulator",
            Verdict::Fault => "fault",
        }
    }
}

/// What one trial did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StressOutcome {
    /// How it ended.
    pub verdict: Verdict,
    /// The step it failed in (for an abort, the step whose failure made the tree abort).
    pub step: Option<String>,
    /// The failure's code (for an abort, its cause's).
    pub code: Option<String>,
    /// The failure's message.
    pub message: Option<String>,
    /// Largest true skin force in each of [`Phase::ALL`], N; `None` for a phase not reached.
    pub phases: [Option<f64>; 4],
    /// Largest true skin force of the whole run, N.
    pub peak_skin_force_n: f64,
    /// Runs of ≥ 2 control steps above the envelope's limit.
    pub breaches: u64,
    /// The longest run above it, control steps.
    pub longest_breach_steps: u64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// The body region's force limit, N (ISO/TS 15066).
    pub region_limit_n: f64,
    /// Strips lying on the skin, no longer held.
    pub strips_placed: usize,
    /// The lowest coverage of those, 0..=1 (`None`: none placed).
    pub min_coverage: Option<f64>,
    /// Wrinkles in all of them.
    pub wrinkles: usize,
    /// Its recording, when kept (failed trials with `--record-failures`).
    pub recording: Option<PathBuf>,
    /// Its drawn world as a scenario file, when kept (failed trials).
    #[serde(default)]
    pub world: Option<PathBuf>,
}

/// A trial and what came of it: an outcome, or why it could not run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StressRecord {
    /// The trial.
    pub spec: StressSpec,
    /// Its outcome, or why there is none.
    pub result: Result<StressOutcome, String>,
}

/// What a trial keeps of itself beside its outcome.
#[derive(Clone, Copy, Debug, Default)]
pub struct Keep<'a> {
    /// Where the drawn world of a failed trial is written as a scenario file, which
    /// `redress run <procedure> --scenario FILE` runs again.
    pub worlds: Option<&'a Path>,
    /// Where a failed trial's recording is kept.
    pub recordings: Option<&'a Path>,
    /// Keep both for a trial that succeeded too (one trial run again by `--trial`).
    pub always: bool,
}

/// A trial's file name under a folder of worlds or recordings: index, procedure, seed.
pub fn trial_file(dir: &Path, spec: &StressSpec, id: &str, ext: &str) -> PathBuf {
    dir.join(format!("{:04}-{id}-{}.{ext}", spec.index, spec.draw.seed))
}

/// The world of trial `spec` of procedure `p`: its scenario with the trial's draw, checked.
pub fn trial_world(p: &Procedure, spec: &StressSpec) -> Result<Scenario, String> {
    let mut world = p.world(Some(spec.draw.seed)).map_err(|e| e.to_string())?;
    spec.draw.apply(&mut world);
    world
        .validate(&p.scenario.display().to_string())
        .map_err(|e| e.to_string())?;
    Ok(world)
}

/// Run one trial: procedure `p` in its world with `spec`'s draw. What `keep` asks for is
/// kept when the trial did not succeed (or always): the recording (recording every run and
/// deleting the good ones is what guarantees the file is of the very run counted) and the
/// drawn world as a scenario file.
pub fn stress_trial(
    p: &Procedure,
    spec: &StressSpec,
    keep: Keep<'_>,
) -> Result<StressOutcome, String> {
    let world = trial_world(p, spec)?;
    // Named `Scenario(..)`, as a scenario file is written, so that `redress validate`
    // knows it for one.
    let pretty = ron::ser::PrettyConfig::default().struct_names(true);
    let text = ron::ser::to_string_pretty(&world, pretty).map_err(|e| e.to_string())?;
    let path = keep.recordings.map(|d| trial_file(d, spec, &p.id, "mcap"));
    let settings = Settings {
        max_time: MAX_TIME,
        ..Settings::default()
    };
    let (ran, truth) =
        run_procedure(p, world, path.as_deref(), settings).map_err(|e| e.to_string())?;
    let mut outcome = outcome(&ran, truth.region_limit);
    let placed: Vec<_> = truth.strips.iter().filter(|s| !s.held).collect();
    outcome.strips_placed = placed.len();
    outcome.min_coverage = placed.iter().map(|s| s.coverage).reduce(f64::min);
    outcome.wrinkles = placed.iter().map(|s| s.wrinkles).sum();
    let kept = keep.always || outcome.verdict != Verdict::Success;
    if let Some(path) = path {
        if kept {
            outcome.recording = Some(path);
        } else {
            // Best effort: a file left behind costs disk space, not a result.
            let _ = std::fs::remove_file(&path);
        }
    }
    if let (Some(dir), true) = (keep.worlds, kept) {
        let file = trial_file(dir, spec, &p.id, "ron");
        std::fs::write(&file, text).map_err(|e| format!("cannot write {}: {e}", file.display()))?;
        outcome.world = Some(file);
    }
    Ok(outcome)
}

/// The outcome of a finished run (strips and recording left empty).
pub fn outcome(ran: &Ran, region_limit_n: f64) -> StressOutcome {
    let r = &ran.report;
    let t = &ran.telemetry;
    let verdict = match (&ran.outcome.finish, &t.safety_fault) {
        (Finish::Done(Status::Success), None) => Verdict::Success,
        (Finish::Done(Status::Success), Some(_)) => Verdict::Fault,
        (Finish::Done(_), _) => Verdict::Failure,
        (Finish::StillRunning, _) => Verdict::Timeout,
        (Finish::Backend(_), _) => Verdict::Simulator,
    };
    // The step that did not finish: the first failed or stopped one other than the abort
    // (which fails whenever it runs).
    let step = r
        .steps
        .iter()
        .find(|s| s.name != "abort" && (s.status == "failure" || s.status == "stopped"))
        .map(|s| s.name.clone());
    let failure = r.cause.as_ref().or(r.failure.as_ref());
    let (code, message) = match (verdict, failure) {
        (Verdict::Success, _) => (None, None),
        (_, Some(f)) => (Some(f.code.clone()), Some(f.message.clone())),
        (Verdict::Fault, None) => (Some("safety_fault".into()), t.safety_fault.clone()),
        (Verdict::Timeout, None) => (
            Some("timeout".into()),
            Some(format!("still running after {} s", MAX_TIME.as_secs())),
        ),
        (_, None) => (Some(verdict.word().into()), Some(r.result.clone())),
    };
    let mut phases = [None; 4];
    for s in &r.steps {
        let (Some(phase), Some(f)) = (Phase::of_step(&s.name), s.peak_skin_force_n) else {
            continue;
        };
        let k = phase as usize;
        phases[k] = Some(phases[k].map_or(f, |g: f64| g.max(f)));
    }
    StressOutcome {
        verdict,
        step: (verdict != Verdict::Success).then_some(step).flatten(),
        code,
        message,
        phases,
        peak_skin_force_n: r.peak_skin_force_n.unwrap_or(t.peak_skin_force),
        breaches: t.breaches,
        longest_breach_steps: t.longest_breach_steps,
        sim_time_s: r.robot_time_s,
        region_limit_n,
        strips_placed: 0,
        min_coverage: None,
        wrinkles: 0,
        recording: None,
        world: None,
    }
}

/// Run every trial of `specs` on `jobs` threads (at least one), in `specs`' order; `done`
/// is called after each, from its worker. A panicking trial is recorded as an error: one
/// broken trial must not throw the others away.
pub fn run_all<F, D>(
    specs: &[StressSpec],
    jobs: usize,
    done: D,
    trial: F,
) -> Result<Vec<StressRecord>, rayon::ThreadPoolBuildError>
where
    F: Fn(&StressSpec) -> Result<StressOutcome, String> + Sync,
    D: Fn() + Sync,
{
    let results = in_parallel(specs, jobs, "stress", done, trial, |m| {
        format!("panicked: {m}")
    })?;
    Ok(specs
        .iter()
        .zip(results)
        .map(|(spec, result)| StressRecord {
            spec: spec.clone(),
            result,
        })
        .collect())
}
