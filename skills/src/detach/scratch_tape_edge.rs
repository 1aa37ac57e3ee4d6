//! ScratchTapeEdge: scratch a tape's end loose with the nail, by one of the policies of
//! [`super::scratch`] — the paper's tape initial detachment.
//!
//! Starts where AlignFingertip left the nail (touching the substrate just beyond the end,
//! tool x along the tape). Every `period` the policy gets an [`Observation`] and returns a
//! chunk of `chunk_size` displacements; the displacement executed is the temporal ensemble
//! of every chunk covering the step (weights exp(−m·i), m = `decay`), added to the
//! commanded tip position and run as a straight move over the period (position control
//! for `mp`, impedance for the others). The attempt ends after `duration`, or when the
//! policy has finished its stroke; the nail then lifts 10 mm off.
//!
//! **Speed.** Whatever a policy asks, the tip moves at most 10 mm/s.
//!
//! **Force.** The envelope's limit is set to `force_limit` for the attempt, so the HAL
//! stops the arm the control step a reading crosses it. Above it, the node keeps every
//! policy under 80 % of the limit itself: whenever the pressing force is higher, it
//! pulls the commanded tip back along the normal by the excess over the stiffness and
//! refuses any action that presses further in. A policy that is too quick for that (a
//! rigid surface under position control) meets the envelope and fails with `safety`.
//!
//! Outputs: the effective removal length (ERL, mm: how far from its end the tape is
//! detached, from the HAL's tape inspection), and the peak and mean force on the surface
//! while touching it (N, from the F/T sensor). Succeeds when the ERL is at least
//! `min_erl_mm` (or the robot cannot measure it).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    BuildError, Ctx, Failure, Leaf, NodeManifest, NodeResult, PortBindings, Registry,
    RegistryError, Status,
};
use hal::{ArmCommand, ArmId, CameraId, CartesianTrajectory, Motion, Pose, StopReason, Vec3};

use super::ensemble::TipEnsemble;
use super::scratch::{
    ActPolicy, ChunkModel, DemoSink, DemoStep, Expert, ExpertParams, ModelKind, MotionPlan,
    MpParams, Observation, Policy, PolicyKind, expert::EXPERT_STIFFNESS,
};
use crate::Robot;
use crate::checks::{FORCE_LIMIT, point};
use crate::fail;
use crate::motion::straight::hold_on_halt;
use crate::perception::centre_line::tape_centre_line;

/// Node type name in tree files.
pub const NAME: &str = "ScratchTapeEdge";

/// The policy step when a tree does not set `period`.
pub const DEFAULT_PERIOD: Duration = Duration::from_millis(50);

/// Share of the force limit above which the node overrides the policy.
const GOVERNOR: f64 = 0.8;
/// Stiffness the governor assumes under position control, N/m (skin-like; on anything
/// stiffer it backs off too little, and the envelope has the last word).
const POSITION_GOVERNOR_K: f64 = 2000.0;
/// A force above this touches the surface, N (four times the F/T noise).
const TOUCHING: f64 = 0.2;
/// Lift-off at the end, m, and its duration.
const LIFT: f64 = 0.01;
const LIFT_TIME: Duration = Duration::from_millis(500);
/// Fastest the node lets any policy move the tip, m/s: twice the experts' fastest stroke,
/// so that a learned policy meeting what it was never shown cannot lunge.
const MAX_TIP_SPEED: f64 = 0.01;
/// Waypoint spacing of the per-step moves.
const SAMPLE: Duration = Duration::from_millis(10);

#[derive(Clone, Copy, Debug, Default)]
struct Forces {
    peak: f64,
    sum: f64,
    n: u64,
}

impl Forces {
    fn add(&mut self, f: f64) {
        self.peak = self.peak.max(f);
        if f > TOUCHING {
            self.sum += f;
            self.n += 1;
        }
    }
    fn mean(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum / self.n as f64
        }
    }
}

struct Attempt {
    policy: Policy,
    ensemble: TipEnsemble,
    /// The tool's pose at the start: its orientation is held throughout.
    start: Pose,
    /// The tip frame: at the start's position, z along the tool's z (into the surface),
    /// x along the tape.
    frame: Pose,
    started: Duration,
    period: Duration,
    duration: Duration,
    next: Duration,
    chunk: usize,
    limit: f64,
    min_erl_mm: f64,
    /// The commanded tip position, start tip frame, m.
    commanded: Vec3,
    forces: Forces,
    lifting: bool,
}

