//! Running an evaluation: every (site, strategy, trial) as an independent job on a thread
//! pool, collected in a fixed order whatever the scheduling.

use std::panic::{AssertUnwindSafe, catch_unwind};

use rayon::prelude::*;
use sim_hal::Site;

use super::trial::{Strategy, TrialError, TrialOutcome, TrialSpec};

/// What to evaluate: the grid of sites × strategies × trials and the base seed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// Sites, in the order of the report's column groups.
    pub sites: Vec<Site>,
    /// Strategies, in the order of the report's rows.
    pub strategies: Vec<Strategy>,
    /// Trials per (site, strategy) cell.
    pub trials: u32,
    /// Seed of trial 0; trial `i` uses `seed + i` (wrapping).
    pub seed: u64,
}

impl Plan {
    /// The seed of trial `trial`. Every (site, strategy) cell uses the same seeds, so that
    /// the strategies are compared on the same scanned surfaces and tissue draws.
    pub fn trial_seed(&self, trial: u32) -> u64 {
        // Wrapping keeps every `--seed` valid; the seeds stay distinct within a run.
        self.seed.wrapping_add(u64::from(trial))
    }

    /// Every trial of the plan, ordered by site, then strategy, then trial index.
    pub fn specs(&self) -> Vec<TrialSpec> {
        let mut specs = Vec::with_capacity(self.len());
        for &site in &self.sites {
            for &strategy in &self.strategies {
                for trial in 0..self.trials {
                    specs.push(TrialSpec {
                        site,
                        strategy,
                        trial,
                        seed: self.trial_seed(trial),
                    });
                }
            }
        }
        specs
    }

    /// How many trials the plan holds.
    pub fn len(&self) -> usize {
        self.sites.len() * self.strategies.len() * self.trials as usize
    }

    /// Whether the plan holds no trial.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One trial and what came of it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRecord {
    /// The trial.
    pub spec: TrialSpec,
    /// Its measurements, or why there are none.
    pub result: Result<TrialOutcome, TrialError>,
}

/// Run every trial of `specs` on `jobs` threads (at least one) and return the records in
/// the order of `specs`. `done` is called once after each trial, from the worker thread.
///
/// A panicking trial becomes a [`TrialError::Panicked`] record: one broken trial must not
/// throw away the others' results.
pub fn run_trials<F, D>(
    specs: &[TrialSpec],
    jobs: usize,
    done: D,
    trial: F,
) -> Result<Vec<TrialRecord>, rayon::ThreadPoolBuildError>
where
    F: Fn(&TrialSpec) -> Result<TrialOutcome, TrialError> + Sync,
    D: Fn() + Sync,
{
    let results = in_parallel(specs, jobs, "eval", done, trial, TrialError::Panicked)?;
    Ok(specs
        .iter()
        .zip(results)
        .map(|(spec, result)| TrialRecord {
            spec: spec.clone(),
            result,
        })
        .collect())
}

