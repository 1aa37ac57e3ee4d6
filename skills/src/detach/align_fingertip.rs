//! AlignFingertip: put the nail at a tape's free end, ready to scratch it loose — the
//! step the paper did by hand ("the tip of the finger was moved to be roughly aligned with
//! the tape").
//!
//! 1. The hand moves its fingertip `height_mm` above `near` (a rough guess of where the end
//!    is, e.g. from the wound and the dressing layout), pointing down.
//! 2. In the wrist camera's tape mask, the end line nearest `near`'s pixel is found
//!    ([`crate::perception::end_line`]: it works for a long strip and for a tape roll's near-square top
//!    alike) and back-projected with the depth image: the end point E, and the direction
//!    u into the tape from E to a point 5 px across the line; the skin normal n comes from
//!    the depth around E.
//! 3. The fingertip moves over the landing point L = E − u·standoff (on the bare skin just
//!    beyond the end), tool z along −n and x along ±u (whichever turns the wrist less;
//!    when the arm cannot follow that move, the other way round, then each leaning 6°
//!    towards the arm's base: near the workspace's edge the elbow is almost straight and
//!    only the lean bends it), and comes down along −n with a guarded move until it feels
//!    `contact_force`.
//!
//! Outputs: the contact point, u, the estimated end E, and the alignment error |C − L|
//! between where the pad touched and where it aimed (the depth estimate's error along n,
//! plus tracking).

use std::f64::consts::PI;
use std::sync::Arc;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmCommand, ArmId, CameraId, Motion, Pose, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

use crate::Robot;
use crate::checks::{FORCE, MM_PER_M, force_below_limit, metres, point};
use crate::fail;
use crate::motion::lean::{LEAN, leaned};
use crate::motion::straight::{hold_on_halt, progress, straight, transit};
use crate::perception::backproject::depth_at;
use crate::perception::end_line::end_line;
use crate::perception::polyline::Pixel;

/// Node type name in tree files.
pub const NAME: &str = "AlignFingertip";

/// Travel speed near the skin, m/s.
const SPEED: f64 = 0.05;
/// The guarded approach's speed, m/s.
const APPROACH_SPEED: f64 = 0.01;
/// Height of the pre-contact pose above the landing point, m.
const CLEARANCE: f64 = 0.02;
/// How far into the tape, across its end line, its direction is measured, px.
const DIRECTION_PX: u32 = 5;
/// Pixel offset of the depth samples the skin normal is fitted to.
const NORMAL_PX: f64 = 3.0;

#[derive(Clone, Copy, Debug)]
enum Phase {
    Viewing,
    Over {
        landing: Vec3,
        inward: Vec3,
        normal: Vec3,
        end: Vec3,
    },
    Touching {
        landing: Vec3,
        inward: Vec3,
        normal: Vec3,
        end: Vec3,
    },
}

bt_core::leaf_ports! {
    /// AlignFingertip's ports.
    struct Ports {
        /// Rough position of the tape's free end [x, y, z].
        near: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Fingertip height above `near` to look from.
        height_mm: in f64 = 60.0, unit("mm"), range(30.0..=300.0),
            renamed_from("height", "m", MM_PER_M);
        /// Landing distance beyond the end.
        standoff_mm: in f64 = 3.0, unit("mm"), range(0.0..=20.0);
        /// Force that ends the approach.
        contact_force: in f64 = 0.5, unit("N"), range(FORCE);
        /// Where the pad touched [x, y, z].
        contact: out Arc<[f64]>, unit("m");
        /// Unit direction from the end into the tape.
        inward: out Arc<[f64]>;
        /// The tape's end as the camera saw it [x, y, z].
        tape_end: out Arc<[f64]>, unit("m");
        /// The surface's outward unit normal at the end, as the depth gave it.
        normal: out Arc<[f64]>;
        /// Distance between the touch and its aim.
        error_mm: out f64, unit("mm");
    }
}

struct AlignFingertip {
    ports: Ports,
    phase: Option<Phase>,
}

fn list(v: Vec3) -> Arc<[f64]> {
    Arc::from([v.x, v.y, v.z].as_slice())
}

fn move_hand(cx: &mut Ctx<'_, Robot>, to: Pose) -> Result<(), Failure> {
    straight(cx, ArmId::Hand, to, SPEED, "alignment move")
}

/// The tool poses with the pad at `pad_point` (plus `lift` along `normal`), z into the
/// skin and x along the tape: `inward` or its opposite, the smaller turn from `current`
/// first (a half turn of the wrist for nothing could exceed the joints' speed).
fn pad_poses(
    pad_point: Vec3,
    normal: Vec3,
    inward: Vec3,
    pad: f64,
    lift: f64,
    current: &UnitQuaternion<f64>,
) -> [Pose; 2] {
    let z = -normal;
    let along = (inward - z * inward.dot(&z)).normalize();
    let orient = |x: Vec3| {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]))
    };
    let (a, b) = (orient(along), orient(-along));
    let (first, second) = if current.angle_to(&a) <= current.angle_to(&b) {
        (a, b)
    } else {
        (b, a)
    };
    let at = pad_point + normal * (pad + lift);
    [first, second].map(|r| Pose::from_parts(at.into(), r))
}

