//! GraspTape: pinch the flap a nail has lifted, and check the grasp with a short pull;
//! GraspTail: the same pinch on the tape hanging from a dispenser's blade after a cut.
//!
//! 1. Thumb and index open; the hand's tool (the index fingertip) goes 15 mm above the
//!    flap at `depth_mm` from the tape's end, then down onto it at 5 mm/s.
//! 2. Thumb and index close to `angle` with a force limit of `force` N.
//! 3. No pinch force (the fingers closed on nothing): `miss`.
//! 4. The test pull: the hand pulls along `normal` at 2 mm/s, at most `pull_mm` more than
//!    the flap's length beyond the pinch (`lifted_mm` − `depth_mm`): a flap does not
//!    always pull back along `normal` at once (the F/T was zeroed above the flap, in free
//!    air). On a roll that turns, it swings loose and hangs slack by most of its
//!    length. On skin it is taut, but runs nearly along the surface (on a convex heel, below
//!    the end's tangent plane), so it pulls back mostly across `normal` until the pull has
//!    raised it. As soon as the F/T (averaged over ≈ 20 ms,
//!    `sensing::ft::Averaged`) feels the tape pull the hand back with `min_pull_force` N,
//!    the arm stops and holds still for 100 ms: a held flap is stiff (E·h·b/L ≈ 10 kN/m
//!    for 25 mm of Micropore), and pulled on for the whole `pull_mm` it would pull harder
//!    than the pinch holds (2·μ·F, 4 N at the default 4 N pinch) and slip out of it.
//!    Then the pinch must still feel the tape and the pull must keep at least half of
//!    `min_pull_force`; a pull that never felt it, or lost it, is a `slip`.
//!
//! The flap's geometry comes from AlignFingertip (`tape_end`, `inward`, `normal`) and
//! ScratchTapeEdge (`lifted_mm`: a flap shorter than `depth_mm` + 2 mm cannot be pinched
//! there: `port`). Writes the pinch point (`grip`) and the pull's force.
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

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmCommand, ArmId, Pose, Vec3};
use nalgebra::UnitQuaternion;

use super::pinch::{HELD, pinch_force, set_pinch};
use crate::Robot;
use crate::checks::{FORCE, point};
use crate::fail;
use crate::motion::straight::{hold_on_halt, leave, progress, straight, transit};
use crate::sensing::ft::{Averaged, ft_world};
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
/// Speed of the test pull, m/s: against a held flap's ≈ 10 kN/m the pull rises ≈ 0.4 N in
/// the F/T average's 20 ms before the arm is stopped, well under what the pinch holds.
const PULL_SPEED: f64 = 0.002;
/// How long the stopped pull is watched for a slip.
const HOLD: Duration = Duration::from_millis(100);

#[derive(Clone, Copy, Debug)]
enum Phase {
    Opening {
        since: Duration,
    },
    Above {
        grip: Vec3,
    },
    Descending {
        grip: Vec3,
    },
    Closing {
        grip: Vec3,
        since: Duration,
    },
    Pulling {
        grip: Vec3,
        pull: Pull,
    },
    /// The pull felt the tape and stopped: the arm holds while the pull is watched.
    Holding {
        grip: Vec3,
        pull: Pull,
        since: Duration,
    },
}

/// The test pull's reading: the force on the hand averaged (world frame), and the
/// surface's unit normal the pull goes along.
#[derive(Clone, Copy, Debug)]
struct Pull {
    normal: Vec3,
    force: Averaged,
}

impl Pull {
    /// Read the F/T; returns the tape's pull on the hand now, N: the force less any push
    /// along the normal (the skin pushing the pad off as it rises is no tape). A flap that
    /// lies along the skin pulls the hand mostly along it, towards its front; the tail of
    /// a roll pulls it back down `normal`.
    fn read(&mut self, cx: &mut Ctx<'_, Robot>) -> Result<f64, Failure> {
        self.force.push(ft_world(cx)?);
        let f = self.force.vector();
        Ok((f - self.normal * f.dot(&self.normal).max(0.0)).norm())
    }
}

/// Node type name of the dispenser-tail variant.
pub const TAIL: &str = "GraspTail";

bt_core::leaf_ports! {
    /// GraspTape's own ports: the flap.
    struct FlapPorts {
        /// The tape's end [x, y, z] (AlignFingertip's tape_end).
        tape_end: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Direction from the end into the tape.
        inward: in Arc<[f64]>, required, check(point -> Vec3);
        /// The surface's outward normal at the end.
        normal: in Arc<[f64]>, required, check(point -> Vec3);
        /// How far the end is lifted (ScratchTapeEdge's erl_mm).
        lifted_mm: in f64, required, unit("mm"), range(0.0..=1000.0);
        /// Pinch this far from the end.
        depth_mm: in f64 = 3.0, unit("mm"), range(1.0..=50.0);
    }
}

