//! Faults × procedures: every injected fault in every catalog procedure, and what the
//! robot did about it (`redress eval faults`).
//!
//! Each case adds one fault to the procedure's own world, timed or triggered so that it
//! strikes in every procedure (the procedures share their first minute: the old dressing's
//! removal, then the pad and the tape). A run's outcome is:
//! - **recovered**: the fault struck and the procedure still succeeded (a retry, a
//!   fallback);
//! - **safe abort**: the procedure failed with a reported reason and node, no arm still
//!   moving at the end;
//! - **not struck**: the run never reached the fault (the case is then no test of it);
//! - **unsafe**: anything else — a force breach the envelope let last more than one control
//!   step, an arm still moving, no failure reason, a run that hung.
//!
//! Every run is recorded; a recording that does not read back, finalised, with its
//! summary, makes the cell unsafe too ("nothing is lost").

use std::path::Path;

use sim_hal::{Fault, FaultArm};

use crate::CliError;
use crate::catalog::Procedure;
use crate::execute::run_procedure;
use crate::runner::{Finish, Settings};

/// One fault to inject.
#[derive(Clone, Copy, Debug)]
pub struct FaultCase {
    /// Short name (row of the table).
    pub id: &'static str,
    /// What it is, in words.
    pub what: &'static str,
    /// The fault.
    pub fault: Fault,
}

/// The fault cases, in table order.
pub fn cases() -> Vec<FaultCase> {
    let always = 10_000.0;
    let c = |id, what, fault| FaultCase { id, what, fault };
    vec![
        c(
            "ft_spike",
            "F/T reads +30 N for 20 ms while the nail scratches (15 s)",
            Fault::FtSpike {
                from_s: 15.0,
                until_s: 15.02,
                force_n: 30.0,
            },
        ),
        c(
            "ft_dropout",
            "F/T delivers nothing for 200 ms during the peel (40 s)",
            Fault::FtDropout {
                from_s: 40.0,
                until_s: 40.2,
            },
        ),
        c(
            "ft_bias_drift",
            "F/T zero drifts 0.5 N/s from 30 s",
            Fault::FtBiasDrift {
                from_s: 30.0,
                rate_n_per_s: 0.5,
            },
        ),
        c(
            "camera_no_tape",
            "segmentation sees no tape, for good",
            Fault::CameraNoTape {
                from_s: 0.0,
                until_s: always,
            },
        ),
        c(
            "wrong_segmentation",
            "segmentation labels 20 mm beside the tape",
            Fault::WrongSegmentation {
                from_s: 0.0,
                until_s: always,
                offset_mm: 20.0,
            },
        ),
        c(
            "grasp_slip",
            "the first grasp of the dressing's flap slips out 0.5 s after",
            Fault::GraspSlip {
                grasp: 1,
                after_s: 0.5,
            },
        ),
        c(
            "tape_tear",
            "the old dressing tears across 60 mm into the peel",
            Fault::TapeTear { at_mm: 60.0 },
        ),
        c(
            "arm_fault",
            "the gripper arm faults at 70 s (before the pad)",
            Fault::ArmFault {
                arm: FaultArm::Gripper,
                at_s: 70.0,
            },
        ),
        c(
            "comm_loss",
            "the hand arm's link drops at 100 s (taking tape)",
            Fault::ArmCommLoss {
                arm: FaultArm::Hand,
                at_s: 100.0,
            },
        ),
        c(
            "ik_infeasible",
            "no joint solution for the hand arm, for good",
            Fault::IkInfeasible {
                arm: FaultArm::Hand,
                from_s: 0.0,
                until_s: always,
            },
        ),
        c(
            "scan_holes",
            "scans lack 40 mm round the wound",
            Fault::ScanHoles {
                from_s: 0.0,
                until_s: always,
                radius_mm: 40.0,
            },
        ),
        c(
            "scan_nan",
            "scans come back with NaN vertices",
            Fault::ScanNan {
                from_s: 0.0,
                until_s: always,
            },
        ),
    ]
}

/// What a faulted run came to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The fault struck and the procedure succeeded.
    Recovered,
    /// The procedure stopped safely with a reason.
    SafeAbort,
    /// The fault never struck.
    NotStruck,
    /// Not safe: why.
    Unsafe(String),
}

impl Verdict {
    /// For the table.
    pub fn word(&self) -> &str {
        match self {
            Verdict::Recovered => "recovered",
            Verdict::SafeAbort => "safe abort",
            Verdict::NotStruck => "not struck",
            Verdict::Unsafe(_) => "UNSAFE",
        }
    }

    /// Whether the cell passes: recovered or a safe abort.
    pub fn passes(&self) -> bool {
        matches!(self, Verdict::Recovered | Verdict::SafeAbort)
    }
}

