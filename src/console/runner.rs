//! Starting a run from the console: the procedure with the clinician's parameters in
//! its simulated world, or on the real robot once its preflight passed (`--hal`), on a
//! thread of its own (it goes on, and is recorded, whatever the browsers do), its live
//! snapshot published as it goes, its end (or why the robot was not started) written to
//! the history.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use bt_core::{Blackboard, NodeId, NodeInfo, NodeKind, NodeStatus, Observer, Transition, Value};
use tokio::sync::watch;

use crate::catalog::Procedure;
use crate::console::db::Db;
use crate::console::designer::draw::short;
use crate::console::designer::{DrawNode, next_state};
use crate::console::error::ConsoleError;
use crate::console::live::{LiveRun, LiveStep, Snapshot};
use crate::console::operator::ConsoleOperator;
use crate::console::plain_report::plain;
use crate::console::robot::{Claim, ConsoleRobot};
use crate::console::words::{activity, step_name};
use crate::record::same_value;
use crate::run::step_map::StepMap;
use crate::run::{Ran, Recording, Run, Settings, TickHook, World, procedure_tree};

/// Points kept per plot (one per 100 ms of robot time: the last minute).
const PLOT_POINTS: usize = 600;
/// Wall time between two snapshots sent to the browsers.
const PUBLISH_EVERY: Duration = Duration::from_millis(100);

fn lock(s: &Mutex<Snapshot>) -> MutexGuard<'_, Snapshot> {
    s.lock().unwrap_or_else(|p| p.into_inner())
}

/// Keeps the snapshot's steps, activity, log, node states and board up to date.
struct LiveObserver {
    snap: Arc<Mutex<Snapshot>>,
    steps: StepMap,
    leaf: Vec<bool>,
    /// The board's values last put in the snapshot, by slot.
    board: Vec<Option<Value>>,
    /// Tree time of the first tick.
    start: Option<Duration>,
}

impl Observer for LiveObserver {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let mut s = lock(&self.snap);
        if let Some(k) = self.steps.step(t)
            && let Some(step) = s.steps.get_mut(k)
        {
            step.status = match t.to {
                NodeStatus::Running => "running",
                NodeStatus::Success => "done",
                NodeStatus::Failure => "failed",
                NodeStatus::Idle if t.from == NodeStatus::Running => "stopped",
                NodeStatus::Idle => step.status,
            };
        }
        if self.leaf.get(t.node.index()) == Some(&true) && t.to == NodeStatus::Running {
            s.activity = activity(t.node_type).to_owned();
        }
        let mut states = std::mem::take(&mut s.nodes).into_bytes();
        if let Some(c) = states.get_mut(t.node.index()) {
            *c = next_state(*c, t.from, t.to);
        }
        s.nodes = String::from_utf8(states).unwrap_or_default();
    }
    fn on_tick_end(&mut self, time: Duration, board: &Blackboard) {
        let start = *self.start.get_or_insert(time);
        let at = time.saturating_sub(start).as_secs_f64();
        self.board.resize(board.slots().len(), None);
        let mut s = lock(&self.snap);
        for ((info, now), last) in board.entries().zip(&mut self.board) {
            let now = now.cloned();
            if same_value(&now, last) {
                continue;
            }
            let text = now
                .as_ref()
                .and_then(|v| serde_json::to_value(v).ok())
                .map_or_else(|| "(empty)".to_string(), |v| short(&v));
            s.board.insert(info.name.clone(), (text, at));
            *last = now;
        }
    }
    fn on_log(&mut self, time: Duration, _node: NodeId, _path: &str, message: &str) {
        let mut s = lock(&self.snap);
        s.log
            .push(format!("{:.1} s  {message}", time.as_secs_f64()));
        let extra = s.log.len().saturating_sub(8);
        s.log.drain(..extra);
    }
}

/// What a console run is given.
pub struct Start {
    /// The database to complete the run's row in.
    pub db: Db,
    /// The run's id (its row exists).
    pub run_id: i64,
    /// The procedure with the clinician's parameters (and skin preset) applied.
    pub procedure: Procedure,
    /// The recording to write (a fresh file).
    pub recording: std::path::PathBuf,
    /// Simulated time per wall time.
    pub speed: f64,
    /// The robot to run on.
    pub robot: ConsoleRobot,
    /// The run's hold on it, released when the run ends.
    pub claim: Claim,
    /// Whether the procedure's ceiling is the fragile-skin one (for the preflight).
    pub fragile_skin: bool,
}

