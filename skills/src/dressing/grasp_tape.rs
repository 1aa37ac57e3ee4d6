//! GraspTape: pinch the flap a nail has lifted, and check the grasp with a short pull;
//! GraspTail: the same pinch on the tape hanging from a dispenser's blade after a cut.
//!
//! 1. Thumb and index open; the hand's tool (the index fingertip) goes 15 mm above the
//!    flap at `depth_mm` from the tape's end, then down onto it at 5 mm/s.
//! 2. Thumb and index close to `angle` with a force limit of `force` N.
//! 3. No pinch force (the fingers closed on nothing): `miss`.
//! 4. The hand pulls `pull_mm` straight up (the F/T was zeroed above the flap, in free air):
//!    the flap must pull back
//!    with at least `min_pull_force` N and the pinch must still feel it; otherwise `slip`.
//!
//! The flap's geometry comes from AlignFingertip (`tape_end`, `inward`, `normal`) and
//! ScratchTapeEdge (`lifted_mm`: a flap shorter than `depth_mm` + 2 mm cannot be pinched
//! there: `port`). Writes the pinch point (`grip`) and the pull's force. Failure codes:
//! `miss`, `slip`, `safety`, `unreachable`, `stopped`, `hal`, `port`.
//!
//! GraspTail takes the next strip from a roll on a dispenser: after a cut the roll's new
//! end hangs from the roll to the blade (`Hal::cutter`), along the direction the tape was
//! pulled out (`normal`: AlignFingertip's at the roll's end). The pinch point is `back_mm`
//! from the blade back along it; the fingertip, turned to point along −`normal` as the
//! first grasp on the roll held it, comes down the hanging tape from beyond the blade,
//! and thumb and index close across its faces; the test pull is along `normal`, as for a
//! flap. No nail is needed: the tail already hangs free.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    BuildError, Ctx, Failure, Input, Leaf, NodeManifest, NodeResult, Output, PortBindings,
    PortSpec, PortType, Registry, RegistryError, Status,
};
use hal::{ArmId, Pose, Vec3};
use nalgebra::UnitQuaternion;

use super::pinch::{HELD, pinch_force, set_pinch};
use crate::Robot;
use crate::fail::{self, check_literal, in_range, point, positive_force, read};
use crate::motion::straight::{hold_on_halt, leave, progress, straight, transit};
use crate::sensing::ft_force;
use hal::device::{NEWTONS_PER_FORCE_UNIT, PINCH_DOFS};

/// Node type name in tree files.
pub const NAME: &str = "GraspTape";

/// Height above the flap the fingertip comes down from, m.
const ABOVE: f64 = 0.015;
/// Travel and descent speeds, m/s.
const TRAVEL: f64 = 0.05;
const DESCENT: f64 = 0.005;
/// Longest the fingers may take to close.
const CLOSING: Duration = Duration::from_millis(1500);
/// Open, in hand units.
const OPEN: u16 = 1000;

#[derive(Clone, Copy, Debug)]
enum Phase {
    Opening { since: Duration },
    Above { grip: Vec3 },
    Descending { grip: Vec3 },
    Closing { grip: Vec3, since: Duration },
    Pulling { grip: Vec3 },
}

/// Node type name of the dispenser-tail variant.
pub const TAIL: &str = "GraspTail";

/// What the pinch aims at.
enum Aim {
    /// A flap a nail lifted off a surface.
    Flap {
        tape_end: Input<Arc<[f64]>>,
        inward: Input<Arc<[f64]>>,
        lifted_mm: Input<f64>,
        depth_mm: Input<f64>,
    },
    /// The tail hanging from the dispenser's blade.
    Tail { back_mm: Input<f64> },
}

/// Where to pinch and how to come at it.
struct Target {
    /// The pinch point.
    grip: Vec3,
    /// Unit direction from the pinch point to where the fingertip comes from.
    approach: Vec3,
    /// The tool's orientation for the pinch.
    rotation: UnitQuaternion<f64>,
}

