//! Simulated Panda arm: Cartesian tracking with an overdamped tool model, joints kept
//! consistent by a damped-least-squares step per control period, limits enforced.
//!
//! Tool translation, per world axis, is overdamped: D·ẋ = K·(x_d − x) + F_ext, integrated
//! implicitly (stable for any K) with |ẋ| ≤ 1.7 m/s and orientation slewing at ≤ 2.5 rad/s
//! (Franka's Cartesian limits). Position control: K = 20 kN/m, D = 200 N·s/m (a 10 ms
//! time constant; skin forces of 10 N move it 0.5 mm). Impedance control: the commanded
//! K and D. After the Cartesian update one damped-least-squares step
//! Δq = Jᵀ(JJᵀ + λ²I)⁻¹·e (λ = 0.01) moves the joints, Δq is clamped by the joint
//! velocity limits and q by the position limits, and the tool pose is recomputed from q:
//! the tool is only ever where the joints can put it. If that leaves it more than 0.1 mm
//! short of the Cartesian step for 100 steps in a row, the motion stops as unreachable.

use std::time::Duration;

use hal::kinematics::{Chain, pose_error};
use hal::{
    Arm, ArmCommand, ArmState, CartesianTrajectory, ControlMode, HalError, Health, JointState,
    JointVector, Motion, Pose, Stamped, StopReason, Vec3,
};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion};

use crate::contact::Contact;

const POSITION_K: f64 = 20_000.0;
const POSITION_D: f64 = 200.0;
/// Damping of a safety stop: no stiffness, so the skin pushes the tool out
/// (time constant D/k ≈ 30 ms against the default tissue).
const YIELD_D: f64 = 20.0;
const MAX_SPEED: f64 = hal::panda_limits::MAX_SPEED;
const MAX_ANGULAR: f64 = hal::panda_limits::MAX_ANGULAR;
const DLS_LAMBDA: f64 = 0.01;
/// Distance from a joint limit where limit avoidance starts, rad.
const LIMIT_MARGIN: f64 = 0.2;
/// Extra weight of a joint's motion towards its limit, at the limit.
const LIMIT_WEIGHT: f64 = 1000.0;
const SHORTFALL: f64 = 1e-4;
const STUCK_STEPS: u32 = 100;
/// A trajectory is Done when its time is over and the tool is this close to its end.
const ARRIVED: f64 = 0.001;

#[derive(Clone, Debug)]
enum Active {
    Hold {
        target: Pose,
        mode: ControlMode,
    },
    Follow {
        trajectory: CartesianTrajectory,
        mode: ControlMode,
        start: Duration,
    },
    Guarded {
        start_pose: Pose,
        direction: Vec3,
        speed: f64,
        threshold: f64,
        max_distance: f64,
        start: Duration,
    },
    Yield,
}

/// One simulated arm.
pub struct SimArm {
    chain: Chain,
    base: Pose,
    q: JointVector,
    dq: JointVector,
    tool: Pose,
    tool_velocity: Vec3,
    active: Active,
    motion: Motion,
    /// Force of the skin on the tool at the last step, world frame.
    pub(crate) contact_force: Vec3,
    /// The skin contact found at the last step, integrated implicitly in the next.
    pub(crate) contact: Option<Contact>,
    /// Pull of a held tape on the tool at the last step, world frame.
    pub(crate) tape_force: Vec3,
    /// The tape span's stiffness against the tool, integrated implicitly like the skin's.
    pub(crate) tape_stiffness: Matrix3<f64>,
    /// A tape edge's peel front against the nail, as damping (see tape/edge.rs).
    pub(crate) peel_damping: Matrix3<f64>,
    /// Tool point to the surface of the pad that holds a tape, along tool z, m.
    pub(crate) pad: f64,
    /// An injected fault that has stopped the arm (`Scenario::faults`): it holds where it
    /// stopped and refuses commands, with this reason.
    pub(crate) down: Option<String>,
    /// An injected fault under which no target has a joint solution.
    pub(crate) ik_locked: bool,
    stuck: u32,
    now: Duration,
}

