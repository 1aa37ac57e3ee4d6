//! Reading a test's `expect: (..)`: one [`Expectation`] per field (per item of
//! `failures_seen`), each at the place it is written.

use bt_core::syntax::ast::{Ast, AstKind};

use super::values::Reader;
use crate::treetest::spec::{Check, Expectation, FailureMatch, ForceBound, Outcome, Steps};

/// The fields of `expect`.
pub(crate) const EXPECT_FIELDS: &[&str] = &[
    "outcome",
    "safety_fault",
    "failure",
    "cause",
    "failures_seen",
    "fault_struck",
    "breaches_max",
    "arms_still",
    "steps_run",
    "steps_not_run",
    "steps_succeeded",
    "coverage_min",
    "wrinkles_max",
    "strips",
    "strips_released",
    "strip_length_min_mm",
    "strip_length_max_mm",
    "dressing_off",
    "pad_offset_max_mm",
    "pad_flat_min",
    "peak_skin_force_max_n",
    "time_max_s",
];

const FAILURE_FIELDS: &[&str] = &["code", "node", "message_contains"];

/// The expectations written in `v`.
pub(crate) fn read_expect(r: &mut Reader<'_>, v: &Ast) -> Vec<Expectation> {
    let Some(fields) = r.fields(v, "Expect", "an expectation", EXPECT_FIELDS) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (key, value) in fields.iter() {
        let (at, span) = (r.at(&key.span), key.span.clone());
        let f = key.name.as_str();
        let check = match f {
            "outcome" => r
                .choice(value, f, &Outcome::NAMES)
                .and_then(Outcome::from_name)
                .map(Check::Outcome),
            "safety_fault" => r.flag(value, f).map(Check::SafetyFault),
            "failure" => failure(r, value, f).map(Check::Failure),
            "cause" => failure(r, value, f).map(Check::Cause),
            "failures_seen" => {
                for item in r.list(value, f).unwrap_or_default() {
                    if let Some(m) = failure(r, item, f) {
                        out.push(Expectation {
                            check: Check::FailureSeen(m),
                            at: r.at(&item.span),
                            span: item.span.clone(),
                        });
                    }
                }
                None
            }
            "fault_struck" => r.flag(value, f).map(Check::FaultStruck),
            "breaches_max" => r.count(value, f).map(Check::BreachesMax),
            "arms_still" => r.flag(value, f).map(Check::ArmsStill),
            "steps_run" => r.strings(value, f).map(Check::StepsRun),
            "steps_not_run" => r.strings(value, f).map(Check::StepsNotRun),
            "steps_succeeded" => match &value.kind {
                AstKind::Name(_) => r
                    .choice(value, f, &["All"])
                    .map(|_| Check::StepsSucceeded(Steps::All)),
                _ => r
                    .strings(value, f)
                    .map(|s| Check::StepsSucceeded(Steps::Named(s))),
            },
            "coverage_min" => r.number_in(value, f, 0.0, 1.0).map(Check::CoverageMin),
            "wrinkles_max" => r.count(value, f).map(|n| Check::WrinklesMax(n as usize)),
            "strips" => r.count(value, f).map(|n| Check::Strips(n as usize)),
            "strips_released" => r.flag(value, f).map(Check::StripsReleased),
            "strip_length_min_mm" => r
                .number_in(value, f, 0.0, 10_000.0)
                .map(Check::StripLengthMinMm),
            "strip_length_max_mm" => r
                .number_in(value, f, 0.0, 10_000.0)
                .map(Check::StripLengthMaxMm),
            "dressing_off" => r.flag(value, f).map(Check::DressingOff),
            "pad_offset_max_mm" => r
                .number_in(value, f, 0.0, 1_000.0)
                .map(Check::PadOffsetMaxMm),
            "pad_flat_min" => r.number_in(value, f, 0.0, 1.0).map(Check::PadFlatMin),
            "peak_skin_force_max_n" => match &value.kind {
                AstKind::Name(_) => r
                    .choice(value, f, &["RegionLimit"])
                    .map(|_| Check::PeakSkinForceMax(ForceBound::RegionLimit)),
                _ => r
                    .number_in(value, f, 0.0, 1_000.0)
                    .map(|n| Check::PeakSkinForceMax(ForceBound::Newtons(n))),
            },
            "time_max_s" => r.number_in(value, f, 0.0, 1e6).map(Check::TimeMaxS),
            // Unknown fields were reported by `fields`.
            _ => None,
        };
        if let Some(check) = check {
            out.push(Expectation { check, at, span });
        }
    }
    out
}

/// A failure to match: `(code: "..", node: "..", message_contains: [..])`, at least one.
fn failure(r: &mut Reader<'_>, v: &Ast, field: &str) -> Option<FailureMatch> {
    let fields = r.fields(v, "Failure", &format!("`{field}`"), FAILURE_FIELDS)?;
    let mut m = FailureMatch::default();
    if let Some((_, v)) = fields.get("code") {
        m.code = r.text(v, "code");
    }
    if let Some((_, v)) = fields.get("node") {
        m.node = r.text(v, "node");
    }
    if let Some((_, v)) = fields.get("message_contains") {
        m.message_contains = r.strings(v, "message_contains").unwrap_or_default();
    }
    if m == FailureMatch::default() {
        r.error(
            "test-missing",
            &fields.span,
            format!("`{field}` names the failure by `code`, `node` or `message_contains`"),
        );
        return None;
    }
    Some(m)
}
