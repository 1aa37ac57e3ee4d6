//! The TID trials of each (scenario, method) cell reduced to what Table I shows: ERL
//! after each attempt, forces of the first attempt, failure codes.

use skills::detach::scratch::PolicyKind;

use super::scenario::TidScenario;
use super::spec::TidPlan;
use super::trial::{AttemptOutcome, TidOutcome, TidRecord};
use crate::eval::common::stats::Summary;

/// One (scenario, method) cell.
#[derive(Clone, Debug, PartialEq)]
pub struct TidCell {
    /// Where.
    pub scenario: TidScenario,
    /// Which policy.
    pub method: PolicyKind,
    /// ERL after each attempt (index k: after k + 1 attempts), mm.
    pub erl_mm: Vec<Option<Summary>>,
    /// Mean force while touching in the first attempt, N, over the first attempts that
    /// touched the surface.
    pub force_n: Option<Summary>,
    /// Peak force in the first attempt, N, over the same attempts.
    pub peak_n: Option<Summary>,
    /// First attempts with no force: they never pressed on the surface (counted here,
    /// not averaged in as 0 N).
    pub no_contact: usize,
    /// Failure codes of first attempts and how many trials each ended, most first.
    pub failures: Vec<(String, usize)>,
    /// Trials that could not run.
    pub errors: usize,
}

/// The failure codes of first attempts (`code` of `code: message`), counted.
fn failure_codes(outcomes: &[&TidOutcome]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for f in outcomes
        .iter()
        .filter_map(|o| o.attempts.first()?.failure.as_deref())
    {
        let code = f.split(':').next().unwrap_or(f).to_string();
        match out.iter_mut().find(|(c, _)| *c == code) {
            Some((_, n)) => *n += 1,
            None => out.push((code, 1)),
        }
    }
    out.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    out
}

/// Summaries per cell, in the plan's order.
pub fn tid_cells(plan: &TidPlan, records: &[TidRecord]) -> Vec<TidCell> {
    let mut cells = Vec::new();
    for &scenario in &plan.scenarios {
        for &method in &plan.methods {
            let runs: Vec<&TidRecord> = records
                .iter()
                .filter(|r| r.spec.scenario == scenario && r.spec.policy == method)
                .collect();
            let ok: Vec<&TidOutcome> = runs.iter().filter_map(|r| r.result.as_ref().ok()).collect();
            let first = |f: fn(&AttemptOutcome) -> Option<f64>| {
                let v: Vec<f64> = ok
                    .iter()
                    .filter_map(|o| o.attempts.first())
                    .filter_map(f)
                    .collect();
                Summary::of(&v)
            };
            let no_contact = ok
                .iter()
                .filter_map(|o| o.attempts.first())
                .filter(|a| a.mean_force.is_none())
                .count();
            let erl_mm = (0..plan.attempts as usize)
                .map(|k| {
                    let v: Vec<f64> = ok
                        .iter()
                        .filter_map(|o| o.attempts.get(k))
                        .map(|a| a.erl_mm)
                        .collect();
                    Summary::of(&v)
                })
                .collect();
            cells.push(TidCell {
                scenario,
                method,
                erl_mm,
                force_n: first(|a| a.mean_force),
                peak_n: first(|a| a.peak_force),
                no_contact,
                failures: failure_codes(&ok),
                errors: runs.len() - ok.len(),
            });
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::tid::{TidError, TidSpec};

    fn record(trial: u32, attempt: Option<AttemptOutcome>) -> TidRecord {
        let spec = TidSpec {
            scenario: TidScenario::Phantom,
            policy: PolicyKind::FfAct,
            trial,
            seed: u64::from(trial),
            attempts: 1,
        };
        let result = match attempt {
            Some(a) => Ok(TidOutcome {
                attempts: vec![a],
                peak_true_force: 0.0,
                safety_stops: 0,
                sim_s: 1.0,
            }),
            None => Err(TidError::Panicked("boom".into())),
        };
        TidRecord { spec, result }
    }

    fn attempt(erl: f64, force: Option<f64>, failure: Option<&str>) -> AttemptOutcome {
        AttemptOutcome {
            erl_mm: erl,
            peak_force: force.map(|f| f + 1.0),
            mean_force: force,
            align_error_mm: None,
            failure: failure.map(str::to_string),
        }
    }

    #[test]
    fn forces_average_only_attempts_that_touched_and_the_rest_are_counted_apart() {
        let plan = TidPlan {
            scenarios: vec![TidScenario::Phantom],
            methods: vec![PolicyKind::FfAct],
            trials: 4,
            attempts: 1,
            seed: 0,
        };
        let records = [
            record(0, Some(attempt(20.0, Some(2.0), None))),
            record(1, Some(attempt(24.0, Some(4.0), None))),
            // Failed before ScratchTapeEdge pressed: no force, and not 0 N in the mean.
            record(2, Some(attempt(0.0, None, Some("no_tape: no frame")))),
            record(3, None),
        ];
        let c = &tid_cells(&plan, &records)[0];
        assert_eq!(c.force_n.map(|s| (s.n, s.mean)), Some((2, 3.0)));
        assert_eq!(c.peak_n.map(|s| s.mean), Some(4.0));
        assert_eq!(c.no_contact, 1);
        assert_eq!(c.failures, vec![("no_tape".to_string(), 1)]);
        assert_eq!(c.errors, 1);
        assert_eq!(c.erl_mm[0].map(|s| s.n), Some(3));
    }
}