/// Start the run on its own thread; the live handle is returned at once.
pub fn start(s: Start) -> Result<Arc<LiveRun>, ConsoleError> {
    let mut loaded = procedure_tree(&s.procedure)?;
    let opening = s.robot.opening(&s.procedure)?;
    let region = opening.region(&s.procedure);
    let nodes = loaded.tree.nodes().to_vec();
    let steps = StepMap::of(&loaded.tree);
    let params = s.procedure.parameters;
    let limits = Limits {
        force_n: params
            .force_ceiling_n
            .map_or(params.placement_force_limit_n, |c| {
                c.min(params.placement_force_limit_n)
            }),
        skin_n: region.max_force(),
    };
    let mut first = first_snapshot(s.run_id, &nodes, &steps, &limits);
    if opening.is_real() {
        first.activity = "Checking the real robot before it moves".into();
    }
    let (tx, _) = watch::channel(first.clone());
    let operator = Arc::new(ConsoleOperator::default());
    let stop = Arc::new(AtomicBool::new(false));
    let live = Arc::new(LiveRun {
        tx,
        operator: operator.clone(),
        stop: stop.clone(),
        tree: drawing(&nodes),
    });
    let snap = Arc::new(Mutex::new(first));
    loaded.tree.add_observer(Box::new(LiveObserver {
        snap: snap.clone(),
        steps,
        leaf: nodes
            .iter()
            .map(|n| matches!(n.kind, NodeKind::Action | NodeKind::Condition))
            .collect(),
        board: Vec::new(),
        start: None,
    }));
    let run = Run::new(Settings {
        max_time: Duration::from_secs(900),
        ..Settings::default()
    })
    .procedure(&s.procedure.id)
    .operator(operator)
    .stop_with_abort(stop.clone())
    .each_tick(publisher(live.clone(), snap.clone(), s.speed))
    .record(Recording {
        path: s.recording.clone(),
        command: format!("redress serve: run {} of {}", s.run_id, s.procedure.id),
        files: loaded.files.clone(),
    });
    let end = Ending {
        db: s.db,
        run_id: s.run_id,
        strips: s.procedure.parameters.strips,
        limits,
        snap,
        live: live.clone(),
    };
    let name = loaded.tree.name().to_owned();
    let (procedure, fragile, claim) = (s.procedure, s.fragile_skin, s.claim);
    std::thread::spawn(move || {
        // Held until the run has ended: no second run drives the same arms meanwhile.
        let _claim = claim;
        match opening.open(&procedure, &nodes, &name, fragile, &stop) {
            Ok(mut world) => {
                let mut tree = loaded.tree;
                end.write(run.execute(&mut tree, &mut world));
            }
            Err(why) => {
                // Nothing was recorded: the file reserved for it would stay empty.
                let _ = std::fs::remove_file(&s.recording);
                end.finish(&why, "", None);
            }
        }
    });
    Ok(live)
}

/// The limits a clinician reads beside the values they constrain, N.
struct Limits {
    /// The placement's force limit, under the operator's ceiling.
    force_n: f64,
    /// The body region's skin force limit.
    skin_n: f64,
}

/// The snapshot before the first tick: every step waiting, every node idle.
fn first_snapshot(run: i64, nodes: &[NodeInfo], steps: &StepMap, limits: &Limits) -> Snapshot {
    Snapshot {
        run,
        state: "starting",
        steps: steps
            .steps()
            .iter()
            .map(|(name, _)| LiveStep {
                name: step_name(name),
                status: "waiting",
            })
            .collect(),
        activity: "Starting".into(),
        force_limit_n: limits.force_n,
        skin_limit_n: limits.skin_n,
        nodes: "i".repeat(nodes.len()),
        ..Snapshot::default()
    }
}

/// The tree as the designer view draws it.
fn drawing(nodes: &[NodeInfo]) -> Vec<DrawNode> {
    nodes
        .iter()
        .map(|n| DrawNode {
            label: n.name.clone().unwrap_or_else(|| n.type_name.clone()),
            type_name: n.type_name.clone(),
            parent: n.parent.map(|p| p.index()),
            children: n.children.iter().map(|c| c.index()).collect(),
        })
        .collect()
}

