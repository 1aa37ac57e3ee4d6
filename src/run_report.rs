//! The final report of `redress run`: per step how it ended and what it achieved (ERL,
//! peel force, gauze offset, coverage per strip), forces, times, safety events, and on
//! failure the failing node and why.
//!
//! The report is plain data: printed for people, and written as the recording's
//! `/run/summary` message, from which `redress inspect` prints it again. It holds nothing
//! from the wall clock, so two runs with one seed report alike; the wall time is printed
//! beside it.

use std::io::{self, Write};
use std::time::Duration;

use bt_core::{Status, Tree};
use serde::{Deserialize, Serialize};

use crate::runner::{Finish, Outcome};
use crate::steps::{FailureAt, Step, StepLog, StepStatus};
use crate::world::{Telemetry, describe};

/// A failure in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailureRow {
    /// Robot time, s.
    pub time_s: f64,
    /// The node's path.
    pub path: String,
    /// Where it is written (file:line:column), when known.
    #[serde(default)]
    pub location: Option<String>,
    /// The failure's code.
    pub code: String,
    /// Its message.
    pub message: String,
}

/// One step in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepRow {
    /// Its name.
    pub name: String,
    /// success, failure, stopped, not reached.
    pub status: String,
    /// Robot time it started, s.
    pub start_s: Option<f64>,
    /// Robot time it ended, s.
    pub end_s: Option<f64>,
    /// What it achieved, in words (ERL, forces, coverage…).
    pub figures: Vec<String>,
    /// Largest true skin force while it ran, N (simulated runs).
    #[serde(default)]
    pub peak_skin_force_n: Option<f64>,
}

/// A strip as it lies at the end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StripRow {
    /// Length, mm.
    pub length_mm: f64,
    /// Share of the strip stuck smoothly to the skin, %.
    pub coverage_pct: f64,
    /// Wrinkles.
    pub wrinkles: usize,
    /// Tape in wrinkles, mm.
    pub wrinkled_mm: f64,
    /// Tape bridging hollows, mm.
    pub bridged_mm: f64,
    /// Largest force placing it put on the skin, N.
    pub peak_force_n: f64,
    /// Force to peel it off again, N.
    pub removal_force_n: f64,
    /// Whether a gripper still holds it.
    pub held: bool,
}

/// A safety event in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SafetyRow {
    /// Robot time, s.
    pub time_s: f64,
    /// What happened, in words.
    pub what: String,
}

/// The report of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// How it ended, in words.
    pub result: String,
    /// The catalog's procedure id, when run by id.
    pub procedure: Option<String>,
    /// The tree that ran.
    pub tree: String,
    /// The world it ran against.
    pub world: String,
    /// Ticks of the root.
    pub ticks: u64,
    /// Robot (simulated) time, s.
    pub robot_time_s: f64,
    /// Whether the robot time is simulated (and skin forces known).
    pub simulated: bool,
    /// The steps.
    pub steps: Vec<StepRow>,
    /// The strips at the end.
    pub strips: Vec<StripRow>,
    /// Largest true force on the skin, N (simulated runs).
    pub peak_skin_force_n: Option<f64>,
    /// When it was, s.
    pub peak_skin_force_at_s: Option<f64>,
    /// Largest F/T force measured, N.
    pub peak_ft_force_n: f64,
    /// What the safety envelope did.
    pub safety_events: Vec<SafetyRow>,
    /// The envelope's fault still active at the end.
    pub safety_fault: Option<String>,
    /// Failures the tree recovered from or acted on, in order (retries, the abort's cause).
    pub failures: Vec<FailureRow>,
    /// Where and why the run failed.
    pub failure: Option<FailureRow>,
    /// The failure that made the tree abort, when the run failed in a `SafeAbort`.
    pub cause: Option<FailureRow>,
}

/// What to fill a report from.
pub struct Inputs<'a, W> {
    /// The tree after the run.
    pub tree: &'a Tree<W>,
    /// How the run ended.
    pub outcome: &'a Outcome,
    /// The world, in words.
    pub world: &'a str,
    /// The procedure id.
    pub procedure: Option<&'a str>,
    /// The telemetry at the end.
    pub telemetry: &'a Telemetry,
    /// The steps and failures.
    pub steps: &'a StepLog,
    /// The strips at the end.
    pub strips: &'a [hal::StripReport],
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

fn row(f: &FailureAt) -> FailureRow {
    FailureRow {
        time_s: secs(f.time),
        path: f.path.clone(),
        location: None,
        code: f.code.clone(),
        message: f.message.clone(),
    }
}

