//! One TID trial: a world, a policy, and attempts of AlignFingertip → ScratchTapeEdge.

use std::time::Duration;

use bt_core::{Registry, Status};
use hal::Vec3;
use skills::detach::scratch::DemoSink;
use thiserror::Error;

use super::spec::{TidPlan, TidSettings, TidSpec, model_path};
use crate::eval::common::trials::in_parallel;
use crate::run::{Finish, Robot, Run, Settings, SimRobot, World};

/// What one attempt did.
#[derive(Clone, Debug, PartialEq)]
pub struct AttemptOutcome {
    /// The tape's effective removal length after it, mm (the furthest any attempt got).
    pub erl_mm: f64,
    /// Largest force on the surface the F/T sensor measured during the scratch, N; `None`
    /// when the attempt never pressed on the surface (it failed before, or never touched).
    pub peak_force: Option<f64>,
    /// Mean force while touching, N; `None` likewise (never 0 standing in for "no data").
    pub mean_force: Option<f64>,
    /// How far the nail landed from where it aimed, mm.
    pub align_error_mm: Option<f64>,
    /// `code: message` of the failing node, when the attempt failed.
    pub failure: Option<String>,
}

/// What a trial did.
#[derive(Clone, Debug, PartialEq)]
pub struct TidOutcome {
    /// Per attempt, in order.
    pub attempts: Vec<AttemptOutcome>,
    /// Largest true force on the surface over the trial, N (the simulator's contact
    /// model, not a sensor).
    pub peak_true_force: f64,
    /// Times the safety envelope stopped the arms.
    pub safety_stops: usize,
    /// Simulated time, s.
    pub sim_s: f64,
}

/// Why a trial could not run at all.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TidError {
    /// The world could not be built.
    #[error("scenario {0}: {1}")]
    World(String, String),
    /// The attempt's tree did not load (e.g. a missing model file).
    #[error("{0}")]
    Tree(String),
    /// The simulator's control loop failed.
    #[error("control loop: {0}")]
    Backend(String),
    /// The trial panicked; the runner caught it so that the other trials still count.
    #[error("panicked: {0}")]
    Panicked(String),
}

fn list(v: Vec3) -> String {
    format!("[{}, {}, {}]", v.x, v.y, v.z)
}

/// The attempt's tree: align at `near`, then scratch.
fn attempt_tree(spec: &TidSpec, settings: &TidSettings, near: Vec3) -> String {
    let model = if spec.policy.learned() {
        let p = model_path(&settings.models, spec.policy, spec.scenario);
        format!(
            r#""model": "{}","#,
            p.display().to_string().replace('\\', "/")
        )
    } else {
        String::new()
    };
    let operator = settings.operator.map_or(-1, |o| o as i64);
    format!(
        r#"TreeFile(main: "tid", trees: {{ "tid": Tree(root: Sequence([
            Action("AlignFingertip", {{ "near": {near}, "error_mm": "{{align_error}}",
                "inward": "{{inward}}" }}),
            Action("ScratchTapeEdge", {{ "policy": "{policy}", {model} "inward": "{{inward}}",
                "force_limit": {limit}, "duration": "{secs}s", "operator": {operator},
                "min_erl_mm": 0.0,
                "erl_mm": "{{erl}}", "peak_force": "{{peak}}", "mean_force": "{{mean}}" }}),
        ])) }})"#,
        near = list(near),
        policy = spec.policy.name(),
        limit = settings.force_limit,
        secs = settings.duration.as_secs_f64(),
    )
}

/// A trial and what came of it.
#[derive(Clone, Debug, PartialEq)]
pub struct TidRecord {
    /// The trial.
    pub spec: TidSpec,
    /// Its outcome, or why it could not run.
    pub result: Result<TidOutcome, TidError>,
}