/// Run `trial` on every spec on a pool of `jobs` threads (at least one) named `name-i`,
/// results in the order of `specs`; `done` is called after each, from its worker. A
/// trial that panics gives `Err(panicked(message))`: one broken trial must not throw the
/// others' results away.
pub fn in_parallel<S, T, E, F, D>(
    specs: &[S],
    jobs: usize,
    name: &'static str,
    done: D,
    trial: F,
    panicked: fn(String) -> E,
) -> Result<Vec<Result<T, E>>, rayon::ThreadPoolBuildError>
where
    S: Sync,
    T: Send,
    E: Send,
    F: Fn(&S) -> Result<T, E> + Sync,
    D: Fn() + Sync,
{
    // A pool of its own rather than rayon's global one: `--jobs` is honoured even when
    // the global pool was already started with another size (tests, library callers).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .thread_name(move |i| format!("{name}-{i}"))
        .build()?;
    Ok(pool.install(|| {
        // An indexed parallel iterator collects into input order.
        specs
            .par_iter()
            .map(|spec| {
                let result = catch_unwind(AssertUnwindSafe(|| trial(spec)))
                    .unwrap_or_else(|payload| Err(panicked(panic_message(&*payload))));
                done();
                result
            })
            .collect()
    }))
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_owned()
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;

    fn plan() -> Plan {
        Plan {
            sites: vec![Site::Hip, Site::LowerLeg],
            strategies: vec![Strategy::Impedance, Strategy::Baseline, Strategy::Position],
            trials: 5,
            seed: 40,
        }
    }

    /// A fake trial whose amount of work depends on the spec, so that the workers finish
    /// out of order, and whose result depends on the spec alone.
    fn fake(spec: &TrialSpec) -> Result<TrialOutcome, TrialError> {
        let rounds = 1_000 + (spec.seed * 7919 + spec.strategy as u64 * 104_729) % 200_000;
        let mut x = spec.seed ^ 0x9e37_79b9_7f4a_7c15;
        for _ in 0..rounds {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
        }
        if spec.trial == 3 && spec.strategy == Strategy::Position {
            return Err(TrialError::Setup(format!("no mesh for seed {}", spec.seed)));
        }
        Ok(TrialOutcome {
            coverage: (x % 1000) as f64 / 1000.0,
            wrinkles: (x % 4) as usize,
            wrinkle_mm: 0.0,
            bridged_mm: 0.0,
            peak_force_n: spec.seed as f64,
            removal_force_n: (x % 30) as f64,
            sim_time_s: 1.0,
            length_mm: Some(120.0),
            failure: (spec.trial == 1).then(|| "timeout".to_owned()),
        })
    }

    #[test]
    fn specs_are_ordered_by_site_strategy_trial_with_shared_seeds() {
        let p = plan();
        let specs = p.specs();
        assert_eq!(specs.len(), p.len());
        assert_eq!(specs.len(), 30);
        assert_eq!(
            specs[0],
            TrialSpec {
                site: Site::Hip,
                strategy: Strategy::Impedance,
                trial: 0,
                seed: 40
            }
        );
        assert_eq!(specs[6].strategy, Strategy::Baseline);
        assert_eq!(specs[6].trial, 1);
        assert_eq!(specs[15].site, Site::LowerLeg);
        // The same seeds in every cell.
        for cell in specs.chunks(5) {
            let seeds: Vec<u64> = cell.iter().map(|s| s.seed).collect();
            assert_eq!(seeds, [40, 41, 42, 43, 44]);
        }
    }

    #[test]
    fn seeds_wrap_instead_of_overflowing() {
        let p = Plan {
            seed: u64::MAX,
            ..plan()
        };
        assert_eq!(p.trial_seed(0), u64::MAX);
        assert_eq!(p.trial_seed(2), 1);
    }

    #[test]
    fn results_do_not_depend_on_the_number_of_threads() {
        let specs = plan().specs();
        let serial = run_trials(&specs, 1, || {}, fake).unwrap();
        for jobs in [2, 3, 8] {
            let parallel = run_trials(&specs, jobs, || {}, fake).unwrap();
            assert_eq!(parallel, serial, "{jobs} jobs");
        }
        let order: Vec<_> = serial.iter().map(|r| r.spec.clone()).collect();
        assert_eq!(order, specs);
        assert_eq!(serial.iter().filter(|r| r.result.is_err()).count(), 2);
    }

    #[test]
    fn done_is_called_once_per_trial() {
        let specs = plan().specs();
        let count = AtomicUsize::new(0);
        run_trials(
            &specs,
            4,
            || {
                count.fetch_add(1, Ordering::Relaxed);
            },
            fake,
        )
        .unwrap();
        assert_eq!(count.into_inner(), specs.len());
    }

    #[test]
    fn a_panicking_trial_is_recorded_and_the_others_still_run() {
        let specs = plan().specs();
        let records = run_trials(
            &specs,
            3,
            || {},
            |s: &TrialSpec| {
                if s.trial == 2 {
                    panic!("boom at {}", s.seed);
                }
                fake(s)
            },
        )
        .unwrap();
        assert_eq!(records.len(), specs.len());
        assert_eq!(
            records[2].result,
            Err(TrialError::Panicked("boom at 42".to_owned()))
        );
        assert!(records[0].result.is_ok());
    }
}