impl RunReport {
    /// The report of a finished run.
    pub fn new<W>(i: Inputs<'_, W>) -> RunReport {
        let result = match (&i.outcome.finish, i.outcome.interrupted) {
            (_, true) => "interrupted (halted)".to_string(),
            (Finish::Done(s), _) => match (s, &i.telemetry.safety_fault) {
                (Status::Success, Some(_)) => {
                    "Success of the tree, but a safety fault is still active: the robot waits for a person".into()
                }
                (s, _) => s.to_string(),
            },
            (Finish::StillRunning, _) => format!(
                "still running after {} (halted)",
                bt_core::duration::format_duration(i.outcome.elapsed)
            ),
            (Finish::Backend(e), _) => format!("robot failure (halted): {e}"),
        };
        let board = i.tree.blackboard();
        let num = |k: &str| board.get::<f64>(k).ok();
        let strips: Vec<StripRow> = i
            .strips
            .iter()
            .map(|r| StripRow {
                length_mm: r.length * 1e3,
                coverage_pct: r.coverage * 100.0,
                wrinkles: r.wrinkles,
                wrinkled_mm: r.wrinkled * 1e3,
                bridged_mm: r.bridged * 1e3,
                peak_force_n: r.peak_force,
                removal_force_n: r.removal_force,
                held: r.held,
            })
            .collect();
        let steps = i
            .steps
            .steps()
            .iter()
            .map(|s| StepRow {
                name: s.name.clone(),
                status: s.status.word().to_string(),
                start_s: s.started.map(secs),
                end_s: s.ended.map(secs),
                figures: figures(s, &num, &strips),
                peak_skin_force_n: s.peak_skin_force,
            })
            .collect();
        let failures: Vec<FailureRow> = i.steps.failures().iter().map(row).collect();
        let failure = match i.outcome.finish {
            Finish::Done(Status::Failure) => i.tree.failure().map(|f| FailureRow {
                time_s: secs(i.outcome.elapsed),
                path: f.path.to_string(),
                location: i
                    .tree
                    .nodes()
                    .get(f.node.index())
                    .map(|n| n.location.clone()),
                code: f.reason.code.to_string(),
                message: f.reason.message.to_string(),
            }),
            _ => None,
        };
        // The abort fails last; what made the tree abort is the failure just before it.
        let cause = match &failure {
            Some(f) if f.code == "aborted" => failures
                .iter()
                .rev()
                .skip_while(|g| g.path != f.path)
                .nth(1)
                .cloned(),
            _ => None,
        };
        let t = i.telemetry;
        RunReport {
            result,
            procedure: i.procedure.map(str::to_string),
            tree: i.tree.name().to_string(),
            world: i.world.to_string(),
            ticks: i.outcome.ticks,
            robot_time_s: secs(i.outcome.elapsed),
            simulated: t.knows_skin_force,
            steps,
            strips,
            peak_skin_force_n: t.knows_skin_force.then_some(t.peak_skin_force),
            peak_skin_force_at_s: t.knows_skin_force.then_some(secs(t.peak_skin_force_at)),
            peak_ft_force_n: t.peak_ft_force,
            safety_events: t
                .safety_events
                .iter()
                .map(|e| SafetyRow {
                    time_s: secs(e.time),
                    what: describe(&e.kind),
                })
                .collect(),
            safety_fault: t.safety_fault.clone(),
            failures,
            failure,
            cause,
        }
    }