impl AlignFingertip {
    /// Find the tape's end in the wrist camera: (end, inward, normal).
    fn locate(&self, cx: &mut Ctx<'_, Robot>, near: Vec3) -> Result<(Vec3, Vec3, Vec3), Failure> {
        let cam = cx.world.camera(CameraId::Wrist).map_err(fail::hal)?;
        let (k, pose) = (cam.intrinsics(), cam.pose());
        let frame = cam
            .frame(k.width)
            .ok_or_else(|| Failure::new("no_tape", "the wrist camera has no frame"))?;
        let none = |why: String| Failure::new("no_tape", why);
        let near_px = k
            .project(&(pose.inverse() * nalgebra::Point3::from(near)).coords)
            .map(|(u, v)| Pixel::new(u, v))
            .unwrap_or(Pixel::new(k.cx, k.cy));
        let line = end_line(&frame.tape, &near_px).map_err(none)?;
        let at_px = |p: Pixel| {
            depth_at(&frame.depth, p)
                .map(|z| pose * nalgebra::Point3::from(k.back_project(p.u, p.v, z)))
                .map(|p| p.coords)
        };
        // The tape's middle line from its side edges in 3-D, a row at a time from the end
        // in: seen at a slant, neither the image's middle of a row nor the normal of the end
        // line in the image is the tape's (the near half looks wider, and the end line is
        // not square to the tape's sides), and a mid-chord lies under a curved surface, so
        // the middles are put back on the surface through their pixels' depth.
        let middles: Vec<Vec3> = line
            .sides
            .iter()
            .filter_map(|(a, b)| Some((at_px(*a)? + at_px(*b)?) / 2.0))
            .collect();
        let to_px = |p: Vec3| {
            k.project(&(pose.inverse() * nalgebra::Point3::from(p)).coords)
                .map(|(u, v)| Pixel::new(u, v))
        };
        let (end_px, ahead_px) = match (middles.first(), middles.last()) {
            (Some(first), Some(last)) if middles.len() >= 2 => {
                let half_row = (middles[1] - middles[0]).norm() / 2.0;
                let d = (last - first).try_normalize(1e-9).unwrap_or_default();
                (to_px(first - d * half_row), to_px(*last))
            }
            _ => (None, None),
        };
        let inside =
            |d: f64| Pixel::new(line.mid.u + line.into.0 * d, line.mid.v + line.into.1 * d);
        let end_px = end_px.unwrap_or(line.mid);
        let end = at_px(end_px)
            .or_else(|| at_px(inside(0.5)))
            .ok_or_else(|| none("no depth under the tape's end".into()))?;
        let ahead = ahead_px
            .and_then(at_px)
            .or_else(|| {
                (1..=DIRECTION_PX)
                    .rev()
                    .find_map(|d| at_px(inside(d as f64)))
            })
            .ok_or_else(|| none("no depth on the tape beyond its end".into()))?;
        let along = (ahead - end)
            .try_normalize(1e-6)
            .ok_or_else(|| none("the tape in view is too short to tell its direction".into()))?;
        // The skin normal from the depth around the end's pixel.
        let at = |du: f64, dv: f64| {
            let p = Pixel::new(end_px.u + du, end_px.v + dv);
            depth_at(&frame.depth, p)
                .map(|z| pose * nalgebra::Point3::from(k.back_project(p.u, p.v, z)))
        };
        let normal = match (
            at(NORMAL_PX, 0.0),
            at(-NORMAL_PX, 0.0),
            at(0.0, NORMAL_PX),
            at(0.0, -NORMAL_PX),
        ) {
            (Some(a), Some(b), Some(c), Some(d)) => (a - b).cross(&(c - d)).try_normalize(1e-12),
            _ => None,
        }
        .ok_or_else(|| none("no depth around the tape's end to find the skin's normal".into()))?;
        let to_camera = pose.translation.vector - end;
        let normal = if normal.dot(&to_camera) < 0.0 {
            -normal
        } else {
            normal
        };
        let inward = (along - normal * along.dot(&normal)).normalize();
        Ok((end, inward, normal))
    }

