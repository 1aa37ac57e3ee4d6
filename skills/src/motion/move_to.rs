//! MoveTo: move an arm's tool in a straight line to a point, or until it touches something.
//!
//! The node commands the whole motion once, in `on_start`, and then only polls the arm's
//! progress: the control loop runs in the backend, never in the tree.

use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, StopReason, Vec3};
use nalgebra::{Translation3, UnitQuaternion};

use crate::Robot;
use crate::checks::{
    ARMS, FORCE, FORCE_LIMIT, MM_PER_M, arm_id, arm_name, force_below_limit, metres, point,
};
use crate::fail;
use crate::motion::reach::fit;

/// Node type name in tree files.
pub const NAME: &str = "MoveTo";

/// Default tool speed along the line, mm/s: slow enough to be harmless near a patient.
pub const DEFAULT_SPEED_MM_S: f64 = 50.0;
/// Fastest speed a tree may ask for, mm/s (Franka allows 1.7 m/s; nothing near skin needs
/// more than this).
pub const MAX_SPEED_MM_S: f64 = 500.0;
/// Orientation changes are paced at this angular speed, rad/s, so that a move that
/// mostly turns the tool does not become a 0.1 s spin.
pub const ANGULAR_SPEED: f64 = 0.5;
/// Shortest trajectory, s: even a tiny correction gets a smooth start and stop.
pub const MIN_DURATION: Duration = Duration::from_millis(100);
/// Waypoint spacing of the trajectory (ten control periods of the 1 kHz loop).
pub const SAMPLE: Duration = Duration::from_millis(10);
/// Impedance mode stiffness: 500 N/m translational (x, y, z), 50 N·m/rad rotational.
/// Soft enough that a 5 mm error against skin costs 2.5 N, stiff enough to track a
/// 5 cm/s line within a few millimetres.
pub const IMPEDANCE_STIFFNESS: [f64; 6] = [500.0, 500.0, 500.0, 50.0, 50.0, 50.0];

/// Impedance mode damping: critical damping D = 2·√(K·m) for a unit apparent mass
/// (1 kg, 1 kg·m²), i.e. ≈ 44.7 N·s/m translational and ≈ 14.1 N·m·s/rad rotational.
pub fn impedance_damping() -> [f64; 6] {
    IMPEDANCE_STIFFNESS.map(|k| 2.0 * k.sqrt())
}

/// The impedance control mode MoveTo uses for `mode: "impedance"`.
pub fn impedance_mode() -> ControlMode {
    ControlMode::Impedance {
        stiffness: IMPEDANCE_STIFFNESS,
        damping: impedance_damping(),
        residual: None,
    }
}

/// How the arm tracks the line.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Position,
    Impedance,
}

/// The modes a tree names, as [`mode`] reads them.
const MODES: [&str; 2] = ["position", "impedance"];

fn mode(s: &Arc<str>) -> Result<Mode, String> {
    match &**s {
        "position" => Ok(Mode::Position),
        "impedance" => Ok(Mode::Impedance),
        other => Err(format!(
            "unknown mode {other:?}: use \"position\" or \"impedance\""
        )),
    }
}

/// The tool speeds a tree may ask for, mm/s: in (0, [`MAX_SPEED_MM_S`]].
const SPEED: Range = Range::new(0.0, MAX_SPEED_MM_S)
    .excluding_min()
    .named("a speed");

bt_core::leaf_ports! {
    /// MoveTo's ports.
    struct Ports {
        /// Which arm.
        arm: in Arc<str> = "hand", choices(ARMS), check(arm_id -> ArmId);
        /// Target tool position [x, y, z], world frame.
        position: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Target orientation [roll, pitch, yaw]; the default points the tool down.
        rpy_deg: in Arc<[f64]> = [180.0, 0.0, 0.0], unit("°"), check(point -> Vec3),
            renamed_from("rpy", "rad", 180.0 / PI);
        /// Tool speed.
        speed_mm_s: in f64 = DEFAULT_SPEED_MM_S, unit("mm/s"), range(SPEED),
            renamed_from("speed", "m/s", MM_PER_M);
        /// How the arm tracks the line: position is stiff, impedance compliant.
        mode: in Arc<str> = "position", choices(MODES), check(mode -> Mode);
        /// Contact force that ends a guarded move (unset: a plain move).
        until_force: in f64, optional, unit("N"), range(FORCE);
        /// Envelope force limit for this move (the envelope returns to its base limit when
        /// the node ends); capped by the body region and the operator's ceiling.
        force_limit: in f64, optional, unit("N"), range(FORCE_LIMIT);
        /// Tool position [x, y, z] when the move ended.
        reached: out Arc<[f64]>, unit("m");
    }
}

