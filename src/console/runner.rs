//! Starting a run from the console: the procedure with the clinician's parameters in
//! its simulated world, on a thread of its own (it goes on, and is recorded, whatever the
//! browsers do), its live snapshot published as it goes, its end written to the history.

use std::sync::atomic::AtomicBool;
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
use crate::console::words::{activity, step_name};
use crate::record::same_value;
use crate::run::{Recording, Run, Settings, World, procedure_tree};

/// Points kept per plot (one per 100 ms of robot time: the last minute).
const PLOT_POINTS: usize = 600;
/// Wall time between two snapshots sent to the browsers.
const PUBLISH_EVERY: Duration = Duration::from_millis(100);

fn lock(s: &Mutex<Snapshot>) -> MutexGuard<'_, Snapshot> {
    s.lock().unwrap_or_else(|p| p.into_inner())
}

/// Steps (named nodes with no named ancestor) and leaf kinds, by node index.
fn steps_of(nodes: &[NodeInfo]) -> Vec<Option<usize>> {
    let mut index = vec![None; nodes.len()];
    let mut n = 0;
    for (i, info) in nodes.iter().enumerate() {
        let mut named_above = false;
        let mut p = info.parent;
        while let Some(id) = p {
            if nodes[id.index()].name.is_some() {
                named_above = true;
                break;
            }
            p = nodes[id.index()].parent;
        }
        if info.name.is_some() && !named_above {
            index[i] = Some(n);
            n += 1;
        }
    }
    index
}

/// Keeps the snapshot's steps, activity, log, node states and board up to date.
struct LiveObserver {
    snap: Arc<Mutex<Snapshot>>,
    step_of: Vec<Option<usize>>,
    leaf: Vec<bool>,
    /// The board's values last put in the snapshot, by slot.
    board: Vec<Option<Value>>,
    /// Tree time of the first tick.
    start: Option<Duration>,
}

impl Observer for LiveObserver {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let mut s = lock(&self.snap);
        if let Some(Some(k)) = self.step_of.get(t.node.index())
            && let Some(step) = s.steps.get_mut(*k)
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
}

/// Start the run on its own thread; the live handle is returned at once.
pub fn start(s: Start) -> Result<Arc<LiveRun>, ConsoleError> {
    let mut loaded = procedure_tree(&s.procedure)?;
    let mut world = World::simulated(
        s.procedure.world(None).map_err(crate::Error::from)?,
        Some(&s.procedure.scenario),
    )?;
    if let Some(c) = s.procedure.parameters.force_ceiling_n {
        world.set_ceiling(c)?;
    }
    let nodes = loaded.tree.nodes().to_vec();
    let step_of = steps_of(&nodes);
    let params = s.procedure.parameters;
    let force_limit = params
        .force_ceiling_n
        .map_or(params.placement_force_limit_n, |c| {
            c.min(params.placement_force_limit_n)
        });
    let skin_limit = world.region.max_force();
    let first = Snapshot {
        run: s.run_id,
        state: "starting",
        steps: nodes
            .iter()
            .zip(&step_of)
            .filter(|(_, k)| k.is_some())
            .map(|(n, _)| LiveStep {
                name: step_name(n.name.as_deref().unwrap_or_default()),
                status: "waiting",
            })
            .collect(),
        activity: "Starting".into(),
        force_limit_n: force_limit,
        skin_limit_n: skin_limit,
        nodes: "i".repeat(nodes.len()),
        ..Snapshot::default()
    };
    let (tx, _) = watch::channel(first.clone());
    let operator = Arc::new(ConsoleOperator::default());
    let stop = Arc::new(AtomicBool::new(false));
    let live = Arc::new(LiveRun {
        tx,
        operator: operator.clone(),
        stop: stop.clone(),
        tree: nodes
            .iter()
            .map(|n| DrawNode {
                label: n.name.clone().unwrap_or_else(|| n.type_name.clone()),
                type_name: n.type_name.clone(),
                parent: n.parent.map(|p| p.index()),
                children: n.children.iter().map(|c| c.index()).collect(),
            })
            .collect(),
    });
    let snap = Arc::new(Mutex::new(first));
    loaded.tree.add_observer(Box::new(LiveObserver {
        snap: snap.clone(),
        step_of,
        leaf: nodes
            .iter()
            .map(|n| matches!(n.kind, NodeKind::Action | NodeKind::Condition))
            .collect(),
        board: Vec::new(),
        start: None,
    }));
    let hook_live = live.clone();
    let hook_snap = snap.clone();
    let wall = Instant::now();
    let mut last_publish: Option<Instant> = None;
    let mut last_sample = Duration::ZERO;
    let mut started: Option<Duration> = None;
    let speed = s.speed.max(0.01);
    let hook = Box::new(move |world: &mut World, now: Duration| {
        let start = *started.get_or_insert(now);
        let t = now.saturating_sub(start);
        let mut guard = lock(&hook_snap);
        let sn = &mut *guard;
        sn.t_s = t.as_secs_f64();
        if now >= last_sample + Duration::from_millis(100) || sn.force.is_empty() {
            last_sample = now;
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
        let question = hook_live.operator.pending();
        let changed = question != sn.question;
        sn.question = question;
        sn.state = if hook_live.stop.load(std::sync::atomic::Ordering::Relaxed) {
            "stopping"
        } else if sn.question.is_some() {
            "waiting"
        } else {
            "running"
        };
        if changed || last_publish.is_none_or(|p| p.elapsed() >= PUBLISH_EVERY) {
            sn.seq += 1;
            hook_live.tx.send_replace(sn.clone());
            last_publish = Some(Instant::now());
        }
        drop(guard);
        // Paced so a clinician can watch (`--speed`): wall time no less than robot time
        // divided by the speed.
        let due = Duration::from_secs_f64(t.as_secs_f64() / speed);
        if let Some(left) = due.checked_sub(wall.elapsed()) {
            std::thread::sleep(left.min(Duration::from_millis(50)));
        }
    });
    let run = Run::new(Settings {
        max_time: Duration::from_secs(900),
        ..Settings::default()
    })
    .procedure(&s.procedure.id)
    .operator(operator)
    .stop_with_abort(stop)
    .each_tick(hook)
    .record(Recording {
        path: s.recording.clone(),
        command: format!("redress serve: run {} of {}", s.run_id, s.procedure.id),
        files: loaded.files.clone(),
    });
    let end_live = live.clone();
    let Start {
        db,
        run_id,
        procedure,
        ..
    } = s;
    std::thread::spawn(move || {
        let mut tree = loaded.tree;
        let result = run.execute(&mut tree, &mut world);
        let (outcome, report, recording) = match result {
            Ok(ran) => {
                let r = plain(&ran, skin_limit, force_limit, procedure.parameters.strips);
                let json = serde_json::to_string(&r).unwrap_or_default();
                let rec = ran.recorded.as_ref().map(|(p, _)| p.display().to_string());
                (r.headline, json, rec)
            }
            Err(e) => (format!("The run could not go on: {e}"), String::new(), None),
        };
        if let Err(e) = db.end_run(run_id, &outcome, &report, recording.as_deref()) {
            eprintln!("error: run {run_id}: {e}");
        }
        let mut sn = lock(&snap);
        sn.state = "finished";
        sn.question = None;
        sn.activity = "Finished".into();
        sn.outcome = Some(outcome);
        sn.seq += 1;
        end_live.tx.send_replace(sn.clone());
    });
    Ok(live)
}