impl SimArm {
    /// An arm at `base` with tool offset `tool` (from the flange), at joint configuration `q`.
    pub fn new(chain: Chain, base: Pose, q: JointVector) -> Self {
        let tool = base * chain.fk(&q);
        SimArm {
            chain,
            base,
            q,
            dq: JointVector::zeros(),
            tool,
            tool_velocity: Vec3::zeros(),
            active: Active::Hold {
                target: tool,
                mode: ControlMode::Position,
            },
            motion: Motion::Idle,
            contact_force: Vec3::zeros(),
            contact: None,
            tape_force: Vec3::zeros(),
            tape_stiffness: Matrix3::zeros(),
            peel_damping: Matrix3::zeros(),
            pad: 0.0,
            down: None,
            ik_locked: false,
            stuck: 0,
            now: Duration::ZERO,
        }
    }

    /// The peel front's force on the tool at its current velocity, N.
    pub(crate) fn peel_force(&self) -> Vec3 {
        -(self.peel_damping * self.tool_velocity)
    }

    /// Tool pose, world frame.
    pub fn tool(&self) -> Pose {
        self.tool
    }

    /// Joint positions.
    pub fn joints(&self) -> JointVector {
        self.q
    }

    fn gains(mode: &ControlMode) -> ([f64; 3], [f64; 3], Vec3) {
        match mode {
            ControlMode::Position => ([POSITION_K; 3], [POSITION_D; 3], Vec3::zeros()),
            ControlMode::Impedance {
                stiffness,
                damping,
                residual,
            } => (
                [stiffness[0], stiffness[1], stiffness[2]],
                [
                    damping[0].max(1.0),
                    damping[1].max(1.0),
                    damping[2].max(1.0),
                ],
                residual.unwrap_or_else(Vec3::zeros),
            ),
        }
    }

    /// Advance by `dt` at time `now` (end of the step).
    /// Stop the arm for good, with `why` (an injected fault): it holds where it is.
    pub(crate) fn break_down(&mut self, why: String) {
        if self.down.is_none() {
            self.active = Active::Hold {
                target: self.tool,
                mode: ControlMode::Position,
            };
            self.motion = Motion::Stopped(StopReason::Safety(why.clone()));
            self.down = Some(why);
        }
    }

    /// The link to a stopped arm is back (the end of an injected `ArmCommLoss`): it
    /// reports healthy and takes commands again, holding where it stopped until then.
    pub(crate) fn link_back(&mut self) {
        self.down = None;
    }

    /// One control step at `now`: the command's target, the tool's move towards it, and
    /// the joints following the tool.
    pub(crate) fn step(&mut self, now: Duration, dt: f64) {
        self.now = now;
        let (target, k, d) = self.command_target(now);
        let x = self.tool.translation.vector;
        let next = self.translation_step(&target, k, d, dt);
        // Orientation: slew towards the target.
        let rot = match &self.active {
            Active::Yield => self.tool.rotation,
            _ => slew(&self.tool.rotation, &target.rotation, MAX_ANGULAR * dt),
        };
        let wanted = Pose::from_parts(next.into(), rot);
        self.track(&wanted, dt);
        self.tool_velocity = (self.tool.translation.vector - x) / dt;
        self.watch_shortfall(&wanted);
    }

    /// What the command wants now and how stiffly (target, stiffness and damping per
    /// axis); sets the motion's progress, and a command that has finished becomes a hold.
    fn command_target(&mut self, now: Duration) -> (Pose, [f64; 3], [f64; 3]) {
        let along = |p: &Pose, d: &Vec3| (p.translation.vector).dot(d);
        let (target, k, d, finished) = match &self.active {
            Active::Hold { target, mode } => {
                let (k, d, r) = Self::gains(mode);
                (offset(target, &r), k, d, None)
            }
            Active::Follow {
                trajectory,
                mode,
                start,
            } => {
                let t = now.saturating_sub(*start);
                let target = trajectory.sample(t);
                let (k, d, r) = Self::gains(mode);
                let over = t >= trajectory.duration();
                // Under impedance the tool may rest short of a target inside the skin: it is
                // done when it has arrived or come to rest after the trajectory's time.
                let near =
                    (self.tool.translation.vector - target.translation.vector).norm() < ARRIVED;
                let done = over && (near || self.tool_velocity.norm() < ARRIVED);
                let progress =
                    (t.as_secs_f64() / trajectory.duration().as_secs_f64().max(1e-9)).min(1.0);
                self.motion = Motion::Moving { progress };
                (
                    offset(&target, &r),
                    k,
                    d,
                    done.then_some((Motion::Done, target, *mode)),
                )
            }
            Active::Guarded {
                start_pose,
                direction,
                speed,
                threshold,
                max_distance,
                start,
            } => {
                let s = (speed * now.saturating_sub(*start).as_secs_f64()).min(*max_distance);
                let mut target = *start_pose;
                target.translation.vector += direction * s;
                let travelled = along(&self.tool, direction) - along(start_pose, direction);
                self.motion = Motion::Moving {
                    progress: (travelled / max_distance).clamp(0.0, 1.0),
                };
                let pushing = -(self.contact_force + self.tape_force).dot(direction);
                let end = if pushing >= *threshold {
                    Some((Motion::Done, self.tool, ControlMode::Position))
                } else if travelled >= max_distance - 1e-4 {
                    Some((Motion::NoContact, self.tool, ControlMode::Position))
                } else {
                    None
                };
                (target, [POSITION_K; 3], [POSITION_D; 3], end)
            }
            Active::Yield => (self.tool, [0.0; 3], [YIELD_D; 3], None),
        };
        if let Some((motion, hold, mode)) = finished {
            self.motion = motion;
            self.active = Active::Hold { target: hold, mode };
        }
        (target, k, d)
    }

