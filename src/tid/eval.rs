//! `redress eval tid`: the paper's Table I protocol in simulation — every (scenario,
//! method, trial) a world of its own with `attempts` attempts of up to 10 s each — run in
//! parallel and collected in a fixed order.

use rayon::prelude::*;
use skills::detach::scratch::PolicyKind;

use super::TidScenario;
use super::trial::{TidError, TidOutcome, TidSettings, TidSpec, tid_trial};
use crate::eval::stats::Summary;

/// What to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct TidPlan {
    /// The table's column groups.
    pub scenarios: Vec<TidScenario>,
    /// The table's rows.
    pub methods: Vec<PolicyKind>,
    /// Trials per cell.
    pub trials: u32,
    /// Attempts per trial.
    pub attempts: u32,
    /// Trial i's world uses `seed + i` in every cell.
    pub seed: u64,
}

impl TidPlan {
    /// Every trial, by scenario, then method, then trial.
    pub fn specs(&self) -> Vec<TidSpec> {
        let mut out = Vec::new();
        for &scenario in &self.scenarios {
            for &policy in &self.methods {
                for trial in 0..self.trials {
                    out.push(TidSpec {
                        scenario,
                        policy,
                        trial,
                        seed: self.seed.wrapping_add(u64::from(trial)),
                        attempts: self.attempts,
                    });
                }
            }
        }
        out
    }
}

/// A trial and what came of it.
#[derive(Clone, Debug, PartialEq)]
pub struct TidRecord {
    /// The trial.
    pub spec: TidSpec,
    /// Its outcome, or why it could not run.
    pub result: Result<TidOutcome, TidError>,
}

/// Run every trial of a plan on `jobs` threads; `done` is called after each.
pub fn run_tid(
    plan: &TidPlan,
    settings: &TidSettings,
    jobs: usize,
    done: impl Fn() + Sync,
) -> Result<Vec<TidRecord>, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    Ok(pool.install(|| {
        plan.specs()
            .into_par_iter()
            .map(|spec| {
                let result = tid_trial(&spec, settings);
                done();
                TidRecord { spec, result }
            })
            .collect()
    }))
}

/// One (scenario, method) cell.
#[derive(Clone, Debug, PartialEq)]
pub struct TidCell {
    /// Where.
    pub scenario: TidScenario,
    /// Which policy.
    pub method: PolicyKind,
    /// ERL after each attempt (index k: after k + 1 attempts), mm.
    pub erl_mm: Vec<Option<Summary>>,
    /// Mean force while touching in the first attempt, N.
    pub force_n: Option<Summary>,
    /// Peak force in the first attempt, N.
    pub peak_n: Option<Summary>,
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
            let first = |f: fn(&super::AttemptOutcome) -> f64| {
                let v: Vec<f64> = ok
                    .iter()
                    .filter_map(|o| o.attempts.first())
                    .map(f)
                    .collect();
                Summary::of(&v)
            };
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
                failures: failure_codes(&ok),
                errors: runs.len() - ok.len(),
            });
        }
    }
    cells
}
