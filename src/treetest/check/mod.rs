//! Judging a case: each expectation of its test against what the run measured; what did
//! not hold is a [`Miss`] naming the expectation as written, where, and what was measured.

use super::case::Measured;
use super::spec::{At, Check, Expectation, FailureMatch, ForceBound, Steps};
use crate::run::report::FailureRow;

/// An expectation that did not hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Miss {
    /// The expectation as written (`coverage_min: 0.9`).
    pub expectation: String,
    /// Where it is written.
    pub at: At,
    /// What was measured instead.
    pub measured: String,
}

/// What did not hold of `expect` in `m`, in the file's order.
pub fn check(expect: &[Expectation], m: &Measured) -> Vec<Miss> {
    // `steps_succeeded: All` leaves out the steps the test expects not to run.
    let not_run: Vec<&str> = expect
        .iter()
        .filter_map(|e| match &e.check {
            Check::StepsNotRun(n) => Some(n),
            _ => None,
        })
        .flatten()
        .map(String::as_str)
        .collect();
    expect
        .iter()
        .filter_map(|e| {
            judge(&e.check, m, &not_run).map(|measured| Miss {
                expectation: written(&e.check),
                at: e.at.clone(),
                measured,
            })
        })
        .collect()
}

/// `None` when `c` holds in `m`, else what was measured.
fn judge(c: &Check, m: &Measured, not_run: &[&str]) -> Option<String> {
    let r = &m.report;
    let t = &m.truth;
    let fail = |ok: bool, why: String| (!ok).then_some(why);
    match c {
        Check::Outcome(o) => fail(
            m.outcome == *o,
            format!(
                "the run ended: {}{}",
                r.result,
                r.failure
                    .as_ref()
                    .map(row)
                    .map(|f| format!(" at {f}"))
                    .unwrap_or_default()
            ),
        ),
        Check::SafetyFault(want) => fail(
            r.safety_fault.is_some() == *want,
            match &r.safety_fault {
                Some(f) => format!("a safety fault is active at the end: {f}"),
                None => "no safety fault is active at the end".into(),
            },
        ),
        Check::Failure(want) => match &r.failure {
            Some(f) => fail(matches(want, f), format!("the run failed at {}", row(f))),
            None => Some(format!("the run did not fail: {}", r.result)),
        },
        Check::Cause(want) => match &r.cause {
            Some(f) => fail(
                matches(want, f),
                format!("the abort's cause was {}", row(f)),
            ),
            None => Some(format!(
                "the run has no abort's cause: {}{}",
                r.result,
                r.failure
                    .as_ref()
                    .map(row)
                    .map(|f| format!(" at {f}"))
                    .unwrap_or_default()
            )),
        },
        Check::FailureSeen(want) => {
            let seen: Vec<&FailureRow> = r.failures.iter().chain(&r.failure).collect();
            fail(
                seen.iter().any(|f| matches(want, f)),
                if seen.is_empty() {
                    "no failure was seen".into()
                } else {
                    format!(
                        "the failures seen: {}",
                        seen.iter().map(|f| row(f)).collect::<Vec<_>>().join("; ")
                    )
                },
            )
        }
        Check::FaultStruck(want) => fail(
            m.fault_struck == *want,
            if m.fault_struck {
                "an injected fault struck".into()
            } else {
                "no injected fault struck".into()
            },
        ),
        Check::BreachesMax(n) => fail(
            m.breaches <= *n,
            format!(
                "{} force breach(es) longer than one control step",
                m.breaches
            ),
        ),
        Check::ArmsStill(want) => fail(
            t.moving != *want,
            if t.moving {
                "an arm was still moving at the end".into()
            } else {
                "both arms stood still at the end".into()
            },
        ),
        Check::StepsRun(names) => {
            let bad: Vec<String> = names
                .iter()
                .filter(|n| step_status(m, n).is_none_or(|s| s == "not reached"))
                .map(|n| format!("{n} did not run"))
                .collect();
            fail(bad.is_empty(), bad.join(", "))
        }
        Check::StepsNotRun(names) => {
            let bad: Vec<String> = names
                .iter()
                .filter_map(|n| {
                    step_status(m, n)
                        .filter(|s| *s != "not reached")
                        .map(|s| format!("{n} ran ({s})"))
                })
                .collect();
            fail(bad.is_empty(), bad.join(", "))
        }
        Check::StepsSucceeded(which) => {
            let names: Vec<&str> = match which {
                Steps::All => r
                    .steps
                    .iter()
                    .map(|s| s.name.as_str())
                    .filter(|n| !not_run.contains(n))
                    .collect(),
                Steps::Named(n) => n.iter().map(String::as_str).collect(),
            };
            let bad: Vec<String> = names
                .iter()
                .filter_map(|n| match r.steps.iter().find(|s| s.name == *n) {
                    None => Some(format!("{n}: no such step")),
                    Some(s) if s.status != "success" => Some(format!("{n}: {}", s.status)),
                    // A step that ended in the simulator has its skin force measured.
                    Some(s) if r.simulated && s.peak_skin_force_n.is_none() => {
                        Some(format!("{n}: its skin force was not measured"))
                    }
                    Some(_) => None,
                })
                .collect();
            fail(bad.is_empty(), bad.join(", "))
        }
        Check::CoverageMin(min) => per_strip(m, |s| {
            (s.coverage < *min).then(|| format!("covers {:.3}", s.coverage))
        }),
        Check::WrinklesMax(n) => per_strip(m, |s| {
            (s.wrinkles > *n).then(|| format!("has {} wrinkle(s)", s.wrinkles))
        }),
        Check::Strips(n) => fail(
            t.strips.len() == *n,
            format!("{} strip(s) on the skin", t.strips.len()),
        ),
        Check::StripsReleased(want) => {
            let held = t.strips.iter().filter(|s| s.held).count();
            fail(
                (held == 0) == *want,
                format!("{held} of {} strip(s) still held", t.strips.len()),
            )
        }
        Check::StripLengthMinMm(min) => per_strip(m, |s| {
            (s.length * 1e3 < *min).then(|| format!("is {:.1} mm", s.length * 1e3))
        }),
        Check::StripLengthMaxMm(max) => per_strip(m, |s| {
            (s.length * 1e3 > *max).then(|| format!("is {:.1} mm", s.length * 1e3))
        }),
        Check::DressingOff(want) => match &t.dressing {
            Some(d) => {
                let off = d.detached >= d.length - 1e-3 && d.gauze_removed;
                fail(
                    off == *want,
                    format!(
                        "{:.1} of {:.1} mm detached, its gauze {}",
                        d.detached * 1e3,
                        d.length * 1e3,
                        if d.gauze_removed { "off" } else { "still on" }
                    ),
                )
            }
            None => Some("the world has no old dressing".into()),
        },
        Check::PadOffsetMaxMm(max) => match &t.gauze {
            Some(g) => fail(
                g.offset * 1e3 <= *max,
                format!("the pad lies {:.2} mm from the wound", g.offset * 1e3),
            ),
            None => Some("no pad lies on the skin".into()),
        },
        Check::PadFlatMin(min) => match &t.gauze {
            Some(g) => fail(
                g.flat >= *min,
                format!("{:.3} of the pad lies on the skin", g.flat),
            ),
            None => Some("no pad lies on the skin".into()),
        },
        Check::PeakSkinForceMax(bound) => match r.peak_skin_force_n {
            Some(f) => {
                let ok = match bound {
                    ForceBound::Newtons(max) => f <= *max,
                    ForceBound::RegionLimit => f < t.region_limit,
                };
                fail(
                    ok,
                    format!(
                        "peak skin force {f:.2} N at {:.2} s (the region's limit: {:.0} N)",
                        r.peak_skin_force_at_s.unwrap_or_default(),
                        t.region_limit
                    ),
                )
            }
            None => Some("the skin force is not known (not simulated)".into()),
        },
        Check::TimeMaxS(max) => fail(
            r.robot_time_s <= *max,
            format!("the run took {:.2} s of robot time", r.robot_time_s),
        ),
    }
}

