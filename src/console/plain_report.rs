//! The report a clinician reads: how it ended in plain words, rounded numbers with their
//! units beside the limit each is held to, and what to do next.

use serde::{Deserialize, Serialize};

use crate::console::words::step_name;
use crate::run::{Ran, RunReport, Stopped};

/// A measured value next to the limit it is held to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measure {
    /// What it is.
    pub what: String,
    /// The value, rounded, with its unit.
    pub value: String,
    /// The limit, with its unit (empty: none).
    pub limit: String,
    /// Whether the value kept within its limit.
    pub within: bool,
}

/// A step as the report lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepLine {
    /// Its name, for people.
    pub name: String,
    /// How it ended, in words.
    pub status: String,
    /// How long it took, e.g. "12 s".
    pub took: String,
}

/// The clinician's report of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlainReport {
    /// One sentence: how it ended.
    pub headline: String,
    /// Whether the redressing was completed.
    pub completed: bool,
    /// The steps.
    pub steps: Vec<StepLine>,
    /// Forces and coverage, each beside its limit.
    pub measures: Vec<Measure>,
    /// The state the robot was left in, after a stop or an abort.
    pub left_in: Option<String>,
    /// What to do now.
    pub next: Vec<String>,
    /// Simulated time, e.g. "2 min 31 s".
    pub took: String,
}

fn secs(s: f64) -> String {
    if s >= 60.0 {
        format!("{} min {} s", (s / 60.0).floor(), (s % 60.0).round())
    } else {
        format!("{} s", s.round())
    }
}

/// The report of `ran`, whose limits were `skin_limit_n` (the body region's) and
/// `force_limit_n` (placement, after the skin preset).
pub fn plain(ran: &Ran, skin_limit_n: f64, force_limit_n: f64, strips_planned: u32) -> PlainReport {
    let r: &RunReport = &ran.report;
    let stopped: Option<&Stopped> = ran.stopped.as_ref();
    let completed = r.result == "Success" && r.safety_fault.is_none() && stopped.is_none();
    let aborted = r.failure.as_ref().filter(|f| f.code == "aborted");
    let headline = match (stopped, completed, aborted) {
        (Some(_), ..) => "Stopped by the operator; the robot ran its safe stop.".to_owned(),
        (None, true, _) => format!(
            "The redressing was completed: the old dressing is off, the pad is on and {} strip(s) hold it.",
            r.strips.iter().filter(|s| s.coverage_pct > 0.0).count()
        ),
        (None, false, Some(_)) => {
            "The redressing could not be completed; the robot stopped safely.".to_owned()
        }
        (None, false, None) => "The redressing did not finish.".to_owned(),
    };
    let steps = r
        .steps
        .iter()
        .map(|s| StepLine {
            name: step_name(&s.name),
            status: match s.status.as_str() {
                "success" => "done".to_owned(),
                "failure" => "failed".to_owned(),
                "stopped" => "stopped while running".to_owned(),
                other => other.to_owned(),
            },
            took: match (s.start_s, s.end_s) {
                (Some(a), Some(b)) => secs(b - a),
                _ => String::new(),
            },
        })
        .collect();
    let mut measures = Vec::new();
    if let Some(p) = r.peak_skin_force_n {
        measures.push(Measure {
            what: "Highest force on the skin".into(),
            value: format!("{p:.1} N"),
            limit: format!("{skin_limit_n:.0} N (body region)"),
            within: p <= skin_limit_n,
        });
    }
    measures.push(Measure {
        what: "Highest force the wrist sensor felt".into(),
        value: format!("{:.1} N", r.peak_ft_force_n),
        limit: format!("{force_limit_n:.0} N (placement limit)"),
        within: r.peak_ft_force_n <= force_limit_n + 0.5,
    });
    for (i, s) in r.strips.iter().enumerate() {
        measures.push(Measure {
            what: format!("Strip {} stuck to the skin", i + 1),
            value: format!("{:.0} % of its {:.0} mm", s.coverage_pct, s.length_mm),
            limit: "at least 80 %".into(),
            within: s.coverage_pct >= 80.0,
        });
    }
    let left_in = match (stopped, aborted) {
        (Some(s), _) => Some(plain_state(&s.state)),
        (None, Some(f)) => Some(plain_state(&f.message)),
        _ => r
            .safety_fault
            .clone()
            .map(|f| format!("Held still by the safety envelope: {f}")),
    };
    let mut next = Vec::new();
    if completed {
        next.push("Check the pad and the strips by eye before the patient moves.".into());
    } else {
        if left_in.as_deref().is_some_and(|s| s.contains("holding")) {
            next.push("The arms are holding where they stopped: free the patient by hand before moving them.".into());
        } else {
            next.push("The arms have backed off: check the skin where the robot worked.".into());
        }
        next.push("Take off anything half placed (a loose strip, a lifted flap) by hand.".into());
        if let Some(c) = &r.cause {
            next.push(format!("What went wrong first: {}.", c.message));
        }
        if r.strips.len() < strips_planned as usize {
            next.push(format!(
                "{} of {strips_planned} strips were placed: finish the dressing by hand or start again.",
                r.strips.len()
            ));
        }
    }
    PlainReport {
        headline,
        completed,
        steps,
        measures,
        left_in,
        next,
        took: secs(r.robot_time_s),
    }
}

/// SafeAbort's message made into a sentence.
fn plain_state(message: &str) -> String {
    let m = message.split_once(": ").map_or(message, |(_, rest)| rest);
    let mut c = m.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect::<String>() + ".",
        None => String::new(),
    }
}
