//! PressAlongTape: a fingertip pass along a placed strip that presses it onto the skin —
//! the remedy the paper proposes for the adhesion its placement left incomplete.
//!
//! The strip's line is planned again on a fresh scan (Algorithm 1 with the same point,
//! direction and length as the placement), and the hand's fingertip (or the gripper's
//! closed pads, for the part of the strip the hand cannot reach) follows it under
//! impedance control with its target `force / K` below the scanned surface, so that it
//! presses with about `force` whatever the scan's error; the envelope's limit still caps
//! it. The fingertip travels to 2 cm above the strip's start, descends, runs to its end
//! and lifts off.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::{ArmCommand, ArmId, CartesianTrajectory, Motion, Pose, StopReason, Vec3, Waypoint};
use nalgebra::{Rotation3, Translation3, UnitQuaternion};

use crate::Robot;
use crate::checks::{
    ARMS, FORCE, FORCE_LIMIT, MM_PER_M, SLOW_SPEED, arm_id, arm_name, force_below_limit, metres,
    point,
};
use crate::fail;
use crate::motion::move_to::{IMPEDANCE_STIFFNESS, impedance_mode};
use crate::motion::path::approach_then;
use crate::motion::reach::fit;
use crate::placement::{PlanParams, plan};

/// Node type name in tree files.
pub const NAME: &str = "PressAlongTape";

/// Height above the strip's start the fingertip travels to first, m.
const CLEARANCE: f64 = 0.02;
/// Spacing of the pass's waypoints along the strip, m.
const SPACING: f64 = 0.002;
/// Time to lift off at the end, s.
const LIFT: f64 = 2.0;

/// Where along the strip a pass starts or ends.
const FRACTION: Range = Range::new(0.0, 1.0).named("a fraction of the strip");

bt_core::leaf_ports! {
    /// PressAlongTape's ports.
    struct Ports {
        /// The strip's middle [x, y, z].
        at: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// The strip's direction [dx, dy, dz].
        dir: in Arc<[f64]>, required, check(point -> Vec3);
        /// The strip's length.
        length_mm: in f64, required, unit("mm"),
            range(Range::new(20.0, 1000.0).named("a length")),
            renamed_from("length", "m", MM_PER_M);
        /// Pressing force.
        force: in f64 = 2.0, unit("N"), range(FORCE);
        /// Fingertip speed along the strip.
        speed_mm_s: in f64 = 20.0, unit("mm/s"), range(SLOW_SPEED),
            renamed_from("speed", "m/s", MM_PER_M);
        /// Envelope force limit for this node (the envelope returns to its base limit when it ends).
        force_limit: in f64, optional, unit("N"), range(FORCE_LIMIT);
        /// Which arm presses: the hand's fingertip or the gripper's closed pads.
        arm: in Arc<str> = "hand", choices(ARMS), check(arm_id -> ArmId);
        /// Where the pass starts, as a fraction of the strip from its start end.
        from: in f64 = 0.0, range(FRACTION);
        /// Where it ends (below `from`: the pass runs backwards).
        to: in f64 = 1.0, range(FRACTION);
        /// Coverage after the pass, 0–1.
        coverage: out f64;
        /// Removal-force estimate after the pass.
        removal_force: out f64, unit("N");
        /// Largest external force on the pressing arm during the pass.
        peak_force: out f64, unit("N");
    }
}

struct PressAlongTape {
    ports: Ports,
    /// The pressing arm and the largest force it felt, N; `Some` while pressing.
    pressing: Option<(ArmId, f64)>,
}

/// The fingertip's pass: tool poses whose pad sits `depth` below each strip point, tool
/// z into the skin and x along the strip, timed at `speed` (m/s).
fn pass(points: &[Vec3], normals: &[Vec3], pad: f64, depth: f64, speed: f64) -> Vec<Waypoint> {
    if points.is_empty() {
        return Vec::new();
    }
    let mut out: Vec<Waypoint> = Vec::new();
    let mut travelled = 0.0;
    let mut last: Option<Vec3> = None;
    let n = points.len();
    let along = points[n - 1] - points[0];
    for i in 0..n {
        let p = points[i];
        if let Some(q) = last {
            if (p - q).norm() < SPACING && i + 1 < n {
                continue;
            }
            travelled += (p - q).norm();
        }
        last = Some(p);
        // Scan normals are noisy by several degrees from point to point; the fingertip
        // follows their average over ±5 mm of strip instead of turning with each one.
        let normal = normals[i.saturating_sub(5)..(i + 6).min(n)]
            .iter()
            .sum::<Vec3>()
            .try_normalize(1e-12)
            .unwrap_or(normals[i]);
        // The pass's overall direction, not the local one: a tool x that follows every
        // kink of the scanned strip would spin the wrist at the ends.
        let z = -normal;
        let x = (along - z * along.dot(&z))
            .try_normalize(1e-12)
            .unwrap_or_else(|| z.cross(&Vec3::x()).normalize());
        let r = Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]);
        let tool = p + normal * (pad - depth);
        // The last point may be closer than the spacing: it keeps a spacing's time.
        let time = Duration::from_secs_f64(travelled / speed).max(
            out.last().map_or(Duration::ZERO, |w| w.time)
                + Duration::from_secs_f64(SPACING / speed),
        );
        out.push(Waypoint {
            time,
            pose: Pose::from_parts(
                Translation3::from(tool),
                UnitQuaternion::from_rotation_matrix(&r),
            ),
        });
    }
    out
}

