//! One run of a tree in a [`World`], as `redress run`, every evaluation and the tests do
//! it: the step tracker, live progress and a recording if asked for, the tick loop, and
//! the report. This is the one place where a run's metadata and recorder are made.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use bt_core::{Operator, Tree};

use crate::error::Error;
use crate::record::{Recorder, RunMeta};
use crate::run::estimate_tracker::EstimateTracker;
use crate::run::live::Progress;
use crate::run::report::{Inputs, RunReport};
use crate::run::robot::Robot;
use crate::run::skill_scopes::SkillScopes;
use crate::run::step_map::StepMap;
use crate::run::steps::{StepLog, StepTracker};
use crate::run::telemetry::Telemetry;
use crate::run::tick_loop::{self, Outcome, Settings};
use crate::run::tree_file::TreeFiles;
use crate::run::world::World;

/// Where and how to record a run.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// The MCAP file to write (its folder is made if missing).
    pub path: PathBuf,
    /// The command that started the run, for people.
    pub command: String,
    /// (path, text) of the tree file and its includes.
    pub files: TreeFiles,
}

/// Called after every tick with the world and the robot's time (a console's live view).
pub type TickHook = Box<dyn FnMut(&mut World, Duration) + Send>;

/// How to run a tree, besides the tree and the world.
#[derive(Default)]
pub struct Run {
    procedure: Option<String>,
    live: bool,
    record: Option<Recording>,
    settings: Settings,
    operator: Option<Arc<dyn Operator>>,
    stop: Option<Arc<AtomicBool>>,
    each_tick: Option<TickHook>,
}

/// What a run did.
pub struct Ran {
    /// How the tick loop ended.
    pub outcome: Outcome,
    /// The report.
    pub report: RunReport,
    /// The telemetry at the end.
    pub telemetry: Telemetry,
    /// The steps and every failure.
    pub steps: StepLog,
    /// The recording and its size in bytes, when recorded.
    pub recorded: Option<(PathBuf, u64)>,
    /// The safe abort run after a [`Run::stop_with_abort`] stop, when there was one.
    pub stopped: Option<super::stop::Stopped>,
}

impl Run {
    /// A quiet, unrecorded run with `settings`.
    pub fn new(settings: Settings) -> Self {
        Run {
            settings,
            ..Run::default()
        }
    }

    /// The catalog procedure being run, for the report and the recording.
    pub fn procedure(mut self, id: &str) -> Self {
        self.procedure = Some(id.to_owned());
        self
    }

    /// Print steps, log lines and transitions to standard error while running.
    pub fn live(mut self, live: bool) -> Self {
        self.live = live;
        self
    }

    /// Record the run.
    pub fn record(mut self, recording: Recording) -> Self {
        self.record = Some(recording);
        self
    }

    /// Who answers the tree's `Confirm` gates (default: the tree's own, which approves).
    pub fn operator(mut self, operator: Arc<dyn Operator>) -> Self {
        self.operator = Some(operator);
        self
    }

    /// Stop when `flag` is set (instead of at Ctrl-C): the tree is halted, then a
    /// `SafeAbort` runs in the same world, recorded too, since halting the tree alone
    /// would leave the arms where they were (the tree's own abort branch never runs).
    pub fn stop_with_abort(mut self, flag: Arc<AtomicBool>) -> Self {
        self.stop = Some(flag);
        self
    }

    /// Call `hook` after every tick, the abort's too.
    pub fn each_tick(mut self, hook: TickHook) -> Self {
        self.each_tick = Some(hook);
        self
    }

    /// Run `tree` in `world` until it finishes, then report; a recording gets the report
    /// as its summary and is finalised, whatever the outcome.
    pub fn execute(self, tree: &mut Tree<Robot>, world: &mut World) -> Result<Ran, Error> {
        let Run {
            procedure,
            live,
            record,
            settings,
            operator,
            stop,
            mut each_tick,
        } = self;
        if let Some(o) = operator {
            tree.set_operator(o);
        }
        let mut recorder = match &record {
            Some(r) => Some(start_recording(r, procedure.as_deref(), tree, world)?),
            None => None,
        };
        if let Some(r) = &recorder {
            tree.add_observer(r.observer());
        }
        let (tracker, steps) =
            StepTracker::new(StepMap::of(tree), Some(world.telemetry.clone()), live);
        tree.add_observer(Box::new(tracker));
        tree.add_observer(Box::new(EstimateTracker::new(world.telemetry.clone())));
        tree.add_observer(Box::new(SkillScopes::new(
            tree.nodes(),
            world.telemetry.clone(),
        )));
        if live {
            tree.add_observer(Box::new(Progress::stderr(tree.nodes())));
        }
        let mut on_tick = |world: &mut World, now: Duration| {
            if let Some(r) = recorder.as_mut() {
                r.after_tick(world.robot(), now);
            }
            if let Some(h) = each_tick.as_mut() {
                h(world, now);
            }
        };
        let (outcome, stopped) = match &stop {
            Some(flag) => {
                let outcome = tick_loop::run_until(tree, world, &settings, flag, &mut on_tick);
                let stopped = if outcome.interrupted {
                    Some(super::stop::safe_abort(world, &settings, &mut on_tick)?)
                } else {
                    None
                };
                (outcome, stopped)
            }
            None => (
                tick_loop::run_with(tree, world, &settings, &mut on_tick),
                None,
            ),
        };
        // The strips as they lie at the end, failed run or not (the simulator's truth).
        let strips = world
            .sim()
            .map(|s| s.truth().strip_reports())
            .unwrap_or_default();
        world.resolve_estimates();
        let telemetry = world.telemetry.snapshot();
        let estimates = world.telemetry.estimates_so_far();
        let report = RunReport::new(Inputs {
            tree,
            outcome: &outcome,
            world: &world.description,
            procedure: procedure.as_deref(),
            telemetry: &telemetry,
            steps: &steps,
            strips: &strips,
            estimates: &estimates,
        });
        let recorded = match (recorder, record) {
            (Some(r), Some(to)) => {
                let mut summary = serde_json::to_value(&report)?;
                if let (Some(s), serde_json::Value::Object(o)) = (&stopped, &mut summary) {
                    o.insert("stopped".into(), serde_json::to_value(s)?);
                }
                Some((to.path, r.finish(&summary)?))
            }
            _ => None,
        };
        Ok(Ran {
            outcome,
            report,
            telemetry,
            steps,
            recorded,
            stopped,
        })
    }
}

/// The recorder of a run: its metadata (command, procedure, tree files, the scenario as
/// it ran, seed) and the robot's state before the first tick.
fn start_recording(
    r: &Recording,
    procedure: Option<&str>,
    tree: &Tree<Robot>,
    world: &mut World,
) -> Result<Recorder, Error> {
    if let Some(dir) = r.path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Write {
            path: dir.display().to_string(),
            source,
        })?;
    }
    let meta = RunMeta {
        command: r.command.clone(),
        procedure: procedure.map(str::to_owned),
        tree: tree.name().to_string(),
        files: r.files.clone(),
        scenario: world.scenario.clone(),
        seed: world.seed,
    };
    let telemetry = world.telemetry.clone();
    Ok(Recorder::create(
        &r.path,
        &meta,
        tree.nodes(),
        world.robot(),
        &telemetry,
    )?)
}