struct GraspTape {
    aim: Aim,
    normal: Input<Arc<[f64]>>,
    angle: Input<i64>,
    force: Input<f64>,
    pull_mm: Input<f64>,
    min_pull_force: Input<f64>,
    grip: Output<Arc<[f64]>>,
    pull_force: Output<f64>,
    phase: Option<Phase>,
}

fn angle(v: &i64) -> Result<u16, String> {
    u16::try_from(*v)
        .ok()
        .filter(|a| *a <= 1000)
        .ok_or_else(|| format!("must be 0–1000 hand units (0 closed), got {v}"))
}

fn pinch_newtons(v: &f64) -> Result<f64, String> {
    in_range(0.1, 10.0, "N")(v)
}

impl GraspTape {
    /// The pinch point and the fingertip's approach: over a flap along its surface's
    /// normal with the tool as the alignment turned it, or down the dispenser's tail with
    /// the tool turned to point along it.
    fn target(&self, cx: &mut Ctx<'_, Robot>) -> Result<Target, Failure> {
        let normal = read(cx, &self.normal, point)?
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("normal", "is zero"))?;
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        match &self.aim {
            Aim::Flap {
                tape_end,
                inward,
                lifted_mm,
                depth_mm,
            } => {
                let end = read(cx, tape_end, point)?;
                let inward = read(cx, inward, point)?;
                let lifted = read(cx, lifted_mm, in_range(0.0, 1000.0, "mm"))? * 1e-3;
                let depth = read(cx, depth_mm, in_range(1.0, 50.0, "mm"))? * 1e-3;
                if lifted < depth + 0.002 {
                    return Err(fail::port(
                        "lifted_mm",
                        format!(
                            "a flap of {:.1} mm cannot be pinched {:.1} mm from its end",
                            lifted * 1e3,
                            depth * 1e3
                        ),
                    ));
                }
                let u = across_normal(&inward, &normal, "inward")?;
                Ok(Target {
                    grip: end + u * depth,
                    approach: normal,
                    rotation: tool.rotation,
                })
            }
            Aim::Tail { back_mm } => {
                let blade = cx.world.cutter().map_err(fail::hal)?.blade();
                let back = read(cx, back_mm, in_range(2.0, 100.0, "mm"))? * 1e-3;
                // The smallest turn that points the tool along −normal (a half turn about
                // x when it points the other way).
                let z = tool.rotation * Vec3::z();
                let turn = UnitQuaternion::rotation_between(&z, &-normal).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
                });
                Ok(Target {
                    grip: blade - normal * back,
                    approach: normal,
                    rotation: turn * tool.rotation,
                })
            }
        }
    }

    fn tool_at(t: &Target, p: Vec3) -> Pose {
        Pose::from_parts(p.into(), t.rotation)
    }

    fn step(&mut self, cx: &mut Ctx<'_, Robot>, phase: Phase) -> Result<Option<Phase>, Failure> {
        match phase {
            Phase::Opening { since } => {
                let angles = cx.world.hand().map_err(fail::hal)?.angles();
                let open = PINCH_DOFS.iter().all(|&i| angles[i] >= OPEN - 50);
                if !open && cx.now().saturating_sub(since) < CLOSING {
                    return Ok(Some(phase));
                }
                let t = self.target(cx)?;
                let pad = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.pad();
                let above = Self::tool_at(&t, t.grip + t.approach * (pad + ABOVE));
                match self.aim {
                    // The nail rests on the surface after lifting the flap.
                    Aim::Flap { .. } => leave(
                        cx,
                        ArmId::Hand,
                        t.approach,
                        above,
                        TRAVEL,
                        "move over the flap",
                    )?,
                    Aim::Tail { .. } => {
                        transit(cx, ArmId::Hand, above, TRAVEL, "move over the tail")?
                    }
                }
                Ok(Some(Phase::Above { grip: t.grip }))
            }
            Phase::Above { grip } => {
                if progress(cx, ArmId::Hand)?.is_none() {
                    return Ok(Some(phase));
                }
                // Zeroed in free air: at the flap the pad may press on the surface, and the
                // test pull must read the tape's pull alone.
                cx.world
                    .force_torque()
                    .and_then(|ft| ft.bias())
                    .map_err(fail::hal)?;
                let t = self.target(cx)?;
                let pad = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.pad();
                let down = Self::tool_at(&t, grip + t.approach * pad);
                straight(cx, ArmId::Hand, down, DESCENT, "descent onto the flap")?;
                Ok(Some(Phase::Descending { grip }))
            }
            Phase::Descending { grip } => {
                if progress(cx, ArmId::Hand)?.is_none() {
                    return Ok(Some(phase));
                }
                let a = read(cx, &self.angle, angle)?;
                let f = read(cx, &self.force, pinch_newtons)?;
                set_pinch(cx, a, (f / NEWTONS_PER_FORCE_UNIT).round() as u16)?;
                Ok(Some(Phase::Closing {
                    grip,
                    since: cx.now(),
                }))
            }
            Phase::Closing { grip, since } => {
                let a = read(cx, &self.angle, angle)?;
                let angles = cx.world.hand().map_err(fail::hal)?.angles();
                let force = pinch_force(cx)?;
                let closed = PINCH_DOFS.iter().all(|&i| angles[i].abs_diff(a) <= 20);
                if force < HELD && !closed && cx.now().saturating_sub(since) < CLOSING {
                    return Ok(Some(phase));
                }
                if force < HELD {
                    return Err(Failure::new(
                        "miss",
                        "thumb and index closed on nothing: no tape between them",
                    ));
                }
                let normal = read(cx, &self.normal, point)?.normalize();
                let pull = read(cx, &self.pull_mm, in_range(0.5, 20.0, "mm"))? * 1e-3;
                let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
                let up = Pose::from_parts(
                    (tool.translation.vector + normal * pull).into(),
                    tool.rotation,
                );
                straight(cx, ArmId::Hand, up, DESCENT, "test pull")?;
                Ok(Some(Phase::Pulling { grip }))
            }
            Phase::Pulling { grip } => {
                if progress(cx, ArmId::Hand)?.is_none() {
                    return Ok(Some(phase));
                }
                let min = read(cx, &self.min_pull_force, positive_force)?;
                let pulled = ft_force(cx)?;
                let force = pinch_force(cx)?;
                cx.set(&self.pull_force, pulled)?;
                if force < HELD {
                    return Err(Failure::new(
                        "slip",
                        "the tape slipped out of the pinch during the test pull",
                    ));
                }
                if pulled < min {
                    return Err(Failure::new(
                        "slip",
                        format!(
                            "the test pull felt {pulled:.2} N, under {min:.2} N: the pinch holds no \
                             tape that is still stuck"
                        ),
                    ));
                }
                cx.set(&self.grip, Arc::from([grip.x, grip.y, grip.z].as_slice()))?;
                cx.log(&format!("flap held, pulling back with {pulled:.2} N"));
                Ok(None)
            }
        }
    }
}

