//! BimanualPlace: put a held strip on the skin with both arms (the paper's tape placing).
//!
//! 1. Scan the skin and plan the strip with Algorithm 1 on the *scanned* mesh, at `at`
//!    along `dir`, for the measured `length_mm` (see MeasureTape).
//! 2. Turn the plan into both grippers' timed paths (grip at the tape's ends), move them
//!    by the strategy's residual along the tension direction, and into tool poses (the
//!    pads hold the tape, `Arm::pad` in front of the tool point).
//! 3. Check both whole paths (approach, descent, placement) for reachability, then follow
//!    them with the strategy's control mode. Upright tools turning the shorter way round
//!    come first; a way that is out of reach, or brings a joint within 0.2 rad of its
//!    limit, gives way to the other turn, then to both tools leaning 6° towards their
//!    arms' bases (pivoting on the pads, so the strip's path stays as planned).
//! 4. Let go (gripper open, hand open), back both tools off along the skin normal, and
//!    read the strip's report from the tape inspection.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::{
    ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, StopReason, StripReport,
    Vec3, Waypoint,
};
use nalgebra::Translation3;

use super::strategy::{DEFAULT_BASELINE_FORCE, DEFAULT_RESIDUAL, NAMES, Strategy};
use crate::Robot;
use crate::checks::{
    FORCE, FORCE_LIMIT, MM_PER_M, arm_name, direction, force_below_limit, metres, point,
};
use crate::fail;
use crate::motion::lean::{LEAN, leaned};
use crate::motion::path::{Turn, approach_turning, retreat};
use crate::motion::reach::{Fitted, fit_with_room};
use crate::placement::{Execution, PlanParams, Side, gripper_paths, plan};

/// Node type name in tree files.
pub const NAME: &str = "BimanualPlace";

/// Height above the start poses the grippers travel to before descending, m.
const CLEARANCE: f64 = 0.03;
/// How far the tools back off after letting go, m.
const BACK_OFF: f64 = 0.03;
/// Time to open thumb and index past half travel: the RH56 sweeps its full range in
/// ≈ 0.8 s, so 0.4 s opens any pinch.
const RELEASE: Duration = Duration::from_millis(400);
/// Room from the joint limits below which a placement path tries the other way round,
/// rad: the arm controller's own limit avoidance acts within about this much of a limit
/// (the simulated arm's weighting band, `sim_hal` device/arm.rs), where it slows the
/// joint and the held strip falls behind the other arm's.
const ROOM: f64 = 0.2;
/// Which arm holds which end of the strip.
const ARMS: [(ArmId, Side); 2] = [(ArmId::Hand, Side::Start), (ArmId::Gripper, Side::End)];

#[derive(Clone, Copy, Debug)]
enum Phase {
    Placing,
    Releasing { until: Duration },
    BackingOff,
}

#[derive(Clone, Copy, Debug)]
struct Job {
    phase: Phase,
    normal: Vec3,
    min_coverage: f64,
}

bt_core::leaf_ports! {
    /// BimanualPlace's ports.
    struct Ports {
        /// Placement point [x, y, z] (the strip's middle).
        at: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Strip direction [dx, dy, dz]; projected onto the skin's tangent plane.
        dir: in Arc<[f64]>, required, check(direction -> Vec3);
        /// Strip length between the grips (MeasureTape's `length_mm`).
        length_mm: in f64, required, unit("mm"), range(20.0..=1000.0),
            renamed_from("length", "m", MM_PER_M);
        /// Execution strategy (the paper's Table II).
        strategy: in Arc<str> = "impedance_residual", choices(NAMES);
        /// Residual along the tension direction for impedance_residual.
        residual_mm: in f64 = DEFAULT_RESIDUAL * 1e3, unit("mm"), range(0.0..=20.0);
        /// Pressing force of the baseline strategy.
        baseline_force: in f64 = DEFAULT_BASELINE_FORCE, unit("N"), range(FORCE);
        /// Planner element length l_e.
        element_mm: in f64 = 1.0, unit("mm"), range(0.2..=10.0);
        /// Planner angle step δθ.
        step_deg: in f64 = 0.5, unit("°"), range(0.05..=5.0);
        /// Gripper speed limit while placing.
        speed_mm_s: in f64 = 20.0, unit("mm/s"), range(1.0..=100.0),
            renamed_from("speed", "m/s", MM_PER_M);
        /// Envelope force limit for this node (the envelope returns to its base limit when it ends).
        force_limit: in f64, optional, unit("N"), range(FORCE_LIMIT);
        /// Coverage below this fails the node; the paper calls < 0.7 inadequate.
        min_coverage: in f64 = 0.7, range(Range::new(0.0, 1.0).named("a fraction"));
        /// Adhered length / strip length, 0–1.
        coverage: out f64;
        /// Number of wrinkles.
        wrinkles: out i64;
        /// Length in wrinkles.
        wrinkle_mm: out f64, unit("mm");
        /// Largest force on the skin while placing.
        peak_force: out f64, unit("N");
        /// Estimated force to pull the strip off.
        removal_force: out f64, unit("N");
    }
}