bt_core::leaf_ports! {
    /// GraspTail's own ports: the tail hanging from the blade.
    struct TailPorts {
        /// Direction the tape was pulled out of the roll (AlignFingertip's normal at the
        /// roll's end).
        normal: in Arc<[f64]>, required, check(point -> Vec3);
        /// Pinch this far from the blade, towards the roll.
        back_mm: in f64 = 12.0, unit("mm"), range(2.0..=100.0);
    }
}

bt_core::leaf_ports! {
    /// The ports both variants share: the pinch, the test pull, the outputs.
    struct Ports {
        /// Thumb and index closing angle (0 closed).
        angle: in i64 = 0, unit("hand units"), range(0..=1000);
        /// Pinch force limit (at most the envelope's pinch limit, which would clamp more).
        force: in f64 = 4.0, unit("N"), range(0.1..=hal::safety::PINCH_LIMIT);
        /// Test pull.
        pull_mm: in f64 = 3.0, unit("mm"), range(0.5..=20.0);
        /// Least force the test pull must feel.
        min_pull_force: in f64 = 0.2, unit("N"), range(FORCE);
        /// Where the tape is pinched [x, y, z].
        grip: out Arc<[f64]>, unit("m");
        /// Force the test pull felt.
        pull_force: out f64, unit("N");
    }
}

/// What the pinch aims at.
enum Aim {
    /// A flap a nail lifted off a surface.
    Flap(FlapPorts),
    /// The tail hanging from the dispenser's blade.
    Tail(TailPorts),
}

impl Aim {
    /// The `normal` port, whichever variant declares it.
    fn normal(&self, cx: &Ctx<'_, Robot>) -> Result<Vec3, Failure> {
        match self {
            Aim::Flap(p) => p.normal(cx),
            Aim::Tail(p) => p.normal(cx),
        }
    }

    /// How far the test pull may have to go before the tape pulls back along `normal`, m:
    /// the flap's length from the pinch to where it is still stuck, nothing for a tail.
    /// Both found in `redress eval stress`. A roll turns until the flap leaves it almost
    /// radially (the geometry of the standard unwind test, ASTM D3811), so a 19 mm flap
    /// pinched near its end hangs slack, and a 6 mm pull felt nothing. On the heel a 22 mm
    /// flap pulled 3 mm along the end's normal pulled back with 0.05–0.19 N along it (5 of
    /// 1000 trials). The pull stops as soon as it feels the tape, so a taut flap is pulled
    /// no further than before.
    fn slack(&self, cx: &Ctx<'_, Robot>) -> Result<f64, Failure> {
        match self {
            Aim::Flap(p) => Ok((p.lifted_mm(cx)? - p.depth_mm(cx)?).max(0.0) * 1e-3),
            Aim::Tail(_) => Ok(0.0),
        }
    }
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
    ports: Ports,
    phase: Option<Phase>,
}