bt_core::leaf_ports! {
    /// ScratchTapeEdge's ports.
    struct Ports {
        /// The policy (a literal): `expert` is `expert_ff`.
        policy: in Arc<str>, required, choices(PolicyKind::NAMES);
        /// Model file of a learned policy (safetensors), relative to the tree file.
        model: in PathBuf, optional;
        /// Direction into the tape along the surface (AlignFingertip's `inward`; default:
        /// the tool's x).
        inward: in Arc<[f64]>, if_written, check(point -> Vec3);
        /// Force limit on the surface.
        force_limit: in f64 = 10.0, unit("N"), range(FORCE_LIMIT);
        /// Actions per chunk, C (default: the model's, or 10).
        chunk_size: in i64, if_written, unit("actions"), range(1..=200);
        /// Temporal ensembling's m: weights exp(−m·i), i = 0 the oldest chunk.
        decay: in f64 = 0.1, range(0.0..=10.0);
        /// Policy step.
        period: in Duration = DEFAULT_PERIOD, range(SAMPLE..=Duration::from_secs(1));
        /// Longest attempt.
        duration: in Duration = Duration::from_secs(10),
            range(Duration::from_millis(100)..=Duration::from_secs(120));
        /// Least lifted length that counts as success.
        min_erl_mm: in f64 = 2.0, unit("mm"), range(0.0..=100.0);
        /// Experts only: which operator (a seed; −1 the typical one).
        operator: in i64 = -1;
        /// Effective removal length.
        erl_mm: out f64, unit("mm");
        /// Largest force on the surface.
        peak_force: out f64, unit("N");
        /// Mean force while touching.
        mean_force: out f64, unit("N");
    }
}

/// A learned policy's model, loaded when the tree is built.
#[derive(Clone, Debug)]
enum Model {
    Ridge(Arc<ChunkModel>),
    Act(Arc<ActPolicy>),
}

impl Model {
    fn load(kind: ModelKind, path: &std::path::Path) -> Result<Self, String> {
        match kind {
            ModelKind::Ridge => ChunkModel::load(path)
                .map(|m| Model::Ridge(Arc::new(m)))
                .map_err(|e| e.to_string()),
            ModelKind::Act => ActPolicy::load(path)
                .map(|m| Model::Act(Arc::new(m)))
                .map_err(|e| e.to_string()),
        }
    }

    fn chunk(&self) -> usize {
        match self {
            Model::Ridge(m) => m.chunk(),
            Model::Act(m) => m.chunk(),
        }
    }

    fn period_s(&self) -> f64 {
        match self {
            Model::Ridge(m) => m.period_s(),
            Model::Act(m) => m.period_s(),
        }
    }

    fn policy(&self) -> Policy {
        match self {
            Model::Ridge(m) => Policy::Ridge(m.clone()),
            Model::Act(m) => Policy::Act(m.clone()),
        }
    }
}

struct ScratchTapeEdge {
    kind: PolicyKind,
    model: Option<Model>,
    sink: Option<DemoSink>,
    ports: Ports,
    run: Option<Attempt>,
}

/// Chunk size when neither the tree nor a model gives one.
const DEFAULT_CHUNK: usize = 10;

/// The force on the surface in the tip frame, N, from the F/T sensor.
fn tip_force(cx: &mut Ctx<'_, Robot>, frame: &Pose) -> Result<Vec3, Failure> {
    let ft = cx.world.force_torque().map_err(fail::hal)?;
    let w = ft.wrench().value;
    // The sensor reads the surface's push on the hand; the surface feels the opposite.
    Ok(frame.rotation.inverse() * (ft.pose().rotation * -w.force))
}