/// Everything a move needs, read and checked from the ports.
#[derive(Clone, Copy, Debug)]
struct Goal {
    arm: ArmId,
    target: Pose,
    speed: f64,
    mode: Mode,
    until_force: Option<f64>,
    force_limit: Option<f64>,
}

struct MoveTo {
    ports: Ports,
    /// The move in progress: set when commanded, cleared when it ends or is halted.
    active: Option<Goal>,
}

impl MoveTo {
    fn goal(&self, cx: &Ctx<'_, Robot>) -> Result<Goal, Failure> {
        let p = &self.ports;
        let position = p.position(cx)?;
        let rpy = p.rpy_deg(cx)?.map(f64::to_radians);
        let rotation = UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z);
        Ok(Goal {
            arm: p.arm(cx)?,
            target: Pose::from_parts(Translation3::from(position), rotation),
            speed: metres(p.speed_mm_s(cx)?),
            mode: p.mode(cx)?,
            until_force: p.until_force(cx)?,
            force_limit: p.force_limit(cx)?,
        })
    }

    /// The command that carries out `goal` from the tool pose `from`.
    fn command(goal: &Goal, from: &Pose) -> Result<ArmCommand, Failure> {
        let line = goal.target.translation.vector - from.translation.vector;
        let distance = line.norm();
        if let Some(threshold) = goal.until_force {
            // A guarded move keeps the tool's orientation: it is a probe along a line.
            let direction = line.try_normalize(1e-6).ok_or_else(|| {
                Failure::port(
                    "position",
                    "the target is where the tool already is, so a guarded move has no direction",
                )
            })?;
            return Ok(ArmCommand::GuardedMove {
                direction,
                speed: goal.speed,
                force_threshold: threshold,
                max_distance: distance,
            });
        }
        let angle = from.rotation.angle_to(&goal.target.rotation);
        let seconds = (distance / goal.speed).max(angle / ANGULAR_SPEED);
        // A whole number of samples, so that the waypoints fall every SAMPLE exactly.
        let samples = (seconds / SAMPLE.as_secs_f64()).ceil().max(1.0) as u32;
        let duration = (SAMPLE * samples).max(MIN_DURATION);
        let trajectory = CartesianTrajectory::straight(*from, goal.target, duration, SAMPLE)
            .map_err(|e| Failure::new("trajectory", e.to_string()))?;
        let mode = match goal.mode {
            Mode::Position => ControlMode::Position,
            Mode::Impedance => impedance_mode(),
        };
        Ok(ArmCommand::Follow { trajectory, mode })
    }
}