    /// The tool's next position towards `target` with stiffness `k` and damping `d`,
    /// against the skin's contact and a held tape's pull, at most [`MAX_SPEED`] fast.
    fn translation_step(&self, target: &Pose, k: [f64; 3], d: [f64; 3], dt: f64) -> Vec3 {
        // Translation: implicit overdamped step,
        // (D + C + dt·(K + K_t))·Δx = dt·(K·(x_d − x) + F_s + F_t), with the skin's damping
        // C and elastic force F_s from the last contact, and a held tape's pull F_t and
        // stiffness K_t.
        let x = self.tool.translation.vector;
        let kd = Matrix3::from_diagonal(&Vec3::from(k));
        let (c, fs) = match &self.contact {
            Some(ct) => (ct.damping(), ct.spring),
            None => (Matrix3::zeros(), Vec3::zeros()),
        };
        // A held tape's span adds its stiffness like a spring to the target's.
        let lhs = Matrix3::from_diagonal(&Vec3::from(d))
            + c
            + self.peel_damping
            + (kd + self.tape_stiffness) * dt;
        let rhs = (kd * (target.translation.vector - x) + fs + self.tape_force) * dt;
        let step = lhs.lu().solve(&rhs).unwrap_or_else(Vec3::zeros);
        let limit = MAX_SPEED * dt;
        if step.norm() > limit {
            x + step * (limit / step.norm())
        } else {
            x + step
        }
    }

    /// Stop an arm that falls short of `wanted` step after step.
    fn watch_shortfall(&mut self, wanted: &Pose) {
        // Tracking accurate to micrometres per step is normal; falling short by more than
        // SHORTFALL step after step for STUCK_STEPS means limits or a singularity hold the
        // arm back.
        let short = (self.tool.translation.vector - wanted.translation.vector).norm();
        self.stuck = if short > SHORTFALL { self.stuck + 1 } else { 0 };
        if self.stuck >= STUCK_STEPS && !matches!(self.active, Active::Yield) {
            self.motion = Motion::Stopped(StopReason::Unreachable(
                "joint limits stop the arm short of its target".into(),
            ));
            self.active = Active::Hold {
                target: self.tool,
                mode: ControlMode::Position,
            };
            self.stuck = 0;
        }
    }

    /// One damped-least-squares step of the joints towards `wanted`, within limits.
    fn track(&mut self, wanted: &Pose, dt: f64) {
        let local = self.base.inverse() * wanted;
        let (current, j) = self.chain.fk_jacobian(&self.q);
        let e = pose_error(&current, &local);
        let jjt = j * j.transpose() + Matrix6::identity() * (DLS_LAMBDA * DLS_LAMBDA);
        let Some(c) = jjt.cholesky() else {
            return;
        };
        let dq = j.transpose() * c.solve(&e);
        // Joint-limit avoidance (Chan & Dubey's weighted least norm): a joint within
        // LIMIT_MARGIN of a limit and moving towards it gets a weight growing to
        // 1 + LIMIT_WEIGHT at the limit, so the other joints take over its share of the
        // motion, as a QP with limit constraints would; away from limits it is plain DLS.
        let (lo, hi) = (self.chain.lower_limits(), self.chain.upper_limits());
        let weight = JointVector::from_fn(|i, _| {
            let q = self.q[i];
            let near = if dq[i] > 0.0 { hi[i] - q } else { q - lo[i] };
            let p = (1.0 - near / LIMIT_MARGIN).clamp(0.0, 1.0);
            1.0 + LIMIT_WEIGHT * p * p
        });
        let dq = if weight.iter().any(|w| *w > 1.0) {
            let winv = nalgebra::SMatrix::<f64, 7, 7>::from_diagonal(&weight.map(|w| 1.0 / w));
            let jw = j * winv * j.transpose() + Matrix6::identity() * (DLS_LAMBDA * DLS_LAMBDA);
            match jw.cholesky() {
                Some(c) => winv * j.transpose() * c.solve(&e),
                None => dq,
            }
        } else {
            dq
        };
        let vmax = self.chain.velocity_limits() * dt;
        let dq = dq.zip_map(&vmax, |a, m| a.clamp(-m, m));
        let q = self.chain.clamp(&(self.q + dq));
        self.dq = (q - self.q) / dt;
        self.q = q;
        self.tool = self.base * self.chain.fk(&self.q);
    }
}