impl ScratchTapeEdge {
    fn begin(&self, cx: &mut Ctx<'_, Robot>) -> Result<Attempt, Failure> {
        let p = &self.ports;
        let limit = p.force_limit(cx)?;
        let decay = p.decay(cx)?;
        let period = p.period(cx)?;
        let duration = p.duration(cx)?;
        let min_erl_mm = p.min_erl_mm(cx)?;
        let operator = p.operator(cx)?;
        // Chunk sizes are in 1–200, the declaration's range.
        let chunk = match (&self.model, p.chunk_size(cx)?) {
            (Some(m), Some(c)) if c as usize > m.chunk() => {
                return Err(Failure::port(
                    "chunk_size",
                    format!("the model predicts {} actions, not {c}", m.chunk()),
                ));
            }
            (_, Some(c)) => c as usize,
            (Some(m), None) => m.chunk(),
            (None, None) => DEFAULT_CHUNK,
        };
        let ensemble = TipEnsemble::new(chunk, decay).map_err(|e| Failure::port("decay", e))?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        let limit = cx.world.set_force_limit(limit).map_err(fail::hal)?;
        let start = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        let z = start.rotation * Vec3::z();
        let x = self
            .ports
            .inward(cx)?
            .unwrap_or_else(|| start.rotation * Vec3::x());
        let x = (x - z * x.dot(&z)).try_normalize(1e-9).ok_or_else(|| {
            Failure::port("inward", "runs along the tool's z axis, not the surface")
        })?;
        let frame = Pose::from_parts(
            start.translation,
            nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]),
            ),
        );
        let policy = match (self.kind, &self.model) {
            (PolicyKind::Mp, _) => Policy::Mp(None),
            (k, Some(m)) if k.learned() => m.policy(),
            (k, _) => {
                let feedback = k.expert().unwrap_or(true);
                let params = if operator < 0 {
                    ExpertParams::typical(feedback)
                } else {
                    ExpertParams::draw(feedback, operator as u64)
                };
                Policy::Expert(Box::new(Expert::new(params, operator.max(0) as u64)))
            }
        };
        let now = cx.now();
        Ok(Attempt {
            policy,
            ensemble,
            start,
            frame,
            started: now,
            period,
            duration,
            next: now,
            chunk,
            limit,
            min_erl_mm,
            commanded: Vec3::zeros(),
            forces: Forces::default(),
            lifting: false,
        })
    }

    /// Write the outputs and decide the attempt.
    fn finish(&self, cx: &mut Ctx<'_, Robot>, run: &Attempt) -> NodeResult {
        let erl = cx
            .world
            .tape_inspector()
            .and_then(|i| i.lifted_edge())
            .ok()
            .flatten()
            .map(|m| m * 1e3);
        if let Some(erl) = erl {
            cx.set(&self.ports.erl_mm, erl)?;
        }
        cx.set(&self.ports.peak_force, run.forces.peak)?;
        cx.set(&self.ports.mean_force, run.forces.mean())?;
        cx.log(&format!(
            "{}: ERL {}, force peak {:.2} N, mean {:.2} N",
            self.kind.name(),
            erl.map_or("not measured".into(), |e| format!("{e:.1} mm")),
            run.forces.peak,
            run.forces.mean()
        ));
        match erl {
            Some(e) if e < run.min_erl_mm => Err(Failure::new(
                "not_lifted",
                format!(
                    "the tape's end lifted {e:.1} mm, {:.1} mm needed",
                    run.min_erl_mm
                ),
            )),
            _ => Ok(Status::Success),
        }
    }

    fn observe(
        &self,
        cx: &mut Ctx<'_, Robot>,
        run: &Attempt,
        force: Vec3,
    ) -> Result<Observation, Failure> {
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        let tip = run
            .frame
            .inverse_transform_point(&tool.translation.vector.into())
            .coords;
        let cam = cx.world.camera(CameraId::Wrist).map_err(fail::hal)?;
        // Only a learned policy and a recording look at the masks; a frame costs a render.
        let wanted = run.policy.sees_masks() || self.sink.is_some();
        let width = cam.intrinsics().width;
        let (tape, fingertip) = match wanted.then(|| cam.frame(width)).flatten() {
            Some(f) => (f.tape, f.fingertip),
            None => {
                let k = cam.intrinsics();
                (
                    hal::Mask::new(k.width, k.height),
                    hal::Mask::new(k.width, k.height),
                )
            }
        };
        Ok(Observation {
            t: cx.now().saturating_sub(run.started).as_secs_f64(),
            force,
            tip,
            tape,
            fingertip,
        })
    }

    /// Plan the baseline on the wrist camera's current frame.
    fn plan(cx: &mut Ctx<'_, Robot>, run: &Attempt) -> Result<MotionPlan, Failure> {
        let pad = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.pad();
        let cam = cx.world.camera(CameraId::Wrist).map_err(fail::hal)?;
        let (k, pose) = (cam.intrinsics(), cam.pose());
        let frame = cam
            .frame(k.width)
            .ok_or_else(|| Failure::new("no_tape", "the wrist camera has no frame"))?;
        let nail = run.start.translation.vector + run.start.rotation * Vec3::z() * pad;
        let (_, line) =
            tape_centre_line(&frame, &k, &pose, &nail).map_err(|w| Failure::new("no_tape", w))?;
        MotionPlan::plan(
            &line,
            &run.frame,
            pad,
            run.period.as_secs_f64(),
            MpParams::default(),
        )
        .map_err(|w| Failure::new("no_tape", w))
    }

    /// Move the commanded tip to `to` (start tip frame) over `over`.
    fn command(
        cx: &mut Ctx<'_, Robot>,
        run: &mut Attempt,
        to: Vec3,
        over: Duration,
    ) -> Result<(), Failure> {
        let pose = |p: Vec3| {
            Pose::from_parts(
                (run.frame * nalgebra::Point3::from(p)).coords.into(),
                run.start.rotation,
            )
        };
        let t = CartesianTrajectory::straight(pose(run.commanded), pose(to), over, SAMPLE)
            .map_err(|e| Failure::new("stopped", e.to_string()))?;
        run.commanded = to;
        let mode = run.policy.mode();
        cx.world
            .arm(ArmId::Hand)
            .and_then(|a| {
                a.command(ArmCommand::Follow {
                    trajectory: t,
                    mode,
                })
            })
            .map_err(fail::hal)
    }

    fn tick(&mut self, cx: &mut Ctx<'_, Robot>, run: &mut Attempt) -> NodeResult {
        match cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().motion {
            Motion::Stopped(StopReason::Safety(why)) => {
                // The outputs say how far it got; the failure is the stop, whatever the ERL
                // (found by `redress eval faults`: an F/T spike read as `not_lifted`).
                let _ = self.finish(cx, run);
                return Err(Failure::new("safety", why));
            }
            Motion::Stopped(StopReason::Unreachable(why)) => {
                return Err(Failure::new("unreachable", why));
            }
            Motion::Stopped(StopReason::Commanded) => {
                return Err(Failure::new("stopped", "the hand arm's motion was stopped"));
            }
            Motion::Done if run.lifting => return self.finish(cx, run),
            _ => {}
        }
        if run.lifting {
            return Ok(Status::Running);
        }
        let force = tip_force(cx, &run.frame)?;
        let pressing = force.norm();
        run.forces.add(pressing);
        let now = cx.now();
        let over = pressing - GOVERNOR * run.limit;
        let stiffness = match run.policy {
            Policy::Mp(_) => POSITION_GOVERNOR_K,
            _ => EXPERT_STIFFNESS,
        };
        if over > 0.0 {
            let back = run.commanded - Vec3::z() * (over / stiffness);
            Self::command(cx, run, back, SAMPLE)?;
        }
        if now < run.next {
            return Ok(Status::Running);
        }
        run.next += run.period;
        if matches!(run.policy, Policy::Mp(None)) {
            run.policy = Policy::Mp(Some(Self::plan(cx, run)?));
        }
        let obs = self.observe(cx, run, force)?;
        let elapsed = now.saturating_sub(run.started);
        if elapsed >= run.duration || run.policy.done(&obs) {
            run.lifting = true;
            let up = run.commanded - Vec3::z() * LIFT;
            Self::command(cx, run, up, LIFT_TIME)?;
            return Ok(Status::Running);
        }
        let chunk = run
            .policy
            .act(&obs, run.chunk, run.period.as_secs_f64())
            .map_err(|e| Failure::new("policy", e))?;
        run.ensemble
            .push(&chunk)
            .map_err(|e| Failure::new("policy", e.to_string()))?;
        let mut a = run.ensemble.current().unwrap_or_default();
        run.ensemble.advance();
        let most = MAX_TIP_SPEED * run.period.as_secs_f64();
        if a.norm() > most {
            a *= most / a.norm();
        }
        if over > 0.0 {
            a.z = a.z.min(0.0);
        }
        if let Some(sink) = &self.sink
            && let Ok(mut steps) = sink.lock()
        {
            steps.push(DemoStep::new(&obs, a));
        }
        let to = run.commanded + a;
        Self::command(cx, run, to, run.period)?;
        Ok(Status::Running)
    }
}