impl Leaf<Robot> for MoveTo {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.active = None;
        let goal = self.goal(cx)?;
        // Checked before anything is commanded: a motion started under a fault would be
        // stopped at once, and the reason would be less clear than this one.
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new(
                "safety",
                format!("safety fault active, motion refused: {why}"),
            ));
        }
        if let Some(asked) = goal.force_limit {
            let limit = cx.world.set_force_limit(asked).map_err(fail::hal)?;
            if limit < asked {
                cx.log(&format!(
                    "force limit {limit:.1} N (asked {asked:.1} N, capped by the body region)"
                ));
            } else {
                cx.log(&format!("force limit {limit:.1} N"));
            }
        }
        let arm = cx.world.arm(goal.arm).map_err(fail::hal)?;
        let state = arm.state();
        let mut command = Self::command(&goal, &state.tool)?;
        if let ArmCommand::Follow { trajectory, .. } = &mut command {
            let path = fit(cx, &[(goal.arm, trajectory.waypoints())], "trajectory")?
                .pop()
                .unwrap_or_default();
            *trajectory = CartesianTrajectory::new(path)
                .map_err(|e| Failure::new("trajectory", e.to_string()))?;
        }
        let arm = cx.world.arm(goal.arm).map_err(fail::hal)?;
        arm.command(command).map_err(fail::hal)?;
        self.active = Some(goal);
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(goal) = self.active else {
            return Err(Failure::new("stopped", "no move in progress"));
        };
        let state = cx.world.arm(goal.arm).map_err(fail::hal)?.state();
        let ended = match state.motion {
            Motion::Moving { .. } => match cx.world.safety_fault() {
                // The envelope stops every arm in the step it trips; a backend that still
                // reports motion must not let the tree believe the move goes on.
                Some(why) => Err(Failure::new("safety", why)),
                None => return Ok(Status::Running),
            },
            Motion::Done => {
                let p = state.tool.translation.vector;
                cx.set(&self.ports.reached, Arc::from([p.x, p.y, p.z].as_slice()))?;
                Ok(Status::Success)
            }
            Motion::NoContact => Err(Failure::new(
                "no_contact",
                format!(
                    "reached the target without a contact force of {:.1} N",
                    goal.until_force.unwrap_or_default()
                ),
            )),
            Motion::Stopped(StopReason::Safety(why)) => Err(Failure::new("safety", why)),
            Motion::Stopped(StopReason::Unreachable(why)) => Err(Failure::new("unreachable", why)),
            Motion::Stopped(StopReason::Commanded) => Err(Failure::new(
                "stopped",
                format!("the {} arm was commanded to stop", arm_name(goal.arm)),
            )),
            Motion::Idle => Err(Failure::new(
                "stopped",
                format!(
                    "the {} arm went idle before the move ended: another command replaced it",
                    arm_name(goal.arm)
                ),
            )),
        };
        self.active = None;
        ended
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        let Some(goal) = self.active.take() else {
            return;
        };
        // Hold, not Stop: the arm keeps the pose where the halt found it, and the next
        // node starts from a still arm instead of one reporting a stopped motion.
        let held = cx
            .world
            .arm(goal.arm)
            .and_then(|arm| arm.command(ArmCommand::Hold));
        if let Err(e) = held {
            cx.log(&format!(
                "halted, but the {} arm refused to hold: {e}",
                arm_name(goal.arm)
            ));
        }
    }
}