impl PressAlongTape {
    fn begin(&self, cx: &mut Ctx<'_, Robot>) -> Result<ArmId, Failure> {
        let p = &self.ports;
        let at = p.at(cx)?;
        let dir = p.dir(cx)?;
        let length = metres(p.length_mm(cx)?);
        let force = p.force(cx)?;
        let speed = metres(p.speed_mm_s(cx)?);
        let limit = p.force_limit(cx)?;
        let id = p.arm(cx)?;
        let from_f = p.from(cx)?;
        let to_f = p.to(cx)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        if let Some(asked) = limit {
            let set = cx.world.set_force_limit(asked).map_err(fail::hal)?;
            cx.log(&format!("force limit {set:.1} N"));
        }
        let skin = cx
            .world
            .scanner()
            .and_then(|s| s.scan())
            .map_err(fail::hal)?;
        let strip = plan(
            &skin,
            at,
            dir,
            &PlanParams {
                length,
                ..PlanParams::default()
            },
        )
        .map_err(|e| Failure::new("plan", e.to_string()))?;
        // The part to press, in the order to press it (from > to runs backwards).
        let last = strip.positions.len() - 1;
        let (i0, i1) = (
            (from_f * last as f64).round() as usize,
            (to_f * last as f64).round() as usize,
        );
        let order: Vec<usize> = if i0 <= i1 {
            (i0..=i1).collect()
        } else {
            (i1..=i0).rev().collect()
        };
        let points: Vec<Vec3> = order.iter().map(|&i| strip.positions[i]).collect();
        let normals: Vec<Vec3> = order.iter().map(|&i| strip.normals[i]).collect();
        let arm = cx.world.arm(id).map_err(fail::hal)?;
        let from = arm.state().tool;
        let depth = force / IMPEDANCE_STIFFNESS[0];
        let mut work = pass(&points, &normals, arm.pad(), depth, speed);
        let Some(end) = work.last().copied() else {
            return Err(Failure::new("plan", "the strip has no points to press"));
        };
        let mut up = end.pose;
        up.translation.vector += normals[normals.len() - 1] * CLEARANCE;
        work.push(Waypoint {
            time: end.time + Duration::from_secs_f64(LIFT),
            pose: up,
        });
        let start_normal = normals[0];
        let path = approach_then(&[from], &[work], &start_normal, CLEARANCE)?
            .pop()
            .unwrap_or_default();
        let path = fit(cx, &[(id, &path)], "pressing pass")?
            .pop()
            .unwrap_or_default();
        let trajectory = CartesianTrajectory::new(path)
            .map_err(|e| Failure::new("trajectory", e.to_string()))?;
        cx.world
            .arm(id)
            .and_then(|a| {
                a.command(ArmCommand::Follow {
                    trajectory,
                    mode: impedance_mode(),
                })
            })
            .map_err(fail::hal)?;
        cx.log(&format!(
            "pressing {:.0} mm of the strip with the {} arm, {force:.1} N at {:.0} mm/s",
            (to_f - from_f).abs() * length * 1e3,
            arm_name(id),
            speed * 1e3
        ));
        Ok(id)
    }
}

impl Leaf<Robot> for PressAlongTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.pressing = None;
        let id = self.begin(cx)?;
        self.pressing = Some((id, 0.0));
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some((id, peak)) = self.pressing else {
            return Err(Failure::new("stopped", "no pass in progress"));
        };
        // The arm's own external-force estimate: the F/T sensor is on the hand arm only.
        let arm = cx.world.arm(id).map_err(fail::hal)?;
        let f = arm.external_force().map(|f| f.value.norm()).unwrap_or(0.0);
        let motion = arm.state().motion;
        let peak = peak.max(f);
        self.pressing = Some((id, peak));
        let ended = match motion {
            Motion::Moving { .. } => match cx.world.safety_fault() {
                Some(why) => Err(Failure::new("safety", why)),
                None => return Ok(Status::Running),
            },
            Motion::Done => {
                cx.set(&self.ports.peak_force, peak)?;
                let reports = cx
                    .world
                    .tape_inspector()
                    .and_then(|t| t.inspect())
                    .map_err(fail::hal)?;
                if let Some(r) = reports.last() {
                    cx.set(&self.ports.coverage, r.coverage)?;
                    cx.set(&self.ports.removal_force, r.removal_force)?;
                    cx.log(&format!(
                        "after pressing: coverage {:.1} %, removal force {:.1} N, peak press {peak:.1} N",
                        r.coverage * 100.0,
                        r.removal_force
                    ));
                }
                Ok(Status::Success)
            }
            Motion::Stopped(StopReason::Safety(why)) => Err(Failure::new("safety", why)),
            Motion::Stopped(StopReason::Unreachable(why)) => Err(Failure::new("unreachable", why)),
            other => Err(Failure::new(
                "stopped",
                format!("{} arm: {other:?}", arm_name(id)),
            )),
        };
        self.pressing = None;
        ended
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if let Some((id, _)) = self.pressing.take()
            && let Err(e) = cx.world.arm(id).and_then(|a| a.command(ArmCommand::Hold))
        {
            cx.log(&format!(
                "halted, but the {} arm refused to hold: {e}",
                arm_name(id)
            ));
        }
    }
}

/// The PressAlongTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Presses a placed strip onto the skin with the hand's fingertip: plans the strip's \
         line again on a fresh scan (same `at`, `dir`, `length_mm` as the placement) and runs \
         the fingertip along it under impedance control, aiming `force`/K below the scanned \
         skin so that it presses with about `force`. Lifted or bridged tape under the \
         fingertip goes down onto the skin; adhered tape bonds more strongly; wrinkles \
         stay. Writes the strip's coverage and removal-force estimate after the pass.",
    )
    .failure(
        "plan",
        "the strip's line could not be planned again on the fresh scan",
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

/// Register PressAlongTape.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        let ports = Ports::bind(p)?;
        force_below_limit(&ports.force, Some(&ports.force_limit))?;
        Ok(PressAlongTape {
            ports,
            pressing: None,
        })
    })
}
