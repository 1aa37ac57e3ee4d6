//! SafeAbort: end a procedure that cannot go on, leaving the patient safe.
//!
//! Both arms stop. If the hand's pinch holds something (a flap of the old dressing still
//! stuck to the skin, a fold of skin caught with it), it lets go first, the arms held
//! where they are under the envelope's base limit, and the log says where: backing off
//! with a flap that is still adhered would peel it on, or pull the skin. Then both arms
//! back straight up by `retreat_mm` together (a strip held between them keeps its
//! length) at 10 mm/s under position control; what the gripper holds stays held (a strip
//! over the wound is a person's call). When the safety envelope has stopped the robot,
//! or an arm cannot back off, the arms only hold where they are (the fingers still let
//! go). Then the node fails with `aborted` and `reason`, for the report: the tree's
//! failure names this node, the failure before it (in the run's report) says what went
//! wrong.

use std::sync::Arc;

use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmCommand, ArmId, Finger, Pose, Vec3};

use super::straight::{hold_on_halt, progress, straight};
use crate::Robot;
use crate::dressing::pinch::{HELD, pinch_force, set_pinch};
use crate::fail;

/// The pinch's angle when open, hand units.
const OPEN: u16 = 1000;
/// The pinch's force target while it opens, hand units (1 N: it opens, and squeezes
/// nothing harder meanwhile).
const RELEASE_FORCE: u16 = 100;
/// Above this angle both pinch fingers count as open (nine tenths of travel).
const OPENED: u16 = 900;
/// The longest the fingers are given to open (the RH56 travels fully in ≈ 0.8 s).
const RELEASE_TIME: Duration = Duration::from_millis(1500);

/// Node type name in tree files.
pub const NAME: &str = "SafeAbort";

/// Back-off speed, m/s: slow enough that a tape still stuck comes along gently.
const SPEED: f64 = 0.01;
const ARMS: [ArmId; 2] = [ArmId::Hand, ArmId::Gripper];

bt_core::leaf_ports! {
    /// SafeAbort's ports.
    struct Ports {
        /// What could not be done, for the clinician.
        reason: in Arc<str>, required;
        /// How far both tools back off.
        retreat_mm: in f64 = 40.0, unit("mm"), range(0.0..=200.0);
    }
}

/// What the abort is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// The fingers open, since `since`; the arms back off after, unless `stopped`.
    Releasing { since: Duration, stopped: bool },
    /// Both arms back off.
    BackingOff,
    /// Nothing in motion.
    Idle,
}

struct SafeAbort {
    ports: Ports,
    phase: Phase,
    /// Where the hand let go of what it pinched (world frame, m).
    released_at: Option<Vec3>,
}

impl SafeAbort {
    fn aborted(&self, cx: &mut Ctx<'_, Robot>, how: &str) -> NodeResult {
        let reason = self.ports.reason(cx)?;
        Err(Failure::new("aborted", format!("{reason}: {how}")))
    }

    /// What the tools hold at the end, in words.
    fn holdings(&self) -> String {
        match self.released_at {
            Some(p) => format!(
                "the hand let go of the tape it pinched at ({:.0}, {:.0}, {:.0}) mm; the gripper keeps what it holds",
                p.x * 1e3,
                p.y * 1e3,
                p.z * 1e3
            ),
            None => "hand and gripper keep what they hold".into(),
        }
    }

    /// Open the pinch when it holds something; whether it does.
    fn release(&mut self, cx: &mut Ctx<'_, Robot>) -> Result<bool, Failure> {
        if pinch_force(cx)? < HELD {
            return Ok(false);
        }
        let at = cx
            .world
            .hand()
            .map_err(fail::hal)?
            .fingertip(Finger::Index)
            .translation
            .vector;
        set_pinch(cx, OPEN, RELEASE_FORCE)?;
        self.released_at = Some(at);
        cx.log(&format!(
            "abort: the hand lets go of the tape it pinches at ({:.0}, {:.0}, {:.0}) mm",
            at.x * 1e3,
            at.y * 1e3,
            at.z * 1e3
        ));
        Ok(true)
    }

    /// Whether the pinch has opened, or been given long enough to.
    fn released(cx: &mut Ctx<'_, Robot>, since: Duration) -> Result<bool, Failure> {
        let angles = cx.world.hand().map_err(fail::hal)?.angles();
        let open = hal::device::PINCH_DOFS.iter().all(|&i| angles[i] >= OPENED);
        Ok(open || cx.now().saturating_sub(since) >= RELEASE_TIME)
    }

