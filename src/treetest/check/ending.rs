//! How the run ended: its outcome, its failure and the abort's cause, the failures seen on
//! the way, whether an injected fault struck, the safety fault and the arms at the end.

use super::super::case::Measured;
use super::super::spec::{FailureMatch, Outcome};
use super::miss::unless;
use crate::run::report::FailureRow;

/// `outcome:` the run ended so.
pub(super) fn outcome(want: Outcome, m: &Measured) -> Option<String> {
    let r = &m.report;
    unless(
        m.outcome == want,
        format!("the run ended: {}{}", r.result, at_failure(m)),
    )
}

/// `safety_fault:` a safety fault is (or is not) active at the end.
pub(super) fn safety_fault(want: bool, m: &Measured) -> Option<String> {
    let fault = &m.report.safety_fault;
    unless(
        fault.is_some() == want,
        match fault {
            Some(f) => format!("a safety fault is active at the end: {f}"),
            None => "no safety fault is active at the end".into(),
        },
    )
}

/// `failure:` the run failed as `want` says.
pub(super) fn failure(want: &FailureMatch, m: &Measured) -> Option<String> {
    match &m.report.failure {
        Some(f) => unless(matches(want, f), format!("the run failed at {}", row(f))),
        None => Some(format!("the run did not fail: {}", m.report.result)),
    }
}

/// `cause:` the abort's cause is as `want` says.
pub(super) fn cause(want: &FailureMatch, m: &Measured) -> Option<String> {
    let r = &m.report;
    match &r.cause {
        Some(f) => unless(
            matches(want, f),
            format!("the abort's cause was {}", row(f)),
        ),
        None => Some(format!(
            "the run has no abort's cause: {}{}",
            r.result,
            at_failure(m)
        )),
    }
}

/// `failure_seen:` some failure on the way (or the run's own) is as `want` says.
pub(super) fn failure_seen(want: &FailureMatch, m: &Measured) -> Option<String> {
    let r = &m.report;
    let seen: Vec<&FailureRow> = r.failures.iter().chain(&r.failure).collect();
    unless(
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

/// `fault_struck:` an injected fault did (or did not) strike.
pub(super) fn fault_struck(want: bool, m: &Measured) -> Option<String> {
    unless(
        m.fault_struck == want,
        if m.fault_struck {
            "an injected fault struck".into()
        } else {
            "no injected fault struck".into()
        },
    )
}

/// `arms_still:` both arms stand still at the end.
pub(super) fn arms_still(want: bool, m: &Measured) -> Option<String> {
    unless(
        m.truth.moving != want,
        if m.truth.moving {
            "an arm was still moving at the end".into()
        } else {
            "both arms stood still at the end".into()
        },
    )
}

/// ` at <the failure>` when the run failed, else nothing.
fn at_failure(m: &Measured) -> String {
    m.report
        .failure
        .as_ref()
        .map(row)
        .map(|f| format!(" at {f}"))
        .unwrap_or_default()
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