impl Leaf<Robot> for ScratchTapeEdge {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.run = None;
        let run = self.begin(cx)?;
        self.run = Some(run);
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(mut run) = self.run.take() else {
            return Err(Failure::new("stopped", "no scratch in progress"));
        };
        let status = self.tick(cx, &mut run)?;
        if status == Status::Running {
            self.run = Some(run);
        }
        Ok(status)
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.run.take().is_some() {
            hold_on_halt(cx, ArmId::Hand);
        }
    }
}

fn build(p: &PortBindings<'_>, sink: Option<DemoSink>) -> Result<ScratchTapeEdge, BuildError> {
    let ports = Ports::bind(p)?;
    let name: Arc<str> = p
        .literal("policy")?
        .ok_or_else(|| BuildError::port("policy", "port 'policy' is required"))?;
    let kind = PolicyKind::parse(&name)
        .map_err(|w| BuildError::port("policy", format!("port 'policy': {w}")))?;
    let model = match (p.literal::<PathBuf>("model")?, kind.model()) {
        (Some(path), Some(model_kind)) => {
            let m = Model::load(model_kind, &path)
                .map_err(|e| BuildError::port("model", format!("port 'model': {e}")))?;
            Some(m)
        }
        (Some(_), None) => {
            return Err(BuildError::port(
                "model",
                format!("port 'model': policy {} does not use a model", kind.name()),
            ));
        }
        (None, Some(_)) => {
            return Err(BuildError::port(
                "model",
                format!(
                    "port 'model': policy {} needs a model file (`redress train tid` writes \
                     them; trees/policies/ holds the shipped ones)",
                    kind.name()
                ),
            ));
        }
        (None, None) => None,
    };
    if let (Some(m), Ok(Some(period))) = (&model, p.literal::<Duration>("period")) {
        let trained = Duration::from_secs_f64(m.period_s());
        if period != trained {
            return Err(BuildError::port(
                "period",
                format!("port 'period': the model was trained at {trained:?}, not {period:?}"),
            ));
        }
    }
    Ok(ScratchTapeEdge {
        kind,
        model,
        sink,
        ports,
        run: None,
    })
}