    /// Start backing both arms off; `Ok(None)` once they are on their way, or the
    /// abort's failure when they cannot.
    fn back_off(&mut self, cx: &mut Ctx<'_, Robot>) -> Result<Option<NodeResult>, Failure> {
        let up = self.ports.retreat_mm(cx)? * 1e-3;
        for arm in ARMS {
            let tool = cx.world.arm(arm).map_err(fail::hal)?.state().tool;
            let to = Pose::from_parts(
                (tool.translation.vector + Vec3::z() * up).into(),
                tool.rotation,
            );
            if let Err(f) = straight(cx, arm, to, SPEED, "backing off") {
                Self::hold_all(cx);
                self.phase = Phase::Idle;
                let how = format!(
                    "could not back off ({}), holding; {}",
                    f.message,
                    self.holdings()
                );
                return Ok(Some(self.aborted(cx, &how)));
            }
        }
        self.phase = Phase::BackingOff;
        Ok(None)
    }

    fn hold_all(cx: &mut Ctx<'_, Robot>) {
        for arm in ARMS {
            if let Err(e) = cx.world.arm(arm).and_then(|a| a.command(ArmCommand::Hold)) {
                cx.log(&format!("abort: an arm refused to hold: {e}"));
            }
        }
    }
}

impl Leaf<Robot> for SafeAbort {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.phase = Phase::Idle;
        self.released_at = None;
        Self::hold_all(cx);
        let stopped = cx.world.safety_fault().is_some();
        // A hand without force sensing cannot tell what it holds: it keeps it.
        let releasing = self.release(cx).unwrap_or(false);
        if releasing {
            self.phase = Phase::Releasing {
                since: cx.now(),
                stopped,
            };
            return Ok(Status::Running);
        }
        self.after_release(cx, stopped)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        match self.phase {
            Phase::Releasing { since, stopped } => {
                if !Self::released(cx, since)? {
                    return Ok(Status::Running);
                }
                self.after_release(cx, stopped)
            }
            Phase::BackingOff => self.backing_off(cx),
            Phase::Idle => self.aborted(cx, &format!("holding; {}", self.holdings())),
        }
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if std::mem::replace(&mut self.phase, Phase::Idle) == Phase::BackingOff {
            for arm in ARMS {
                hold_on_halt(cx, arm);
            }
        }
    }
}

impl SafeAbort {
    /// Once the pinch is open (or held nothing): back off, or hold when the envelope has
    /// stopped the robot.
    fn after_release(&mut self, cx: &mut Ctx<'_, Robot>, stopped: bool) -> NodeResult {
        if stopped || cx.world.safety_fault().is_some() {
            self.phase = Phase::Idle;
            let why = cx.world.safety_fault().unwrap_or_default();
            let how = format!(
                "stopped by the safety envelope ({why}), holding; {}",
                self.holdings()
            );
            return self.aborted(cx, &how);
        }
        match self.back_off(cx)? {
            Some(failed) => failed,
            None => Ok(Status::Running),
        }
    }

    /// Wait for both arms to have backed off.
    fn backing_off(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let mut done = true;
        for arm in ARMS {
            match progress(cx, arm) {
                Ok(None) => done = false,
                Ok(Some(_)) => {}
                Err(f) => {
                    Self::hold_all(cx);
                    self.phase = Phase::Idle;
                    let how = format!(
                        "backing off stopped ({}), holding; {}",
                        f.message,
                        self.holdings()
                    );
                    return self.aborted(cx, &how);
                }
            }
        }
        if !done {
            return Ok(Status::Running);
        }
        self.phase = Phase::Idle;
        let how = format!("the robot stopped and backed off; {}", self.holdings());
        self.aborted(cx, &how)
    }
}

/// The SafeAbort manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Stops both arms, lets go of what the hand pinches (a flap still stuck to the skin), \
         backs both straight up by `retreat_mm` together, the gripper keeping what it holds, \
         and fails with `aborted`: `reason` (for a procedure that cannot go on).",
    )
    .failure(
        "aborted",
        "always, once the arms are clear: `reason`, and how the abort went",
    )
    .failures([fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register SafeAbort.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(SafeAbort {
            ports: Ports::bind(p)?,
            phase: Phase::Idle,
            released_at: None,
        })
    })
}
