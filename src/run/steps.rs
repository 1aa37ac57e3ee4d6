//! The steps of a run as a person follows them: the tree's top-level named nodes
//! (`remove_dressing`, `place_gauze`, `strip_1`, …), when each ran and how it ended, and
//! every failure on the way (a retried grasp, the cause of an abort).
//!
//! A step is a node with a name and no named ancestor, one per repetition inside a
//! `Repeat` ([`StepMap`]). [`StepTracker`] is the tree's
//! observer; with `live` it also prints a line on standard error as each step starts and
//! ends, with the peak skin force so far and the strips placed.

use std::io::Write;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use bt_core::{Failure, NodeId, NodeStatus, Observer, Transition};

use crate::run::TelemetryHandle;
use crate::run::step_map::StepMap;

/// How a step ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepStatus {
    /// Never started.
    NotReached,
    /// Started and not finished (the run stopped in it).
    Running,
    /// Succeeded.
    Success,
    /// Failed.
    Failure,
}

impl StepStatus {
    /// For reports.
    pub fn word(self) -> &'static str {
        match self {
            StepStatus::NotReached => "not reached",
            StepStatus::Running => "stopped",
            StepStatus::Success => "success",
            StepStatus::Failure => "failure",
        }
    }
}

/// One step of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Its name in the tree.
    pub name: String,
    /// Its node id.
    pub node: NodeId,
    /// Robot time it first started.
    pub started: Option<Duration>,
    /// Robot time it last finished.
    pub ended: Option<Duration>,
    /// How it ended.
    pub status: StepStatus,
    /// Largest true skin force while it ran, N (simulated runs).
    pub peak_skin_force: Option<f64>,
}

/// A failure that started at a node.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureAt {
    /// Robot time.
    pub time: Duration,
    /// The node's path.
    pub path: String,
    /// The failure's code.
    pub code: String,
    /// Its message.
    pub message: String,
}

#[derive(Debug, Default)]
struct Tracking {
    steps: Vec<Step>,
    /// Which step each transition is part of.
    map: StepMap,
    failures: Vec<FailureAt>,
}

/// The steps and failures of a run so far; clones share one record.
#[derive(Clone, Debug, Default)]
pub struct StepLog(Arc<Mutex<Tracking>>);

impl StepLog {
    fn lock(&self) -> MutexGuard<'_, Tracking> {
        // Only the tracker writes and never panics holding the lock.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The steps, in tree order.
    pub fn steps(&self) -> Vec<Step> {
        self.lock().steps.clone()
    }

    /// Every failure, in order.
    pub fn failures(&self) -> Vec<FailureAt> {
        self.lock().failures.clone()
    }
}

/// Observes a tree's steps (see the module doc).
pub struct StepTracker {
    log: StepLog,
    telemetry: Option<TelemetryHandle>,
    live: bool,
}

impl StepTracker {
    /// A tracker of the steps `map` finds, reading each step's peak skin force from the
    /// robot's `telemetry`; `live` prints progress to standard error.
    pub fn new(map: StepMap, telemetry: Option<TelemetryHandle>, live: bool) -> (Self, StepLog) {
        let t = Tracking {
            steps: map
                .steps()
                .iter()
                .map(|(name, node)| Step {
                    name: name.clone(),
                    node: *node,
                    started: None,
                    ended: None,
                    status: StepStatus::NotReached,
                    peak_skin_force: None,
                })
                .collect(),
            map,
            failures: Vec::new(),
        };
        let log = StepLog(Arc::new(Mutex::new(t)));
        (
            StepTracker {
                log: log.clone(),
                telemetry,
                live,
            },
            log,
        )
    }

    fn say(&self, line: &str) {
        // Progress is best effort: a closed stderr must not stop a run.
        let _ = writeln!(std::io::stderr(), "{line}");
    }
}

/// `strip_N` steps that succeeded, and all of them.
fn strips(steps: &[Step]) -> (usize, usize) {
    let is_strip = |s: &&Step| {
        s.name
            .strip_prefix("strip_")
            .is_some_and(|k| k.parse::<u32>().is_ok())
    };
    let all = steps.iter().filter(is_strip).count();
    let done = steps
        .iter()
        .filter(is_strip)
        .filter(|s| s.status == StepStatus::Success)
        .count();
    (done, all)
}