struct BimanualPlace {
    ports: Ports,
    job: Option<Job>,
}

/// Move a pose's position by `d`.
fn shifted(p: &Pose, d: Vec3) -> Pose {
    let mut q = *p;
    q.translation.vector += d;
    q
}

impl BimanualPlace {
    /// Scan, plan, time, check and command both arms.
    fn begin(&self, cx: &mut Ctx<'_, Robot>) -> Result<Job, Failure> {
        let p = &self.ports;
        let at = p.at(cx)?;
        let dir = p.dir(cx)?;
        let length = metres(p.length_mm(cx)?);
        let residual = p.residual_mm(cx)? * 1e-3;
        let force = p.baseline_force(cx)?;
        let strategy = Strategy::parse(&p.strategy(cx)?, residual, force)
            .map_err(|why| Failure::port("strategy", why))?;
        let element = p.element_mm(cx)? * 1e-3;
        let step = p.step_deg(cx)?.to_radians();
        let speed = metres(p.speed_mm_s(cx)?);
        let limit = p.force_limit(cx)?;
        let min_coverage = p.min_coverage(cx)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        if let Some(asked) = limit {
            let set = cx.world.set_force_limit(asked).map_err(fail::hal)?;
            cx.log(&format!("force limit {set:.1} N"));
        }
        // The gripper must be there to let go at the end: find out before moving.
        cx.world.gripper().map_err(fail::hal)?;
        let skin = cx
            .world
            .scanner()
            .and_then(|s| s.scan())
            .map_err(fail::hal)?;
        let params = PlanParams {
            length,
            element,
            step,
            ..PlanParams::default()
        };
        let plan =
            plan(&skin, at, dir, &params).map_err(|e| Failure::new("plan", e.to_string()))?;
        // The plan's end poses are the end elements' centres; the grips hold the tape's
        // ends, half an element further out.
        let limits = Execution {
            grip_offset: 0.5 * element,
            max_speed: speed,
            ..Execution::default()
        };
        let paths =
            gripper_paths(&plan, &limits).map_err(|e| Failure::new("trajectory", e.to_string()))?;
        let normal = plan.normals[plan.normals.len() / 2];
        let offset = strategy.path_offset();
        let mut from = Vec::new();
        let mut work = Vec::new();
        let mut work_leaning = Vec::new();
        for (id, side) in ARMS {
            let (grips, tension) = match side {
                Side::Start => (&paths.start, &plan.start_tension),
                Side::End => (&paths.end, &plan.end_tension),
            };
            let arm = cx.world.arm(id).map_err(fail::hal)?;
            let back = Pose::from_parts(
                Translation3::new(0.0, 0.0, -arm.pad()),
                nalgebra::UnitQuaternion::identity(),
            );
            let base = arm.base().translation.vector;
            from.push(arm.state().tool);
            let held: Vec<Waypoint> = grips
                .iter()
                .zip(tension)
                .map(|(w, t)| Waypoint {
                    time: w.time,
                    pose: shifted(&w.pose, t * offset),
                })
                .collect();
            // Leaning pivots on the pads, where the tape is held, so the strip's path
            // stays as planned.
            let lean = |g: &Pose| {
                let at = g.translation.vector;
                leaned(g, &at, &normal, &(base - at), LEAN)
            };
            let tool = |pose: Pose| pose * back;
            work.push(
                held.iter()
                    .map(|w| Waypoint {
                        time: w.time,
                        pose: tool(w.pose),
                    })
                    .collect::<Vec<_>>(),
            );
            work_leaning.push(
                held.iter()
                    .map(|w| Waypoint {
                        time: w.time,
                        pose: tool(lean(&w.pose)),
                    })
                    .collect::<Vec<_>>(),
            );
        }
        let full = Self::choose_path(cx, &from, [&work, &work_leaning], &normal)?;
        let mode = strategy.mode(&normal);
        for ((id, _), path) in ARMS.iter().zip(full) {
            let trajectory = CartesianTrajectory::new(path)
                .map_err(|e| Failure::new("trajectory", e.to_string()))?;
            cx.world
                .arm(*id)
                .and_then(|a| a.command(ArmCommand::Follow { trajectory, mode }))
                .map_err(fail::hal)?;
        }
        cx.log(&format!(
            "placing {:.0} mm with {strategy}: {} plan samples, {:.1} s, residuals length {:.2e} m, wrinkle {:.2e}",
            length * 1e3,
            plan.start_poses.len(),
            paths.duration().as_secs_f64(),
            plan.residuals.length,
            plan.residuals.wrinkle,
        ));
        Ok(Job {
            phase: Phase::Placing,
            normal,
            min_coverage,
        })
    }