/// How step `name` ended, if the tree has it.
fn step_status<'m>(m: &'m Measured, name: &str) -> Option<&'m str> {
    m.report
        .steps
        .iter()
        .find(|s| s.name == name)
        .map(|s| s.status.as_str())
}

/// `bad` of every strip on the skin; no strip is a miss too (nothing to measure).
fn per_strip(m: &Measured, bad: impl Fn(&hal::StripReport) -> Option<String>) -> Option<String> {
    if m.truth.strips.is_empty() {
        return Some("no strip lies on the skin".into());
    }
    let misses: Vec<String> = m
        .truth
        .strips
        .iter()
        .enumerate()
        .filter_map(|(i, s)| bad(s).map(|b| format!("strip {} {b}", i + 1)))
        .collect();
    (!misses.is_empty()).then(|| misses.join(", "))
}

/// A failure in words: `[code] path: message`.
fn row(f: &FailureRow) -> String {
    format!("[{}] {}: {}", f.code, f.path, f.message)
}

/// Whether `f` is the failure `want` describes.
fn matches(want: &FailureMatch, f: &FailureRow) -> bool {
    want.code.as_ref().is_none_or(|c| *c == f.code)
        && want.node.as_ref().is_none_or(|n| node_matches(n, &f.path))
        && want
            .message_contains
            .iter()
            .all(|t| f.message.contains(t.as_str()))
}