/// Run every trial of a plan on `jobs` threads; `done` is called after each. A trial that
/// panics is recorded as [`TidError::Panicked`]: one broken trial must not throw the
/// others' results away.
pub fn run_tid(
    plan: &TidPlan,
    settings: &TidSettings,
    jobs: usize,
    done: impl Fn() + Sync,
) -> Result<Vec<TidRecord>, rayon::ThreadPoolBuildError> {
    let specs = plan.specs();
    let results = in_parallel(
        &specs,
        jobs,
        "tid",
        done,
        |spec| tid_trial(spec, settings),
        TidError::Panicked,
    )?;
    Ok(specs
        .into_iter()
        .zip(results)
        .map(|(spec, result)| TidRecord { spec, result })
        .collect())
}

/// Run a trial with the project's registry.
pub fn tid_trial(spec: &TidSpec, settings: &TidSettings) -> Result<TidOutcome, TidError> {
    run_trial(spec, settings, &crate::registry())
}

/// A registry whose ScratchTapeEdge also pushes every executed step into `sink`.
pub fn recording_registry(sink: DemoSink) -> Registry<Robot> {
    let mut r = Registry::with_builtins();
    // A fresh registry holds neither node yet, so neither registration can clash.
    let _ = skills::detach::align_fingertip::register(&mut r);
    let _ = skills::detach::scratch_tape_edge::register_recording(&mut r, sink);
    r
}

/// Run a trial's attempts with `registry`.
pub fn run_trial(
    spec: &TidSpec,
    settings: &TidSettings,
    registry: &Registry<Robot>,
) -> Result<TidOutcome, TidError> {
    let fail = |e: String| TidError::World(spec.scenario.name().into(), e);
    let sim = SimRobot::new(spec.scenario.scenario(spec.seed)).map_err(|e| fail(e.to_string()))?;
    let near = {
        let edge = sim
            .sim()
            .truth()
            .tape_edge()
            .ok_or_else(|| fail("no tape end to lift".into()))?;
        // A designer's rough guess of the end: 4 mm short of it and 3 mm to the side.
        let side = edge.inward().cross(&edge.normal());
        edge.end() - edge.inward() * 0.004 + side * 0.003
    };
    let mut world = World::of_sim(sim, None);
    let text = attempt_tree(spec, settings, near);
    let run = Settings {
        max_time: settings.duration + Duration::from_secs(30),
        ..Settings::default()
    };
    let mut attempts = Vec::new();
    for _ in 0..spec.attempts {
        let mut tree = bt_core::load_str(registry, "tid.ron", &text)
            .map_err(|e| TidError::Tree(e.to_string()))?
            .tree;
        let ran = Run::new(run)
            .execute(&mut tree, &mut world)
            .map_err(|e| TidError::Tree(e.to_string()))?;
        let failure = match ran.outcome.finish {
            Finish::Done(Status::Success) => None,
            Finish::Backend(e) => return Err(TidError::Backend(e.to_string())),
            Finish::StillRunning => Some("timeout: the attempt did not end".into()),
            Finish::Done(_) => Some(tree.failure().map_or_else(
                || "failed".to_string(),
                |f| format!("{}: {}", f.reason.code, f.reason.message),
            )),
        };
        let bb = tree.blackboard();
        // ScratchTapeEdge writes its forces when it ends; a mean of 0 means it never
        // pressed beyond the touch threshold. Either way there is no force to average.
        let mean_force = bb.get::<f64>("mean").ok().filter(|m| *m > 0.0);
        let peak_force = mean_force.and_then(|_| bb.get::<f64>("peak").ok());
        let erl = world
            .sim()
            .and_then(|s| s.truth().lifted_edge())
            .unwrap_or(0.0);
        attempts.push(AttemptOutcome {
            erl_mm: erl * 1e3,
            peak_force,
            mean_force,
            align_error_mm: bb.get("align_error").ok(),
            failure,
        });
    }
    let t = world.telemetry.snapshot();
    Ok(TidOutcome {
        attempts,
        peak_true_force: t.peak_skin_force,
        safety_stops: t
            .safety_events
            .iter()
            .filter(|e| matches!(e.kind, hal::safety::SafetyEventKind::ForceLimit { .. }))
            .count(),
        sim_s: world.robot().clock().now().as_secs_f64(),
    })
}
