//! The run's steps: those that must run, must not run, or must succeed.

use super::super::case::Measured;
use super::super::spec::Steps;
use super::miss::unless;

/// `steps_run:` each named step ran.
pub(super) fn run(names: &[String], m: &Measured) -> Option<String> {
    let bad: Vec<String> = names
        .iter()
        .filter(|n| status(m, n).is_none_or(|s| s == "not reached"))
        .map(|n| format!("{n} did not run"))
        .collect();
    unless(bad.is_empty(), bad.join(", "))
}

/// `steps_not_run:` no named step ran.
pub(super) fn not_run(names: &[String], m: &Measured) -> Option<String> {
    let bad: Vec<String> = names
        .iter()
        .filter_map(|n| {
            status(m, n)
                .filter(|s| *s != "not reached")
                .map(|s| format!("{n} ran ({s})"))
        })
        .collect();
    unless(bad.is_empty(), bad.join(", "))
}

/// `steps_succeeded:` the named steps, or all but those expected not to run, succeeded.
pub(super) fn succeeded(which: &Steps, m: &Measured, not_run: &[&str]) -> Option<String> {
    let r = &m.report;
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
    unless(bad.is_empty(), bad.join(", "))
}

/// How step `name` ended, if the tree has it.
fn status<'m>(m: &'m Measured, name: &str) -> Option<&'m str> {
    m.report
        .steps
        .iter()
        .find(|s| s.name == name)
        .map(|s| s.status.as_str())
}