    /// Both arms' approach-then-work paths: upright and turning the shorter way round,
    /// unless that is out of reach or keeps a joint closer than [`ROOM`] to its limit.
    /// Then the other way round, then both tools leaning towards their bases (`work[1]`),
    /// each way round: the first that keeps [`ROOM`], else the one that keeps most.
    fn choose_path(
        cx: &mut Ctx<'_, Robot>,
        from: &[Pose],
        work: [&[Vec<Waypoint>]; 2],
        normal: &Vec3,
    ) -> Result<Vec<Vec<Waypoint>>, Failure> {
        const WAYS: [(Turn, usize, &str); 4] = [
            (Turn::Shortest, 0, ""),
            (Turn::OtherWay, 0, "turning the other way round"),
            (
                Turn::Shortest,
                1,
                "with both tools leaning towards their arms' bases",
            ),
            (Turn::OtherWay, 1, "turning the other way round and leaning"),
        ];
        let mut best: Option<(Fitted, &str)> = None;
        let mut refused: Option<Failure> = None;
        // What kept the first way from being taken, for the log.
        let mut first = None;
        for (turn, lean, how) in WAYS {
            let fitted = Self::fit_approach(cx, from, work[lean], normal, turn);
            if first.is_none() {
                first = Some(match &fitted {
                    Ok(f) => format!("brings a joint {:.2} rad from its limit", f.room),
                    Err(e) => format!("is refused: {}", e.message),
                });
            }
            match fitted {
                Ok(f) => {
                    let enough = f.room >= ROOM;
                    if best.as_ref().is_none_or(|(b, _)| f.room > b.room) {
                        best = Some((f, how));
                    }
                    if enough {
                        break;
                    }
                }
                Err(e) if e.code == "unreachable" => {
                    refused.get_or_insert(e);
                }
                Err(e) => return Err(e),
            }
        }
        let Some((chosen, how)) = best else {
            return Err(refused.unwrap_or_else(|| Failure::new("unreachable", "no path")));
        };
        if let (false, Some(first)) = (how.is_empty(), first) {
            cx.log(&format!(
                "the held strip is placed {how} ({:.2} rad from the joint limits): the upright, \
                 shorter turn {first}",
                chosen.room,
            ));
        }
        Ok(chosen.paths)
    }

    /// Both arms' approach-then-work paths, turning as `turn` says, checked and retimed.
    fn fit_approach(
        cx: &mut Ctx<'_, Robot>,
        from: &[Pose],
        work: &[Vec<Waypoint>],
        normal: &Vec3,
        turn: Turn,
    ) -> Result<Fitted, Failure> {
        let full = approach_turning(from, work, normal, CLEARANCE, turn)?;
        let arms: Vec<(ArmId, &[Waypoint])> = ARMS
            .iter()
            .zip(&full)
            .map(|((id, _), p)| (*id, p.as_slice()))
            .collect();
        fit_with_room(cx, &arms, "placement path")
    }

