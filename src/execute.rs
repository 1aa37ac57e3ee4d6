//! One run of a tree against a robot, as `redress run` and the evaluations do it: the
//! step tracker, an optional recording and live progress, the runner, and the report.

use std::path::Path;

use bt_core::Tree;
use bt_core::syntax::FsProvider;

use crate::catalog::Procedure;
use crate::progress::Progress;
use crate::record::Recorder;
use crate::run_report::{Inputs, RunReport};
use crate::runner::{self, Outcome, Settings};
use crate::steps::{StepLog, StepTracker};
use crate::{CliError, Robot, SimRobot, Telemetry, TelemetryHandle, registry};

/// How to run, besides the tree and the robot.
pub struct Run<'a> {
    /// The world, in words, for the report.
    pub world: &'a str,
    /// The catalog's procedure id, when run by id.
    pub procedure: Option<&'a str>,
    /// Print steps, log lines and transitions to standard error while running.
    pub live: bool,
    /// Record the run with this recorder (already created on the robot).
    pub recorder: Option<Recorder>,
    /// Ticks, time limit, pacing.
    pub settings: Settings,
}

/// What a run did.
pub struct Ran {
    /// How the runner ended.
    pub outcome: Outcome,
    /// The report.
    pub report: RunReport,
    /// The telemetry at the end.
    pub telemetry: Telemetry,
    /// The steps and every failure.
    pub steps: StepLog,
    /// The recording's size in bytes, when recorded.
    pub recorded: Option<u64>,
}

/// Run `tree` against `robot` (whose telemetry is `telemetry`) until it finishes, then
/// report; the recording gets the report as its summary and is finalised.
pub fn execute(
    tree: &mut Tree<Robot>,
    robot: &mut Robot,
    telemetry: &TelemetryHandle,
    run: Run<'_>,
) -> Result<Ran, CliError> {
    let Run {
        world,
        procedure,
        live,
        mut recorder,
        settings,
    } = run;
    if let Some(r) = &recorder {
        tree.add_observer(r.observer());
    }
    let (tracker, steps) = StepTracker::new(tree.nodes(), Some(telemetry.clone()), live);
    tree.add_observer(Box::new(tracker));
    if live {
        tree.add_observer(Box::new(Progress::stderr(tree.nodes())));
    }
    let outcome = match recorder.as_mut() {
        Some(r) => runner::run_with(tree, robot, &settings, &mut |robot, now| {
            r.after_tick(robot, now)
        }),
        None => runner::run(tree, robot, &settings),
    };
    // The strips as they lie at the end, failed run or not.
    let strips = robot
        .tape_inspector()
        .and_then(|t| t.inspect())
        .unwrap_or_default();
    let record = telemetry.snapshot();
    let report = RunReport::new(Inputs {
        tree,
        outcome: &outcome,
        world,
        procedure,
        telemetry: &record,
        steps: &steps,
        strips: &strips,
    });
    let recorded = match recorder {
        Some(r) => Some(r.finish(&serde_json::to_value(&report)?)?),
        None => None,
    };
    Ok(Ran {
        outcome,
        report,
        telemetry: record,
        steps,
        recorded,
    })
}

/// A procedure's tree with its parameters applied, its warnings dropped (for evaluations
/// and tests; `redress run` prints them).
pub fn procedure_tree(p: &Procedure) -> Result<Tree<Robot>, CliError> {
    let mut tree = bt_core::load(&registry(), &FsProvider, &p.tree, None)?.tree;
    p.apply_to_tree(&mut tree)?;
    Ok(tree)
}

/// Run procedure `p` quietly in the simulated `scenario`, recorded to `record` if given.
pub fn run_procedure(
    p: &Procedure,
    scenario: sim_hal::Scenario,
    record: Option<&Path>,
    settings: Settings,
) -> Result<(Ran, SimRobotTruth), CliError> {
    let mut tree = procedure_tree(p)?;
    let sim = SimRobot::new(scenario)?;
    let telemetry = sim.telemetry();
    let region = sim.anatomy().region;
    let seed = sim.scenario().seed;
    let mut robot = sim.into_robot();
    let world = format!("simulation: {} (seed {seed})", p.scenario.display());
    let recorder = match record {
        Some(path) => {
            let meta = crate::record::RunMeta {
                command: format!("run_procedure {} seed {seed}", p.id),
                procedure: Some(p.id.clone()),
                tree: tree.name().to_string(),
                files: Vec::new(),
                scenario: String::new(),
                seed: Some(seed),
            };
            Some(Recorder::create(
                path,
                &meta,
                tree.nodes(),
                &mut robot,
                &telemetry,
            )?)
        }
        None => None,
    };
    let ran = execute(
        &mut tree,
        &mut robot,
        &telemetry,
        Run {
            world: &world,
            procedure: Some(&p.id),
            live: false,
            recorder,
            settings,
        },
    )?;
    let inspector = robot.tape_inspector().ok();
    let (dressing, gauze) = match inspector {
        Some(i) => (i.dressing().ok().flatten(), i.gauze().ok().flatten()),
        None => (None, None),
    };
    let strips = robot
        .tape_inspector()
        .and_then(|t| t.inspect())
        .unwrap_or_default();
    let moving = [hal::ArmId::Hand, hal::ArmId::Gripper]
        .into_iter()
        .any(|id| {
            robot
                .arm(id)
                .is_ok_and(|a| matches!(a.state().motion, hal::Motion::Moving { .. }))
        });
    Ok((
        ran,
        SimRobotTruth {
            region_limit: region.max_force(),
            dressing,
            gauze,
            strips,
            moving,
        },
    ))
}

/// What the simulator knows of a procedure's result at the end.
#[derive(Clone, Debug)]
pub struct SimRobotTruth {
    /// The body region's skin force limit, N (ISO/TS 15066).
    pub region_limit: f64,
    /// The old dressing: how far it came off.
    pub dressing: Option<hal::DressingReport>,
    /// The new pad, once it lies on the skin.
    pub gauze: Option<hal::GauzeReport>,
    /// The strips as they lie.
    pub strips: Vec<hal::StripReport>,
    /// Whether an arm was still moving at the end (after the tree was halted).
    pub moving: bool,
}
