//! An expectation as a test file writes it, for the summary and the reports.

use super::super::spec::{Check, FailureMatch, ForceBound, Steps};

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