fn offset(p: &Pose, r: &Vec3) -> Pose {
    let mut p = *p;
    p.translation.vector += r;
    p
}

fn slew(from: &UnitQuaternion<f64>, to: &UnitQuaternion<f64>, max: f64) -> UnitQuaternion<f64> {
    let angle = from.angle_to(to);
    if angle <= max {
        *to
    } else {
        from.slerp(to, max / angle)
    }
}

impl Arm for SimArm {
    fn state(&self) -> ArmState {
        ArmState {
            joints: JointState {
                position: self.q,
                velocity: self.dq,
            },
            tool: self.tool,
            tool_velocity: self.tool_velocity,
            motion: self.motion.clone(),
        }
    }

    fn command(&mut self, cmd: ArmCommand) -> Result<(), HalError> {
        cmd.validate()?;
        if let Some(why) = &self.down {
            return Err(HalError::Device(why.clone()));
        }
        match cmd {
            ArmCommand::Follow { trajectory, mode } => {
                self.active = Active::Follow {
                    trajectory,
                    mode,
                    start: self.now,
                };
                self.motion = Motion::Moving { progress: 0.0 };
            }
            ArmCommand::GuardedMove {
                direction,
                speed,
                force_threshold,
                max_distance,
            } => {
                let n = direction.norm();
                self.active = Active::Guarded {
                    start_pose: self.tool,
                    direction: direction / n,
                    speed,
                    threshold: force_threshold,
                    max_distance,
                    start: self.now,
                };
                self.motion = Motion::Moving { progress: 0.0 };
            }
            ArmCommand::Hold => {
                self.active = Active::Hold {
                    target: self.tool,
                    mode: ControlMode::Position,
                };
                self.motion = Motion::Idle;
            }
            ArmCommand::Stop => {
                self.active = Active::Hold {
                    target: self.tool,
                    mode: ControlMode::Position,
                };
                self.motion = Motion::Stopped(StopReason::Commanded);
            }
            ArmCommand::SafetyStop(why) => {
                self.active = Active::Yield;
                self.motion = Motion::Stopped(StopReason::Safety(why));
            }
        }
        Ok(())
    }

    fn base(&self) -> Pose {
        self.base
    }

    /// The simulated estimate is the true external force (skin contact and the pull of
    /// a held tape): a real Panda's estimate from joint torques is noisier (a few
    /// newtons), which the model does not add yet.
    fn external_force(&self) -> Option<Stamped<Vec3>> {
        Some(Stamped {
            stamp: self.now,
            value: self.contact_force + self.tape_force + self.peel_force(),
        })
    }

    fn pad(&self) -> f64 {
        self.pad
    }

    fn kinematics(&self) -> Option<Chain> {
        if !self.ik_locked {
            return Some(self.chain.clone());
        }
        // Every joint pinned to where it is: no target, this pose included, keeps the
        // reach check's margin from the limits, as with a joint locked at its limit.
        let mut joints = self.chain.joints().clone();
        for (j, q) in joints.iter_mut().zip(self.q.iter()) {
            j.lower = q - 1e-4;
            j.upper = q + 1e-4;
        }
        Chain::new(
            joints,
            *self.chain.flange_offset(),
            self.chain.base_link(),
            self.chain.flange_link(),
        )
        .map(|c| c.with_tool(*self.chain.tool()))
        .ok()
    }

    fn health(&self) -> Health {
        match &self.down {
            Some(why) => Health::Fault(why.clone()),
            None => Health::Ok,
        }
    }
}