    /// Both arms' progress: `Some(true)` when both are done, a failure if either stopped.
    fn both_done(cx: &mut Ctx<'_, Robot>) -> Result<bool, Failure> {
        let mut done = true;
        for (id, _) in ARMS {
            match cx.world.arm(id).map_err(fail::hal)?.state().motion {
                Motion::Done => {}
                Motion::Moving { .. } => done = false,
                Motion::Stopped(StopReason::Safety(why)) => {
                    return Err(Failure::new("safety", why));
                }
                Motion::Stopped(StopReason::Unreachable(why)) => {
                    return Err(Failure::new(
                        "unreachable",
                        format!("{} arm: {why}", arm_name(id)),
                    ));
                }
                other => {
                    return Err(Failure::new(
                        "stopped",
                        format!("the {} arm stopped placing: {other:?}", arm_name(id)),
                    ));
                }
            }
        }
        if !done && let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", why));
        }
        Ok(done)
    }

    fn report(&self, cx: &mut Ctx<'_, Robot>, r: &StripReport) -> Result<(), Failure> {
        cx.set(&self.ports.coverage, r.coverage)?;
        cx.set(&self.ports.wrinkles, r.wrinkles as i64)?;
        cx.set(&self.ports.wrinkle_mm, r.wrinkled * 1e3)?;
        cx.set(&self.ports.peak_force, r.peak_force)?;
        cx.set(&self.ports.removal_force, r.removal_force)?;
        Ok(())
    }

    fn hold_all(cx: &mut Ctx<'_, Robot>) {
        for (id, _) in ARMS {
            if let Err(e) = cx.world.arm(id).and_then(|a| a.command(ArmCommand::Hold)) {
                cx.log(&format!("the {} arm refused to hold: {e}", arm_name(id)));
            }
        }
    }

    fn step(&mut self, cx: &mut Ctx<'_, Robot>, job: Job) -> Result<Option<Job>, Failure> {
        match job.phase {
            Phase::Placing => {
                if !Self::both_done(cx)? {
                    return Ok(Some(job));
                }
                cx.world
                    .gripper()
                    .and_then(|g| g.open())
                    .map_err(fail::hal)?;
                cx.world
                    .hand()
                    .and_then(|h| h.set_angles([1000; hal::device::HAND_DOFS]))
                    .map_err(fail::hal)?;
                Ok(Some(Job {
                    phase: Phase::Releasing {
                        until: cx.now() + RELEASE,
                    },
                    ..job
                }))
            }
            Phase::Releasing { until } => {
                if cx.now() < until {
                    return Ok(Some(job));
                }
                for (id, _) in ARMS {
                    let arm = cx.world.arm(id).map_err(fail::hal)?;
                    let trajectory = retreat(&arm.state().tool, &job.normal, BACK_OFF)?;
                    arm.command(ArmCommand::Follow {
                        trajectory,
                        mode: ControlMode::Position,
                    })
                    .map_err(fail::hal)?;
                }
                Ok(Some(Job {
                    phase: Phase::BackingOff,
                    ..job
                }))
            }
            Phase::BackingOff => {
                if !Self::both_done(cx)? {
                    return Ok(Some(job));
                }
                let reports = cx
                    .world
                    .tape_inspector()
                    .and_then(|t| t.inspect())
                    .map_err(fail::hal)?;
                let Some(r) = reports.last() else {
                    return Err(Failure::new("coverage", "the inspection found no strip"));
                };
                self.report(cx, r)?;
                cx.log(&format!(
                    "coverage {:.1} %, {} wrinkles ({:.0} mm), peak force {:.1} N, removal force {:.1} N",
                    r.coverage * 100.0,
                    r.wrinkles,
                    r.wrinkled * 1e3,
                    r.peak_force,
                    r.removal_force
                ));
                if r.coverage < job.min_coverage {
                    return Err(Failure::new(
                        "coverage",
                        format!(
                            "coverage {:.1} % below the {:.0} % asked",
                            r.coverage * 100.0,
                            job.min_coverage * 100.0
                        ),
                    ));
                }
                Ok(None)
            }
        }
    }
}