impl GraspTape {
    /// The pinch point and the fingertip's approach: over a flap along its surface's
    /// normal with the tool as the alignment turned it, or down the dispenser's tail with
    /// the tool turned to point along it.
    fn target(&self, cx: &mut Ctx<'_, Robot>) -> Result<Target, Failure> {
        let normal = self
            .aim
            .normal(cx)?
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("normal", "is zero"))?;
        let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
        match &self.aim {
            Aim::Flap(p) => {
                let end = p.tape_end(cx)?;
                let inward = p.inward(cx)?;
                let lifted = p.lifted_mm(cx)? * 1e-3;
                let depth = p.depth_mm(cx)? * 1e-3;
                if lifted < depth + 0.002 {
                    return Err(Failure::port(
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
            Aim::Tail(p) => {
                let blade = cx.world.cutter().map_err(fail::hal)?.blade();
                let back = p.back_mm(cx)? * 1e-3;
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

    /// The closing angle, hand units: in 0–1000, the declaration's range.
    fn angle(&self, cx: &Ctx<'_, Robot>) -> Result<u16, Failure> {
        Ok(self.ports.angle(cx)? as u16)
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
                    Aim::Flap(_) => leave(
                        cx,
                        ArmId::Hand,
                        t.approach,
                        above,
                        TRAVEL,
                        "move over the flap",
                    )?,
                    Aim::Tail(_) => transit(cx, ArmId::Hand, above, TRAVEL, "move over the tail")?,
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
                let a = self.angle(cx)?;
                let f = self.ports.force(cx)?;
                set_pinch(cx, a, (f / NEWTONS_PER_FORCE_UNIT).round() as u16)?;
                Ok(Some(Phase::Closing {
                    grip,
                    since: cx.now(),
                }))
            }
            Phase::Closing { grip, since } => {
                let a = self.angle(cx)?;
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
                let along = self.aim.normal(cx)?.normalize();
                let pull = self.ports.pull_mm(cx)? * 1e-3 + self.aim.slack(cx)?;
                let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
                let to = Pose::from_parts(
                    (tool.translation.vector + along * pull).into(),
                    tool.rotation,
                );
                straight(cx, ArmId::Hand, to, PULL_SPEED, "test pull")?;
                let pull = Pull {
                    normal: along,
                    force: Averaged::default(),
                };
                Ok(Some(Phase::Pulling { grip, pull }))
            }
            Phase::Pulling { grip, mut pull } => {
                let pulled = pull.read(cx)?;
                let min = self.ports.min_pull_force(cx)?;
                if pulled >= min {
                    // Felt: stop before the flap's stiffness builds a tension the pinch
                    // cannot hold, and watch whether it stays.
                    cx.world
                        .arm(ArmId::Hand)
                        .and_then(|a| a.command(ArmCommand::Hold))
                        .map_err(fail::hal)?;
                    let since = cx.now();
                    return Ok(Some(Phase::Holding { grip, pull, since }));
                }
                if progress(cx, ArmId::Hand)?.is_none() {
                    return Ok(Some(Phase::Pulling { grip, pull }));
                }
                cx.set(&self.ports.pull_force, pulled)?;
                Err(Failure::new(
                    "slip",
                    format!(
                        "the test pull felt {pulled:.2} N, under {min:.2} N: the pinch holds no \
                         tape that is still stuck"
                    ),
                ))
            }
            Phase::Holding {
                grip,
                mut pull,
                since,
            } => {
                let pulled = pull.read(cx)?;
                if cx.now().saturating_sub(since) < HOLD {
                    return Ok(Some(Phase::Holding { grip, pull, since }));
                }
                let min = self.ports.min_pull_force(cx)? / 2.0;
                let force = pinch_force(cx)?;
                cx.set(&self.ports.pull_force, pulled)?;
                if force < HELD || pulled < min {
                    return Err(Failure::new(
                        "slip",
                        format!(
                            "the tape slipped out of the pinch in the test pull: held still, it \
                             pulls back with {pulled:.2} N (at least {min:.2} N expected)"
                        ),
                    ));
                }
                cx.set(
                    &self.ports.grip,
                    Arc::from([grip.x, grip.y, grip.z].as_slice()),
                )?;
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
        self.angle(cx)?;
        let force = self.ports.force(cx)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        // Opening squeezes nothing, but the target stays the grasp's own: never above
        // the pinch limit the envelope watches.
        set_pinch(cx, OPEN, (force / NEWTONS_PER_FORCE_UNIT).round() as u16)?;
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
        .ok_or_else(|| Failure::port(port, "runs along the normal"))
}

/// GraspTape or GraspTail, aiming at `aim`.
fn grasp(p: &bt_core::PortBindings<'_>, aim: Aim) -> Result<GraspTape, bt_core::BuildError> {
    Ok(GraspTape {
        aim,
        ports: Ports::bind(p)?,
        phase: None,
    })
}

/// The GraspTape manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Pinches the flap a nail lifted (thumb and index, to `angle` with `force` N), \
         `depth_mm` from the tape's end, and checks the grasp with a pull of at most `pull_mm` \
         beyond the flap's length that must feel `min_pull_force`. Fails with `miss` (nothing between the fingers) or \
         `slip` (the flap came out, or nothing pulls back).",
    )
    .failure("miss", "thumb and index closed on nothing: no tape between them")
    .failure("slip", "the tape slipped out of the pinch in the test pull, or the pull felt less than `min_pull_force`")
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::TRAJECTORY, fail::HAL])
    .asynchronous()
    .ports(FlapPorts::specs())
    .ports(Ports::specs())
}

/// The GraspTail manifest.
pub fn tail_manifest() -> NodeManifest {
    NodeManifest::action(
        TAIL,
        "Pinches the tape hanging from the dispenser's blade after a cut, `back_mm` from the \
         blade back along `normal` (the direction the tape was pulled out), the fingertip \
         coming down the tape from beyond the blade, and checks the grasp with a `pull_mm` \
         pull along `normal` that must feel `min_pull_force`. Fails with `miss` or `slip`.",
    )
    .failure("miss", "thumb and index closed on nothing: no tape between them")
    .failure("slip", "the tape slipped out of the pinch in the test pull, or the pull felt less than `min_pull_force`")
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::TRAJECTORY, fail::HAL])
    .asynchronous()
    .ports(TailPorts::specs())
    .ports(Ports::specs())
}

/// Register GraspTape and GraspTail.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| grasp(p, Aim::Flap(FlapPorts::bind(p)?)))?;
    r.register(tail_manifest(), |p| {
        grasp(p, Aim::Tail(TailPorts::bind(p)?))
    })
}
