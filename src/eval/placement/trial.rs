//! One placement trial: what it is given, what it measures, and the adapter that runs it
//! in the simulator.

use std::fmt;
use std::sync::Arc;
use std::time::Duration;

use bt_core::{Status, Value};
use sim_hal::tape::HeldTape;
use sim_hal::{Scenario, Site};

use crate::run::{Finish, Run, Settings, World, end_truth};
use thiserror::Error;

use super::spec::{Strategy, TrialSpec};
use crate::eval::common::trials::in_parallel;

/// What one trial measured.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialOutcome {
    /// Fraction of the strip adhered to the skin, 0..=1.
    pub coverage: f64,
    /// Number of wrinkles in the placed strip.
    pub wrinkles: usize,
    /// Total length of the wrinkles, mm.
    pub wrinkle_mm: f64,
    /// Length of strip bridging hollows without touching the skin, mm.
    pub bridged_mm: f64,
    /// Peak contact force on the skin during placement, N.
    pub peak_force_n: f64,
    /// Maximum removal force (MRF) of the placed strip, N.
    pub removal_force_n: f64,
    /// Simulated time the trial took, s.
    pub sim_time_s: f64,
    /// Strip length the robot measured by tensioning it, mm (unset if it never did).
    pub length_mm: Option<f64>,
    /// Why the tree failed, if it did; the metrics still count.
    pub failure: Option<String>,
}

/// Why a trial could not produce an outcome at all.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum TrialError {
    /// The trial's world or tree could not be set up.
    #[error("setup failed: {0}")]
    Setup(String),
    /// The trial panicked; the runner caught it so that the other trials still count.
    #[error("panicked: {0}")]
    Panicked(String),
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

/// The placement tree every trial runs; its blackboard's `strategy` and `dir` are set
/// per trial.
const TREE: &str = include_str!("../../../trees/place_strip.ron");
/// Where the tree text comes from, for messages.
const TREE_NAME: &str = "trees/place_strip.ron";
/// Simulated time after which a trial is stopped as hung.
const MAX_TIME: Duration = Duration::from_secs(120);

/// The strip each site's trials place: length (mm) and direction, across the wound and
/// around the body part, as far as both arms reach around that anatomy. Leg, hip and sole
/// strips are within the paper's 150–400 mm where the model's anatomy allows; the heel
/// model (30–34 mm radii) only lets both arms wrap 60 mm around it.
pub fn site_strip(site: Site) -> (f64, [f64; 3]) {
    match site {
        Site::LowerLeg => (120.0, [0.0, 1.0, 0.0]),
        Site::Hip => (150.0, [0.0, 1.0, 0.0]),
        Site::PlantarSole => (100.0, [0.0, 1.0, 0.0]),
        Site::PosteriorHeel => (60.0, [0.0, 1.0, 0.0]),
    }
}

/// The world of a trial: the site's default scenario with the site's strip held above
/// the wound.
pub fn placement_scenario(site: Site, seed: u64) -> Scenario {
    let (length_mm, _) = site_strip(site);
    let mut scenario = Scenario::new(site, seed);
    scenario.held_tape = Some(HeldTape {
        length_mm,
        width_mm: 25.0,
    });
    scenario
}

/// Run one placement trial in the simulator: a fresh world of the spec's site and seed
/// with a strip held above the wound, the placement tree with the spec's strategy, and
/// the strip's inspection at the end (also when the tree failed: a strip placed badly
/// still lies where it lies).
pub fn placement_trial(spec: &TrialSpec) -> Result<TrialOutcome, TrialError> {
    let (_, dir) = site_strip(spec.site);
    run_placement(placement_scenario(spec.site, spec.seed), spec.strategy, dir)
}

/// Run the placement tree in `scenario` (which must hold a strip) with `strategy`, the
/// strip laid along `dir` across the wound.
pub fn run_placement(
    scenario: Scenario,
    strategy: Strategy,
    dir: [f64; 3],
) -> Result<TrialOutcome, TrialError> {
    let setup = |e: &dyn fmt::Display| TrialError::Setup(e.to_string());
    let mut world = World::simulated(scenario, None).map_err(|e| setup(&e))?;
    let registry = crate::registry::registry();
    let mut tree = bt_core::load_str(&registry, TREE_NAME, TREE)
        .map_err(|e| {
            setup(&format!(
                "{TREE_NAME} does not load: {:?}",
                e.report.diagnostics
            ))
        })?
        .tree;
    let board = tree.blackboard_mut();
    board
        .set("strategy", strategy.name())
        .and_then(|()| board.set("dir", Value::FloatList(Arc::from(dir.as_slice()))))
        .map_err(|e| setup(&e))?;
    let settings = Settings {
        max_time: MAX_TIME,
        ..Settings::default()
    };
    let outcome = Run::new(settings)
        .execute(&mut tree, &mut world)
        .map_err(|e| setup(&e))?
        .outcome;
    let failure = match &outcome.finish {
        Finish::Done(Status::Success) => None,
        Finish::Done(_) => Some(match tree.failure() {
            Some(f) => format!("{}: {}", f.path, f.reason),
            None => "the tree failed".to_string(),
        }),
        Finish::StillRunning => Some(format!("still running after {MAX_TIME:?}")),
        Finish::Backend(e) => Some(format!("simulator: {e}")),
    };
    let length_mm = tree.blackboard().get::<f64>("length_mm").ok();
    let report = end_truth(&mut world)
        .strips
        .last()
        .copied()
        .ok_or_else(|| setup(&"the world has no strip"))?;
    Ok(TrialOutcome {
        coverage: report.coverage,
        wrinkles: report.wrinkles,
        wrinkle_mm: report.wrinkled * 1e3,
        bridged_mm: report.bridged * 1e3,
        peak_force_n: report.peak_force,
        removal_force_n: report.removal_force,
        sim_time_s: outcome.elapsed.as_secs_f64(),
        length_mm,
        failure,
    })
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;
    use crate::eval::placement::spec::Plan;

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

    #[test]
    fn every_strategy_is_one_the_placement_skill_takes() {
        for s in Strategy::ALL {
            let skill: skills::tape::Strategy = s.name().parse().unwrap();
            assert_eq!(skill.name(), s.name());
            assert_eq!(s.name().parse::<Strategy>(), Ok(s));
        }
    }
}