impl Leaf<Robot> for BimanualPlace {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.job = None;
        self.job = Some(self.begin(cx)?);
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(job) = self.job.take() else {
            return Err(Failure::new("stopped", "no placement in progress"));
        };
        match self.step(cx, job) {
            Ok(Some(next)) => {
                self.job = Some(next);
                Ok(Status::Running)
            }
            Ok(None) => Ok(Status::Success),
            Err(f) => {
                Self::hold_all(cx);
                Err(f)
            }
        }
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.job.take().is_some() {
            Self::hold_all(cx);
        }
    }
}

/// The BimanualPlace manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Places the strip held between the hand (start end) and the gripper (end end) on \
         the skin: plans it with Algorithm 1 on a fresh scan at `at` along `dir`, times \
         both grippers' paths, checks both arms can follow them, executes them with \
         `strategy`, lets go, backs off and reports the strip's coverage, wrinkles, peak \
         force and removal-force estimate. Strategies (the paper's Table II): \"baseline\" \
         (press `baseline_force` along the skin normal at `at`), \"position\", \
         \"impedance\", \"impedance_residual\" (paths moved `residual_mm` along the tension \
         direction, keeping the tape taut). Fails with `coverage` when the strip is \
         placed but covers less than `min_coverage`.",
    )
    .failure("plan", "Algorithm 1 failed on the scan")
    .failure(
        "coverage",
        "placed, but covering less than `min_coverage` (the metrics are written first)",
    )
    .failures([
        fail::SAFETY,
        fail::UNREACHABLE,
        fail::STOPPED,
        fail::TRAJECTORY,
        fail::HAL,
    ])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register BimanualPlace.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        let ports = Ports::bind(p)?;
        force_below_limit(&ports.baseline_force, Some(&ports.force_limit))?;
        Ok(BimanualPlace { ports, job: None })
    })
}

#[cfg(test)]
mod tests {
    use crate::fake::{Fake, one_node, tree};
    use bt_core::Status;
    use hal::types::primitives::cylinder;

    const PLACE: &str = r#"Action("BimanualPlace", { "at": [0.0, 0.0, 0.05], "dir": [0.0, 1.0, 0.0], "length_mm": 100 })"#;

    #[test]
    fn without_a_gripper_to_let_go_nothing_moves() {
        let (fake, mut robot) = Fake::robot();
        fake.set_skin(cylinder(0.05, 0.3, 128, 30, false));
        let mut t = tree(&one_node(PLACE));
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "hal");
        assert!(f.reason.message.contains("gripper"), "{}", f.reason.message);
        assert!(fake.commands().is_empty(), "no arm was commanded");
    }

    #[test]
    fn a_safety_fault_refuses_the_placement_before_scanning() {
        let (fake, mut robot) = Fake::robot();
        fake.set_fault(Some("contact force 20 N above the 15 N limit"));
        let mut t = tree(&one_node(PLACE));
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "safety");
        assert!(fake.commands().is_empty());
    }

    #[test]
    fn a_bad_literal_is_a_load_error() {
        let bad = PLACE.replace(
            r#""length_mm": 100"#,
            r#""length_mm": 100, "residual_mm": -1.0"#,
        );
        let text = format!("TreeFile(main: \"t\", trees: {{ \"t\": Tree(root: {bad}) }})");
        let e = match bt_core::load_str(&crate::fake::registry(), "t.ron", &text) {
            Err(e) => e,
            Ok(_) => panic!("loads"),
        };
        assert!(
            e.report.diagnostics[0].message.contains("residual_mm"),
            "{:?}",
            e.report.diagnostics
        );
        let old = PLACE.replace(r#""length_mm": 100"#, r#""length": 0.1"#);
        let text = format!("TreeFile(main: \"t\", trees: {{ \"t\": Tree(root: {old}) }})");
        let e = match bt_core::load_str(&crate::fake::registry(), "t.ron", &text) {
            Err(e) => e,
            Ok(_) => panic!("loads with the old name"),
        };
        assert_eq!(
            e.report.diagnostics[0].help.as_deref(),
            Some("`length` is now `length_mm` (millimetres: 0.1 m is 100 mm)"),
            "{:?}",
            e.report.diagnostics
        );
    }
}
