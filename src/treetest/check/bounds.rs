//! Bounds on what the run cost: force breaches, the peak skin force, robot time.

use super::super::case::Measured;
use super::super::spec::ForceBound;
use super::miss::unless;

/// `breaches_max:` at most `n` force breaches longer than one control step.
pub(super) fn breaches(n: u64, m: &Measured) -> Option<String> {
    unless(
        m.breaches <= n,
        format!(
            "{} force breach(es) longer than one control step",
            m.breaches
        ),
    )
}

/// `peak_skin_force_max:` the peak skin force stays within `bound`.
pub(super) fn peak_skin_force(bound: &ForceBound, m: &Measured) -> Option<String> {
    let r = &m.report;
    let t = &m.truth;
    let Some(f) = r.peak_skin_force_n else {
        return Some("the skin force is not known (not simulated)".into());
    };
    let ok = match bound {
        ForceBound::Newtons(max) => f <= *max,
        ForceBound::RegionLimit => f < t.region_limit,
    };
    unless(
        ok,
        format!(
            "peak skin force {f:.2} N at {:.2} s (the region's limit: {:.0} N)",
            r.peak_skin_force_at_s.unwrap_or_default(),
            t.region_limit
        ),
    )
}

/// `time_max_s:` the run took at most `max` seconds of robot time.
pub(super) fn time(max: f64, m: &Measured) -> Option<String> {
    let r = &m.report;
    unless(
        r.robot_time_s <= max,
        format!("the run took {:.2} s of robot time", r.robot_time_s),
    )
}