impl Observer for StepTracker {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let line = {
            let mut g = self.log.lock();
            let Some(k) = g.map.step(t) else {
                return;
            };
            let total = g.steps.len();
            let step = &mut g.steps[k];
            match t.to {
                NodeStatus::Running if t.from == NodeStatus::Idle => {
                    if let Some(tel) = &self.telemetry {
                        tel.take_window_peak();
                    }
                    step.started.get_or_insert(t.time);
                    step.status = StepStatus::Running;
                    format!(
                        "{:>10.3}s  ▶ step {}/{total}: {}",
                        t.time.as_secs_f64(),
                        k + 1,
                        step.name
                    )
                }
                NodeStatus::Success | NodeStatus::Failure => {
                    if let Some(tel) = &self.telemetry
                        && tel.snapshot().knows_skin_force
                    {
                        let peak = tel.take_window_peak();
                        let before = step.peak_skin_force.unwrap_or(0.0);
                        step.peak_skin_force = Some(before.max(peak));
                    }
                    step.ended = Some(t.time);
                    step.status = if t.to == NodeStatus::Success {
                        StepStatus::Success
                    } else {
                        StepStatus::Failure
                    };
                    let (name, status) = (step.name.clone(), step.status);
                    let took = step
                        .started
                        .map_or(0.0, |s| t.time.saturating_sub(s).as_secs_f64());
                    let (done, all) = strips(&g.steps);
                    let mut line = format!(
                        "{:>10.3}s  {} {name}: {} after {took:.1} s",
                        t.time.as_secs_f64(),
                        if status == StepStatus::Success {
                            "✔"
                        } else {
                            "✘"
                        },
                        status.word()
                    );
                    if all > 0 {
                        line.push_str(&format!(", strips placed {done}/{all}"));
                    }
                    if let Some(tel) = self.telemetry.as_ref().filter(|_| self.live) {
                        let s = tel.snapshot();
                        if s.knows_skin_force {
                            line.push_str(&format!(
                                ", peak skin force so far {:.2} N",
                                s.peak_skin_force
                            ));
                        }
                        line.push_str(&format!(", peak F/T {:.2} N", s.peak_ft_force));
                    }
                    line
                }
                _ => return,
            }
        };
        if self.live {
            self.say(&line);
        }
    }

    fn on_failure(&mut self, time: Duration, _node: NodeId, path: &str, reason: &Failure) {
        self.log.lock().failures.push(FailureAt {
            time,
            path: path.to_string(),
            code: reason.code.to_string(),
            message: reason.message.to_string(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry;

    const TREE: &str = r#"TreeFile(main: "m", trees: { "m": Tree(root: Fallback([
        Sequence([
            Named("first", Sequence([Named("inner", Action("Wait", { "duration": "20ms" }))])),
            Named("strip_1", Retry(2, Action("AlwaysFailure", {}))),
            Named("never", Action("Wait", { "duration": "1s" })),
        ]),
        Named("abort", Action("AlwaysFailure", {})),
    ])) })"#;

    #[test]
    fn top_level_named_nodes_are_steps_with_their_times_and_ends() {
        let mut tree = bt_core::load_str(&registry(), "t.ron", TREE).unwrap().tree;
        let (tracker, log) = StepTracker::new(StepMap::of(&tree), None, false);
        tree.add_observer(Box::new(tracker));
        let mut world =
            crate::run::World::simulated(sim_hal::Scenario::new(sim_hal::Site::LowerLeg, 0), None)
                .unwrap();
        let o = crate::run::tick_loop::run(
            &mut tree,
            &mut world,
            &crate::run::tick_loop::Settings::default(),
        );
        assert_eq!(
            o.finish,
            crate::run::tick_loop::Finish::Done(bt_core::Status::Failure)
        );
        let steps = log.steps();
        let names: Vec<_> = steps.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            ["first", "strip_1", "never", "abort"],
            "`inner` has a named parent"
        );
        let status: Vec<_> = steps.iter().map(|s| s.status).collect();
        use StepStatus::*;
        assert_eq!(status, [Success, Failure, NotReached, Failure]);
        assert_eq!(steps[0].started, Some(Duration::ZERO));
        assert_eq!(steps[0].ended, Some(Duration::from_millis(20)));
        assert_eq!(strips(&steps), (0, 1));
        // Both attempts of strip_1's leaf, then the abort: every failure, in order.
        let codes: Vec<_> = log.failures().iter().map(|f| f.path.clone()).collect();
        assert_eq!(codes.len(), 3, "{codes:?}");
        assert!(codes[2].ends_with("abort"), "{codes:?}");
    }
}