impl Leaf<Robot> for GraspTape {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = None;
        self.target(cx)?;
        read(cx, &self.angle, angle)?;
        read(cx, &self.force, pinch_newtons)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        set_pinch(cx, OPEN, 1000)?;
        self.phase = Some(Phase::Opening { since: cx.now() });
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(phase) = self.phase.take() else {
            return Err(Failure::new("stopped", "no grasp in progress"));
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

/// The across-the-normal part of `v`, unit length.
fn across_normal(v: &Vec3, normal: &Vec3, port: &str) -> Result<Vec3, Failure> {
    (v - normal * v.dot(normal))
        .try_normalize(1e-9)
        .ok_or_else(|| fail::port(port, "runs along the normal"))
}

fn build(p: &PortBindings<'_>) -> Result<GraspTape, BuildError> {
    for name in ["tape_end", "inward"] {
        check_literal(p, name, point)?;
    }
    check_literal(p, "depth_mm", in_range(1.0, 50.0, "mm"))?;
    let aim = Aim::Flap {
        tape_end: p.input("tape_end")?,
        inward: p.input("inward")?,
        lifted_mm: p.input("lifted_mm")?,
        depth_mm: p.input("depth_mm")?,
    };
    build_with(p, aim)
}

fn build_tail(p: &PortBindings<'_>) -> Result<GraspTape, BuildError> {
    check_literal(p, "back_mm", in_range(2.0, 100.0, "mm"))?;
    let aim = Aim::Tail {
        back_mm: p.input("back_mm")?,
    };
    build_with(p, aim)
}

/// The ports both variants share.
fn build_with(p: &PortBindings<'_>, aim: Aim) -> Result<GraspTape, BuildError> {
    check_literal(p, "normal", point)?;
    check_literal(p, "angle", angle)?;
    check_literal(p, "force", pinch_newtons)?;
    check_literal(p, "pull_mm", in_range(0.5, 20.0, "mm"))?;
    check_literal(p, "min_pull_force", positive_force)?;
    Ok(GraspTape {
        aim,
        normal: p.input("normal")?,
        angle: p.input("angle")?,
        force: p.input("force")?,
        pull_mm: p.input("pull_mm")?,
        min_pull_force: p.input("min_pull_force")?,
        grip: p.output("grip")?,
        pull_force: p.output("pull_force")?,
        phase: None,
    })
}

/// The GraspTape manifest.
pub fn manifest() -> NodeManifest {
    let m = NodeManifest::action(
        NAME,
        "Pinches the flap a nail lifted (thumb and index, to `angle` with `force` N), \
         `depth_mm` from the tape's end, and checks the grasp with a `pull_mm` pull that \
         must feel `min_pull_force`. Fails with `miss` (nothing between the fingers) or \
         `slip` (the flap came out, or nothing pulls back).",
    )
    .asynchronous()
    .port(list(
        "tape_end",
        "The tape's end [x, y, z] (AlignFingertip's tape_end), m.",
    ))
    .port(list("inward", "Direction from the end into the tape."))
    .port(list("normal", "The surface's outward normal at the end."))
    .port(
        PortSpec::input(
            "lifted_mm",
            PortType::Float,
            "How far the end is lifted (ScratchTapeEdge's erl_mm), mm.",
        )
        .required(),
    )
    .port(
        PortSpec::input(
            "depth_mm",
            PortType::Float,
            "Pinch this far from the end, mm.",
        )
        .default(3.0),
    );
    shared_ports(m)
}

/// The GraspTail manifest.
pub fn tail_manifest() -> NodeManifest {
    let m = NodeManifest::action(
        TAIL,
        "Pinches the tape hanging from the dispenser's blade after a cut, `back_mm` from the \
         blade back along `normal` (the direction the tape was pulled out), the fingertip \
         coming down the tape from beyond the blade, and checks the grasp with a `pull_mm` \
         pull along `normal` that must feel `min_pull_force`. Fails with `miss` or `slip`.",
    )
    .asynchronous()
    .port(list(
        "normal",
        "Direction the tape was pulled out of the roll (AlignFingertip's normal at the roll's end).",
    ))
    .port(
        PortSpec::input(
            "back_mm",
            PortType::Float,
            "Pinch this far from the blade, towards the roll, mm.",
        )
        .default(12.0),
    );
    shared_ports(m)
}

fn list(name: &'static str, doc: &'static str) -> PortSpec {
    PortSpec::input(name, PortType::FloatList, doc).required()
}

/// Pinch, test pull and outputs: the same for a flap and a tail.
fn shared_ports(m: NodeManifest) -> NodeManifest {
    m.port(
        PortSpec::input(
            "angle",
            PortType::Int,
            "Thumb and index closing angle, hand units (0 closed).",
        )
        .default(0i64),
    )
    .port(PortSpec::input("force", PortType::Float, "Pinch force limit, N.").default(4.0))
    .port(PortSpec::input("pull_mm", PortType::Float, "Test pull, mm.").default(3.0))
    .port(
        PortSpec::input(
            "min_pull_force",
            PortType::Float,
            "Least force the test pull must feel, N.",
        )
        .default(0.2),
    )
    .port(PortSpec::output(
        "grip",
        PortType::FloatList,
        "Where the tape is pinched [x, y, z], m.",
    ))
    .port(PortSpec::output(
        "pull_force",
        PortType::Float,
        "Force the test pull felt, N.",
    ))
}

/// Register GraspTape and GraspTail.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), build)?;
    r.register(tail_manifest(), build_tail)
}