/// The ScratchTapeEdge manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Scratches a tape's end loose with the hand's nail (tape initial detachment), \
         starting from AlignFingertip's touch. `policy`: `mp` (the paper's baseline: the \
         mask's centre line, back-projected, tracked under position control), `expert_ff` \
         / `expert_nf` (scripted operators with and without force feedback), `ff_act` / \
         `nf_act` (ACT trained on their demonstrations) and `ff_ridge` / `nf_ridge` (a \
         ridge-regression baseline fitted to them); `model` names the safetensors file. \
         Action chunks are executed with temporal ensembling; the force stays under \
         `force_limit` (the node backs off at 80 %, the safety envelope stops at 100 %). \
         Writes the effective removal length and the peak and mean force; fails with \
         `not_lifted` below `min_erl_mm`.",
    )
    .failure(
        "not_lifted",
        "the end lifted less than `min_erl_mm`, or the robot cannot measure it",
    )
    .failure(
        "no_tape",
        "the `mp` policy sees no tape: no camera frame, or no centre line to track",
    )
    .failure(
        "policy",
        "the policy gave an action that is not finite, or its model failed to run",
    )
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register ScratchTapeEdge.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| build(p, None))
}

/// Register ScratchTapeEdge so that every step it executes is also pushed to `sink`
/// (recording demonstrations).
pub fn register_recording(r: &mut Registry<Robot>, sink: DemoSink) -> Result<(), RegistryError> {
    r.register(manifest(), move |p| build(p, Some(sink.clone())))
}