    fn step(&mut self, cx: &mut Ctx<'_, Robot>, phase: Phase) -> Result<Option<Phase>, Failure> {
        let Some(motion) = progress(cx, ArmId::Hand)? else {
            return Ok(Some(phase));
        };
        let pad = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.pad();
        match phase {
            Phase::Viewing => {
                let near = self.ports.near(cx)?;
                let standoff = self.ports.standoff_mm(cx)? * 1e-3;
                let (end, inward, normal) = self.locate(cx, near)?;
                let landing = end - inward * standoff;
                let current = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
                let [pose, other] =
                    pad_poses(landing, normal, inward, pad, CLEARANCE, &current.rotation);
                // The nail works either way along the tape; the wrist turned the other way
                // round takes the arm elsewhere in its joint space, away from a limit the
                // first way runs into. Near the edge of the workspace (the elbow almost
                // straight, where no wrist turn helps) the tool leans towards the arm's base,
                // which bends the elbow.
                let base = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.base();
                let towards = base.translation.vector - landing;
                let lean = |p: &Pose| leaned(p, &landing, &normal, &towards, LEAN);
                let candidates = [
                    (pose, ""),
                    (other, "with the wrist turned the other way round"),
                    (lean(&pose), "leaning towards the arm's base"),
                    (lean(&other), "turned the other way round and leaning"),
                ];
                let mut refused: Option<Failure> = None;
                let mut moved = false;
                for (c, how) in candidates {
                    match move_hand(cx, c) {
                        Ok(()) => {
                            if let Some(f) = &refused {
                                cx.log(&format!("alignment move {how}: {}", f.message));
                            }
                            moved = true;
                            break;
                        }
                        Err(f) if f.code == "unreachable" => {
                            refused.get_or_insert(f);
                        }
                        Err(f) => return Err(f),
                    }
                }
                if let (false, Some(f)) = (moved, refused) {
                    return Err(f);
                }
                Ok(Some(Phase::Over {
                    landing,
                    inward,
                    normal,
                    end,
                }))
            }
            Phase::Over {
                landing,
                inward,
                normal,
                end,
            } => {
                let force = self.ports.contact_force(cx)?;
                cx.world
                    .arm(ArmId::Hand)
                    .and_then(|a| {
                        a.command(ArmCommand::GuardedMove {
                            direction: -normal,
                            speed: APPROACH_SPEED,
                            force_threshold: force,
                            max_distance: 2.0 * CLEARANCE,
                        })
                    })
                    .map_err(fail::hal)?;
                Ok(Some(Phase::Touching {
                    landing,
                    inward,
                    normal,
                    end,
                }))
            }
            Phase::Touching {
                landing,
                inward,
                normal,
                end,
            } => {
                if motion == Motion::NoContact {
                    return Err(Failure::new(
                        "no_contact",
                        format!(
                            "no skin within {:.0} mm below the tape's end",
                            2e3 * CLEARANCE
                        ),
                    ));
                }
                let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
                let contact = tool.translation.vector + tool.rotation * Vec3::z() * pad;
                let error = (contact - landing).norm();
                cx.set(&self.ports.contact, list(contact))?;
                cx.set(&self.ports.inward, list(inward))?;
                cx.set(&self.ports.tape_end, list(end))?;
                cx.set(&self.ports.normal, list(normal))?;
                cx.set(&self.ports.error_mm, error * 1e3)?;
                cx.log(&format!(
                    "nail at the tape's end, {:.1} mm from where it aimed",
                    error * 1e3
                ));
                Ok(None)
            }
        }
    }
}

impl Leaf<Robot> for AlignFingertip {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = None;
        let near = self.ports.near(cx)?;
        let h = metres(self.ports.height_mm(cx)?);
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        let down = UnitQuaternion::from_euler_angles(PI, 0.0, 0.0);
        // From wherever the hand was (the patient, or the dispenser) to over the tape.
        transit(
            cx,
            ArmId::Hand,
            Pose::from_parts((near + Vec3::z() * h).into(), down),
            SPEED,
            "alignment move",
        )?;
        self.phase = Some(Phase::Viewing);
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(phase) = self.phase.take() else {
            return Err(Failure::new("stopped", "no alignment in progress"));
        };
        match self.step(cx, phase)? {
            Some(next) => {
                self.phase = Some(next);
                Ok(Status::Running)
            }
            None => Ok(Status::Success),
        }
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.phase.take().is_some() {
            hold_on_halt(cx, ArmId::Hand);
        }
    }
}

/// The AlignFingertip manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Puts the hand's nail at a tape's free end: looks down from `height_mm` above `near` \
         with the wrist camera, finds the end nearest `near` on the tape mask's centre line \
         (back-projected with depth) and the skin normal there, moves over a landing point \
         `standoff_mm` beyond the end, oriented along the tape, and comes down until it \
         feels `contact_force`. Writes the contact point, the direction into the tape, the \
         estimated end and the alignment error (mm). Fails with `no_tape` when no tape is \
         in view.",
    )
    .failure(
        "no_tape",
        "no tape in the wrist camera's view, or no depth under its end",
    )
    .failure(
        "no_contact",
        "no skin within the guarded move below the tape's end",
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

/// Register AlignFingertip.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        let ports = Ports::bind(p)?;
        force_below_limit(&ports.contact_force, None)?;
        Ok(AlignFingertip { ports, phase: None })
    })
}