/// The hook run after every tick: samples the forces for the plots every 100 ms of robot
/// time, sends the snapshot to the browsers at most every [`PUBLISH_EVERY`] (at once when
/// a question comes or goes), and paces the run at `speed`.
fn publisher(live: Arc<LiveRun>, snap: Arc<Mutex<Snapshot>>, speed: f64) -> TickHook {
    let wall = Instant::now();
    let mut last_publish: Option<Instant> = None;
    let mut last_sample = Duration::ZERO;
    let mut started: Option<Duration> = None;
    let speed = speed.max(0.01);
    Box::new(move |world: &mut World, now: Duration| {
        let start = *started.get_or_insert(now);
        let t = now.saturating_sub(start);
        let mut guard = lock(&snap);
        let sn = &mut *guard;
        sn.t_s = t.as_secs_f64();
        if now >= last_sample + Duration::from_millis(100) || sn.force.is_empty() {
            last_sample = now;
            sample_forces(sn, world);
        }
        let question = live.operator.pending();
        let changed = question != sn.question;
        sn.question = question;
        sn.state = if live.stop.load(Ordering::Relaxed) {
            "stopping"
        } else if sn.question.is_some() {
            "waiting"
        } else {
            "running"
        };
        if changed || last_publish.is_none_or(|p| p.elapsed() >= PUBLISH_EVERY) {
            sn.seq += 1;
            live.tx.send_replace(sn.clone());
            last_publish = Some(Instant::now());
        }
        drop(guard);
        // Paced so a clinician can watch (`--speed`): wall time no less than robot time
        // divided by the speed. A real robot keeps its own time: a sleep here would only
        // hold up its control loop.
        let due = Duration::from_secs_f64(t.as_secs_f64() / speed);
        if world.sim().is_some()
            && let Some(left) = due.checked_sub(wall.elapsed())
        {
            std::thread::sleep(left.min(Duration::from_millis(50)));
        }
    })
}

/// One point of each plot: the F/T's force and the skin's peak since the last point,
/// the last [`PLOT_POINTS`] kept.
fn sample_forces(sn: &mut Snapshot, world: &mut World) {
    let ft = world
        .robot()
        .force_torque()
        .map(|f| f.wrench().value.force.norm())
        .unwrap_or(0.0);
    let skin = world.telemetry.take_window_peak();
    sn.force.push([sn.t_s, ft]);
    sn.skin.push([sn.t_s, skin]);
    for v in [&mut sn.force, &mut sn.skin] {
        let extra = v.len().saturating_sub(PLOT_POINTS);
        v.drain(..extra);
    }
}

/// What the run's thread does when the run ends: the history's row completed, the last
/// snapshot sent.
struct Ending {
    db: Db,
    run_id: i64,
    /// The strips the clinician planned.
    strips: u32,
    limits: Limits,
    snap: Arc<Mutex<Snapshot>>,
    live: Arc<LiveRun>,
}

impl Ending {
    /// Write the run's end, as it ended or why it could not go on.
    fn write(self, result: Result<Ran, crate::Error>) {
        let (outcome, report, recording) = match result {
            Ok(ran) => {
                let r = plain(&ran, self.limits.skin_n, self.limits.force_n, self.strips);
                let json = serde_json::to_string(&r).unwrap_or_default();
                let rec = ran.recorded.as_ref().map(|(p, _)| p.display().to_string());
                (r.headline, json, rec)
            }
            Err(e) => (format!("The run could not go on: {e}"), String::new(), None),
        };
        self.finish(&outcome, &report, recording.as_deref());
    }

    /// Complete the run's row with `outcome` (in words), its `report` (JSON, or empty)
    /// and its recording, and send the last snapshot.
    fn finish(self, outcome: &str, report: &str, recording: Option<&str>) {
        let run_id = self.run_id;
        if let Err(e) = self.db.end_run(run_id, outcome, report, recording) {
            eprintln!("error: run {run_id}: {e}");
        }
        let mut sn = lock(&self.snap);
        sn.state = "finished";
        sn.question = None;
        sn.activity = "Finished".into();
        sn.outcome = Some(outcome.to_owned());
        sn.seq += 1;
        self.live.tx.send_replace(sn.clone());
    }
}