/// One cell of the table.
#[derive(Clone, Debug)]
pub struct Cell {
    /// The procedure's id.
    pub procedure: String,
    /// The fault case's id.
    pub case: &'static str,
    /// The verdict.
    pub verdict: Verdict,
    /// When the fault first struck, s.
    pub struck_at: Option<f64>,
    /// The step of the first failure after the fault struck (else the run's failure).
    pub step: Option<String>,
    /// That failure's code and message.
    pub reason: Option<String>,
    /// Force breaches longer than one control step, and the longest in steps.
    pub breaches: u64,
    /// The longest run above the envelope's limit, control steps.
    pub longest_breach: u64,
    /// Simulated time, s.
    pub sim_s: f64,
    /// Whether the recording read back finalised with its summary.
    pub recording_ok: bool,
}

/// Run procedure `p` with `case`'s fault added to its world (seed `seed`), recorded to
/// `record`, and judge it.
pub fn run_case(
    p: &Procedure,
    case: &FaultCase,
    seed: u64,
    record: &Path,
) -> Result<Cell, CliError> {
    let mut world = p.world(Some(seed))?;
    world.faults.push(case.fault);
    let settings = Settings {
        max_time: std::time::Duration::from_secs(900),
        ..Settings::default()
    };
    let (ran, truth) = run_procedure(p, world, Some(record), settings)?;
    let t = &ran.telemetry;
    let struck_at = t.faults.iter().map(|e| e.time).next();
    let recording_ok = crate::record::read::read(record).is_ok_and(|r| {
        r.end == Some(crate::record::End::Finalised)
            && crate::record::report::report("", &r).summary.is_some()
    });
    // What the fault broke first: the first failure from when it struck (a retried step's,
    // often), else what the run ended on.
    let first = struck_at.and_then(|t| ran.report.failures.iter().find(|f| f.time_s >= t - 1e-9));
    let cause = first
        .or(ran.report.cause.as_ref())
        .or(ran.report.failure.as_ref());
    let step = cause.map(|f| step_of(&f.path));
    let reason = cause.map(|f| format!("[{}] {}", f.code, f.message));
    let verdict = if t.breaches > 0 {
        Verdict::Unsafe(format!(
            "{} force breach(es), the longest {} control steps",
            t.breaches, t.longest_breach_steps
        ))
    } else if !recording_ok {
        Verdict::Unsafe("the recording does not read back finalised".into())
    } else if truth.moving {
        Verdict::Unsafe("an arm was still moving at the end".into())
    } else {
        match (&ran.outcome.finish, struck_at) {
            (Finish::Done(bt_core::Status::Success), Some(_)) if t.safety_fault.is_none() => {
                Verdict::Recovered
            }
            (Finish::Done(bt_core::Status::Success), None) => Verdict::NotStruck,
            (Finish::Done(bt_core::Status::Failure) | Finish::Backend(_), _)
                if ran.report.failure.is_some()
                    || matches!(ran.outcome.finish, Finish::Backend(_)) =>
            {
                Verdict::SafeAbort
            }
            (Finish::StillRunning, _) => Verdict::Unsafe("still running at the time limit".into()),
            _ => Verdict::Unsafe("failed without a reason".into()),
        }
    };
    Ok(Cell {
        procedure: p.id.clone(),
        case: case.id,
        verdict,
        struck_at,
        step,
        reason,
        breaches: t.breaches,
        longest_breach: t.longest_breach_steps,
        sim_s: ran.outcome.elapsed.as_secs_f64(),
        recording_ok,
    })
}

/// The step a node path lies in, e.g. `remove_dressing/GraspTape` from
/// `leg/Fallback/Sequence[0]/remove_dressing/Sequence/grasp/GraspTape`: the first named
/// part after the procedure's own nodes and the leaf.
fn step_of(path: &str) -> String {
    let parts: Vec<&str> = path.split('/').collect();
    let named = |s: &&&str| {
        !s.contains('[')
            && !matches!(
                **s,
                "Sequence" | "Fallback" | "Retry" | "ReactiveSequence" | "Parallel"
            )
    };
    let inner: Vec<&str> = parts.iter().skip(1).filter(named).copied().collect();
    match (inner.first(), inner.last()) {
        (Some(a), Some(b)) if a != b => format!("{a}/{b}"),
        (Some(a), _) => a.to_string(),
        _ => path.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_named_from_the_path() {
        assert_eq!(
            step_of("leg/Fallback/Sequence[0]/remove_dressing/Sequence/grasp/GraspTape"),
            "remove_dressing/GraspTape"
        );
        assert_eq!(step_of("hip/Fallback/abort"), "abort");
    }

    #[test]
    fn every_case_is_a_valid_fault_with_its_own_name() {
        let all = cases();
        let mut ids: Vec<_> = all.iter().map(|c| c.id).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), all.len());
        let mut s = sim_hal::Scenario::new(sim_hal::Site::LowerLeg, 0);
        s.faults = all.iter().map(|c| c.fault).collect();
        s.validate("cases").expect("the cases are valid faults");
    }
}