    /// Print it for people; `wall` is the run's wall time, when known.
    pub fn render(&self, out: &mut dyn Write, wall: Option<Duration>) -> io::Result<()> {
        writeln!(out, "result: {}", self.result)?;
        match &self.procedure {
            Some(p) => writeln!(out, "procedure: {p} (tree {})", self.tree)?,
            None => writeln!(out, "tree: {}", self.tree)?,
        }
        writeln!(out, "{}", self.world)?;
        if !self.steps.is_empty() {
            writeln!(out, "steps:")?;
            for (k, s) in self.steps.iter().enumerate() {
                // A fallback a successful run never needed (its abort) is no step of it.
                if self.failure.is_none() && s.status == StepStatus::NotReached.word() {
                    continue;
                }
                let span = match (s.start_s, s.end_s) {
                    (Some(a), Some(b)) => format!("{a:7.1} – {b:7.1} s"),
                    (Some(a), None) => format!("{a:7.1} – …       "),
                    _ => " ".repeat(19),
                };
                write!(
                    out,
                    "  {:>2}. {:<16} {:<11} {span}",
                    k + 1,
                    s.name,
                    s.status
                )?;
                let mut figures = s.figures.clone();
                if let Some(f) = s.peak_skin_force_n.filter(|f| *f > 0.0) {
                    figures.push(format!("skin ≤ {f:.2} N"));
                }
                if !figures.is_empty() {
                    write!(out, "  {}", figures.join(", "))?;
                }
                writeln!(out)?;
            }
        }
        for (i, r) in self.strips.iter().enumerate() {
            writeln!(
                out,
                "strip {}: {:.0} mm, coverage {:.1} %, {} wrinkles ({:.0} mm), {:.0} mm bridged, peak force {:.1} N, removal force {:.1} N{}",
                i + 1,
                r.length_mm,
                r.coverage_pct,
                r.wrinkles,
                r.wrinkled_mm,
                r.bridged_mm,
                r.peak_force_n,
                r.removal_force_n,
                if r.held { " (still held)" } else { "" }
            )?;
        }
        let kind = if self.simulated { "simulated" } else { "robot" };
        write!(
            out,
            "{kind} time: {:.3} s ({} ticks)",
            self.robot_time_s, self.ticks
        )?;
        if let Some(w) = wall {
            let w = w.as_secs_f64();
            write!(out, ", wall time {w:.3} s")?;
            if self.simulated && w > 0.0 {
                write!(out, ", {:.0}× real time", self.robot_time_s / w)?;
            }
        }
        writeln!(out)?;
        match (self.peak_skin_force_n, self.peak_skin_force_at_s) {
            (Some(f), Some(at)) => writeln!(
                out,
                "peak skin force: {f:.2} N at {at:.3} s (true contact force, from the simulator)"
            )?,
            _ => writeln!(
                out,
                "peak skin force: not known on a real robot (see the F/T peak)"
            )?,
        }
        writeln!(
            out,
            "peak F/T force: {:.2} N (measured, with sensor noise)",
            self.peak_ft_force_n
        )?;
        if self.safety_events.is_empty() {
            writeln!(out, "safety events: none")?;
        } else {
            writeln!(out, "safety events:")?;
            for e in &self.safety_events {
                writeln!(out, "  {:8.3} s  {}", e.time_s, e.what)?;
            }
        }
        if let Some(f) = &self.safety_fault {
            writeln!(out, "safety fault: {f} (still active)")?;
        }
        let recovered: Vec<_> = self
            .failures
            .iter()
            .filter(|f| self.failure.as_ref().is_none_or(|g| g.path != f.path))
            .filter(|f| self.cause.as_ref() != Some(*f))
            .collect();
        if !recovered.is_empty() {
            writeln!(out, "retried or recovered:")?;
            for f in recovered {
                writeln!(
                    out,
                    "  {:8.3} s  {}  [{}] {}",
                    f.time_s, f.path, f.code, f.message
                )?;
            }
        }
        if let Some(f) = &self.failure {
            writeln!(out, "failed node: {}", f.path)?;
            if let Some(at) = &f.location {
                writeln!(out, "  written at: {at}")?;
            }
            writeln!(out, "reason: [{}] {}", f.code, f.message)?;
            if let Some(c) = &self.cause {
                writeln!(out, "because: {} at {:.3} s", c.path, c.time_s)?;
                writeln!(out, "  [{}] {}", c.code, c.message)?;
            }
        }
        Ok(())
    }
}

/// What a step achieved, from the main blackboard's outputs and the strips: the dressing's
/// removal, the pad, or strip N.
fn figures(s: &Step, num: &dyn Fn(&str) -> Option<f64>, strips: &[StripRow]) -> Vec<String> {
    let mut out = Vec::new();
    if s.status == StepStatus::NotReached {
        return out;
    }
    let mut put = |key: &str, text: &dyn Fn(f64) -> String| {
        if let Some(v) = num(key) {
            out.push(text(v));
        }
    };
    if s.name.starts_with("remove") {
        put("erl_mm", &|v| format!("ERL {v:.1} mm"));
        put("peak_peel_force", &|v| format!("peel force {v:.2} N"));
        put("peak_skin_load", &|v| format!("est. skin load {v:.2} N"));
        put("removed_mm", &|v| format!("removed {v:.0} mm"));
    } else if s.name.contains("gauze") {
        put("gauze_offset_mm", &|v| {
            format!("pad {v:.1} mm from the wound")
        });
    } else if let Some(n) = s
        .name
        .strip_prefix("strip_")
        .and_then(|k| k.parse::<usize>().ok())
        && let Some(r) = strips.get(n.wrapping_sub(1))
        && !r.held
    {
        out.push(format!(
            "coverage {:.1} % of {:.0} mm, {} wrinkles, peak force {:.1} N",
            r.coverage_pct, r.length_mm, r.wrinkles, r.peak_force_n
        ));
    }
    out
}