/// The MoveTo manifest: ports, defaults and docs as `redress nodes` shows them.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Moves an arm's tool in a straight line to `position` (world frame, m) with \
         orientation `rpy_deg`, taking distance / speed (at least 0.1 s, and at least 2 s per \
         rad of turn). With `until_force` it is a guarded move along the same line that \
         keeps the tool's orientation and succeeds on contact. Position mode tracks \
         stiffly; impedance mode uses K = 500 N/m and 50 N·m/rad, critically damped for a \
         unit mass (D = 2·√K: 44.7 N·s/m, 14.1 N·m·s/rad). Fails with the reason when the safety envelope stops the arm \
         (`safety`), the target is out of reach (`unreachable`), no contact is felt \
         (`no_contact`) or the motion is stopped (`stopped`). A halt holds the arm where \
         it is.",
    )
    .failure("no_contact", "a guarded move reached the target without feeling `until_force`")
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::TRAJECTORY, fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register MoveTo.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        let ports = Ports::bind(p)?;
        force_below_limit(&ports.until_force, Some(&ports.force_limit))?;
        Ok(MoveTo {
            ports,
            active: None,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fake::{Fake, one_node, tree};
    use bt_core::TransitionLog;
    use hal::Vec3;

    const TARGET: &str = r#""position": [0.5, 0.1, 0.3]"#;

    fn move_to(ports: &str) -> String {
        one_node(&format!(
            "Action(\"MoveTo\", {{ {ports}, \"reached\": \"{{reached}}\" }})"
        ))
    }

    #[test]
    fn a_plain_move_follows_a_straight_line_and_reports_where_it_ended() {
        let (fake, mut robot) = Fake::robot();
        let start = fake.tool();
        let mut t = tree(&move_to(TARGET));
        fake.script(&[Motion::Moving { progress: 0.5 }, Motion::Done]);
        assert_eq!(t.tick(&mut *robot), Status::Running);
        let (id, cmd) = fake.last_command().expect("a command");
        assert_eq!(id, ArmId::Hand);
        let ArmCommand::Follow { trajectory, mode } = cmd else {
            panic!("{cmd:?}")
        };
        assert_eq!(mode, ControlMode::Position);
        let w = trajectory.waypoints();
        let end = w.last().expect("waypoints").pose;
        assert!((end.translation.vector - Vec3::new(0.5, 0.1, 0.3)).norm() < 1e-12);
        assert!(
            end.rotation
                .angle_to(&UnitQuaternion::from_euler_angles(PI, 0.0, 0.0))
                < 1e-12,
            "the default points the tool down"
        );
        assert!((w[0].pose.translation.vector - start.translation.vector).norm() < 1e-12);
        let distance = (Vec3::new(0.5, 0.1, 0.3) - start.translation.vector).norm();
        let expected = (distance / metres(DEFAULT_SPEED_MM_S)).max(MIN_DURATION.as_secs_f64());
        let duration = trajectory.duration().as_secs_f64();
        assert!(
            duration >= expected && duration < expected + 0.01,
            "{duration}"
        );
        for pair in w.windows(2) {
            let dt = (pair[1].time - pair[0].time).as_secs_f64();
            assert!((dt - 0.01).abs() < 1e-6, "sampled every 10 ms: {dt}");
        }
        robot.control_step().unwrap();
        assert_eq!(t.tick(&mut *robot), Status::Running);
        robot.control_step().unwrap();
        assert_eq!(t.tick(&mut *robot), Status::Success);
        let reached: Vec<f64> = t.blackboard().get("reached").unwrap();
        assert_eq!(reached, vec![0.5, 0.1, 0.3]);
    }

    #[test]
    fn impedance_mode_uses_the_documented_gains_and_speed_sets_the_duration() {
        let (fake, mut robot) = Fake::robot();
        let text = move_to(
            r#""position": [0.2, 0.0, 0.5], "mode": "impedance", "speed_mm_s": 100, "arm": "gripper""#,
        );
        let mut t = tree(&text);
        assert_eq!(t.tick(&mut *robot), Status::Running);
        let (id, cmd) = fake.last_command().unwrap();
        assert_eq!(id, ArmId::Gripper);
        let ArmCommand::Follow { trajectory, mode } = cmd else {
            panic!()
        };
        let ControlMode::Impedance {
            stiffness, damping, ..
        } = mode
        else {
            panic!("{mode:?}")
        };
        assert_eq!(stiffness, [500.0, 500.0, 500.0, 50.0, 50.0, 50.0]);
        assert!((damping[0] - 2.0 * 500f64.sqrt()).abs() < 1e-12);
        assert!((damping[5] - 2.0 * 50f64.sqrt()).abs() < 1e-12);
        let d = (Vec3::new(0.2, 0.0, 0.5) - fake.tool().translation.vector).norm();
        let duration = trajectory.duration().as_secs_f64();
        assert!((duration - d / 0.1).abs() < 0.01, "{duration}");
    }

    #[test]
    fn a_guarded_move_probes_along_the_line_and_fails_without_contact() {
        let (fake, mut robot) = Fake::robot();
        let start = fake.tool().translation.vector;
        let target = start - Vec3::new(0.0, 0.0, 0.1);
        let text = move_to(&format!(
            r#""position": [{}, {}, {}], "until_force": 2.0, "speed_mm_s": 20.0"#,
            target.x, target.y, target.z
        ));
        let mut t = tree(&text);
        assert_eq!(t.tick(&mut *robot), Status::Running);
        let (_, cmd) = fake.last_command().unwrap();
        let ArmCommand::GuardedMove {
            direction,
            speed,
            force_threshold,
            max_distance,
        } = cmd
        else {
            panic!("{cmd:?}")
        };
        assert!((direction - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-9);
        assert_eq!((speed, force_threshold), (0.02, 2.0));
        assert!((max_distance - 0.1).abs() < 1e-9);
        fake.script(&[Motion::NoContact]);
        robot.control_step().unwrap();
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "no_contact");
        assert!(f.reason.message.contains("2.0 N"), "{}", f.reason);
    }

    #[test]
    fn a_guarded_move_that_touches_succeeds_where_it_touched() {
        let (fake, mut robot) = Fake::robot();
        let start = fake.tool().translation.vector;
        let text = move_to(&format!(
            r#""position": [{}, {}, {}], "until_force": 2.0"#,
            start.x,
            start.y,
            start.z - 0.1
        ));
        let mut t = tree(&text);
        assert_eq!(t.tick(&mut *robot), Status::Running);
        fake.script(&[Motion::Done]);
        robot.control_step().unwrap();
        assert_eq!(t.tick(&mut *robot), Status::Success);
        let reached: Vec<f64> = t.blackboard().get("reached").unwrap();
        assert!((reached[2] - (start.z - 0.05)).abs() < 1e-9, "{reached:?}");
    }

    #[test]
    fn a_safety_stop_fails_with_the_envelopes_reason() {
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(&move_to(TARGET));
        assert_eq!(t.tick(&mut *robot), Status::Running);
        let why = "contact force 15.3 N above the 15.0 N limit";
        fake.script(&[Motion::Stopped(StopReason::Safety(why.into()))]);
        robot.control_step().unwrap();
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!((&*f.reason.code, &*f.reason.message), ("safety", why));
        assert_eq!(f.path, "m/MoveTo");
    }

    #[test]
    fn an_active_fault_refuses_the_move_before_commanding_anything() {
        let (fake, mut robot) = Fake::robot();
        fake.set_fault(Some("force data 6.0 ms old"));
        let mut t = tree(&move_to(TARGET));
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "safety");
        assert!(f.reason.message.contains("6.0 ms old"), "{}", f.reason);
        assert!(fake.last_command().is_none());
    }

    #[test]
    fn unreachable_and_stopped_motions_fail_with_their_codes() {
        for (motion, code) in [
            (
                Motion::Stopped(StopReason::Unreachable("joint 4 at its limit".into())),
                "unreachable",
            ),
            (Motion::Stopped(StopReason::Commanded), "stopped"),
            (Motion::Idle, "stopped"),
        ] {
            let (fake, mut robot) = Fake::robot();
            let mut t = tree(&move_to(TARGET));
            assert_eq!(t.tick(&mut *robot), Status::Running);
            fake.script(std::slice::from_ref(&motion));
            robot.control_step().unwrap();
            assert_eq!(t.tick(&mut *robot), Status::Failure, "{motion:?}");
            assert_eq!(t.failure().unwrap().reason.code, code, "{motion:?}");
        }
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(&move_to(TARGET));
        t.tick(&mut *robot);
        fake.script(&[Motion::Stopped(StopReason::Unreachable(
            "joint 4 at its limit".into(),
        ))]);
        robot.control_step().unwrap();
        t.tick(&mut *robot);
        assert!(
            t.failure()
                .unwrap()
                .reason
                .message
                .contains("joint 4 at its limit")
        );
    }

    #[test]
    fn halting_a_move_holds_the_arm_where_it_is() {
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(&move_to(TARGET));
        assert_eq!(t.tick(&mut *robot), Status::Running);
        t.halt(&mut *robot);
        assert_eq!(fake.last_command(), Some((ArmId::Hand, ArmCommand::Hold)));
        assert_eq!(fake.commands().len(), 2, "one Follow, one Hold");
        t.halt(&mut *robot);
        assert_eq!(fake.commands().len(), 2, "an idle node commands nothing");
    }

    #[test]
    fn a_force_limit_is_set_before_moving_and_logged_with_its_capped_value() {
        let (fake, mut robot) = Fake::robot();
        fake.set_region_max(12.0);
        let mut t = tree(&move_to(&format!(r#"{TARGET}, "force_limit": 15.0"#)));
        let log = TransitionLog::new();
        t.add_observer(Box::new(log.clone()));
        assert_eq!(t.tick(&mut *robot), Status::Running);
        assert_eq!(fake.force_limit(), Some(12.0));
        let logs = log.logs();
        assert!(
            logs.iter()
                .any(|(_, _, m)| m.contains("force limit 12.0 N (asked 15.0 N")),
            "{logs:?}"
        );
    }

    #[test]
    fn hal_errors_fail_with_code_hal() {
        let (fake, mut robot) = Fake::robot();
        fake.set_missing_gripper();
        let mut t = tree(&move_to(r#""position": [0.5, 0.1, 0.3], "arm": "gripper""#));
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "hal");
        assert!(f.reason.message.contains("gripper"), "{}", f.reason);
    }

    #[test]
    fn bad_literal_ports_are_load_errors_naming_the_port() {
        for (ports, needle) in [
            (
                r#""position": [0.5, 0.1, 0.3], "arm": "elbow""#,
                r#"port `arm` of `MoveTo`: unknown arm "elbow": use "hand" or "gripper""#,
            ),
            (
                r#""position": [0.5, 0.1]"#,
                "port 'position': needs exactly 3 numbers, got 2",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "rpy_deg": [0.0]"#,
                "port 'rpy_deg'",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "speed_mm_s": 900"#,
                "port `speed_mm_s` of `MoveTo`: must be a speed in (0, 500] mm/s, got 900",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "speed_mm_s": 0"#,
                "port `speed_mm_s`",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "rpy": [3.14159, 0.0, 0.0]"#,
                "`rpy` is now `rpy_deg` (degrees: [3.14159, 0, 0] rad is [179.999848, 0, 0] °)",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "speed": 0.02"#,
                "`speed` is now `speed_mm_s` (millimetres per second: 0.02 m/s is 20 mm/s)",
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "mode": "stiff""#,
                r#"port `mode` of `MoveTo`: unknown mode "stiff": use "position" or "impedance""#,
            ),
            (
                r#""position": [0.5, 0.1, 0.3], "until_force": -1.0"#,
                "port `until_force` of `MoveTo`: must be a force in (0, 220] N, got -1",
            ),
        ] {
            let text = move_to(ports);
            let err = match bt_core::load_str(&crate::fake::registry(), "t.ron", &text) {
                Ok(_) => panic!("{ports} loaded"),
                Err(e) => e.report.render(),
            };
            assert!(err.contains(needle), "{ports}: {err}");
        }
    }

    #[test]
    fn bad_values_from_the_blackboard_are_failures_naming_the_port() {
        let text = r#"TreeFile(main: "m", trees: { "m": Tree(
            blackboard: { "p": [0.5, 0.1], "arm": "elbow" },
            root: Sequence([
                Action("MoveTo", { "position": "{p}" }),
            ])) })"#;
        let (fake, mut robot) = Fake::robot();
        let mut t = tree(text);
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "port");
        assert!(
            f.reason.message.contains("port 'position'") && f.reason.message.contains("got 2"),
            "{}",
            f.reason
        );
        assert!(fake.last_command().is_none());
        // Written while the tree runs: an initial value of the file would be refused when
        // the tree is loaded.
        let text = r#"TreeFile(main: "m", trees: { "m": Tree(root: Sequence([
            Action("SetBlackboard", { "key": "{arm}", "value": "elbow" }),
            Action("MoveTo", { "position": [0.5, 0.1, 0.3], "arm": "{arm}" }),
        ])) })"#;
        let mut t = tree(text);
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        let f = t.failure().unwrap();
        assert_eq!(f.reason.code, "port");
        assert!(f.reason.message.contains("port 'arm'"), "{}", f.reason);
        assert_eq!(
            f.reason.message,
            r#"port 'arm': unknown arm "elbow": use "hand" or "gripper""#
        );
    }
}