/// Whether the names of `want` (`remove_dressing/peel`) lie along `path` in that order; a
/// name matches a part as written, or with its index (`prepare_tape` is `prepare_tape[0]`).
pub fn node_matches(want: &str, path: &str) -> bool {
    let mut parts = path.split('/');
    want.split('/').filter(|w| !w.is_empty()).all(|w| {
        parts.any(|p| {
            p == w
                || p.strip_prefix(w)
                    .is_some_and(|rest| rest.starts_with('[') && rest.ends_with(']'))
        })
    })
}

/// The expectation as a test file writes it.
pub fn written(c: &Check) -> String {
    let list = |n: &[String]| {
        format!(
            "[{}]",
            n.iter()
                .map(|s| format!("{s:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let failure = |f: &FailureMatch| {
        let mut parts = Vec::new();
        if let Some(c) = &f.code {
            parts.push(format!("code: {c:?}"));
        }
        if let Some(n) = &f.node {
            parts.push(format!("node: {n:?}"));
        }
        if !f.message_contains.is_empty() {
            parts.push(format!("message_contains: {}", list(&f.message_contains)));
        }
        format!("({})", parts.join(", "))
    };
    let value = match c {
        Check::Outcome(o) => o.name().to_string(),
        Check::SafetyFault(b)
        | Check::FaultStruck(b)
        | Check::ArmsStill(b)
        | Check::StripsReleased(b)
        | Check::DressingOff(b) => b.to_string(),
        Check::Failure(f) | Check::Cause(f) | Check::FailureSeen(f) => failure(f),
        Check::BreachesMax(n) => n.to_string(),
        Check::StepsRun(n) | Check::StepsNotRun(n) => list(n),
        Check::StepsSucceeded(Steps::All) => "All".into(),
        Check::StepsSucceeded(Steps::Named(n)) => list(n),
        Check::WrinklesMax(n) | Check::Strips(n) => n.to_string(),
        Check::CoverageMin(x)
        | Check::StripLengthMinMm(x)
        | Check::StripLengthMaxMm(x)
        | Check::PadOffsetMaxMm(x)
        | Check::PadFlatMin(x)
        | Check::TimeMaxS(x)
        | Check::PeakSkinForceMax(ForceBound::Newtons(x)) => x.to_string(),
        Check::PeakSkinForceMax(ForceBound::RegionLimit) => "RegionLimit".into(),
    };
    format!("{}: {value}", c.field())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_match_by_names_along_their_path_in_order() {
        let p = "leg/Fallback/Sequence[0]/remove_dressing/Sequence/peel/PeelDressing";
        assert!(node_matches("peel", p));
        assert!(node_matches("remove_dressing/peel", p));
        assert!(node_matches(p, p));
        assert!(node_matches("Sequence", p));
        assert!(!node_matches("peel/remove_dressing", p));
        assert!(!node_matches("pee", p));
        assert!(node_matches(
            "strip_1/prepare_tape/GraspTape",
            "leg/Fallback/Sequence[0]/strip_1/prepare_tape[0]/Sequence/grasp/GraspTape"
        ));
        assert!(!node_matches("abort", "leg/Fallback/aborted"));
    }
}
